#include "io/survey_csv.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/georef.hpp"
#include "core/progress.hpp"
#include "io/csv_reader.hpp"

namespace slam {
namespace fs = std::filesystem;

std::vector<NavSample> read_nav_csv(const fs::path& file, GeoReference& geo, bool* latlon_out) {
  CsvReader csv(file);
  const bool has_xy = csv.column("x") >= 0 || csv.column("y") >= 0;
  const bool has_ll = csv.column("lat") >= 0 || csv.column("lon") >= 0;
  if (has_xy && has_ll)
    throw InputError::in_file(csv.file(), "give the position as x,y or as lat,lon, not both");
  if (!has_xy && !has_ll)
    throw InputError::in_file(csv.file(), "missing position columns: x,y (m) or lat,lon (deg)");
  const bool latlon = has_ll;
  const int c_time = csv.require("time");
  const int c_a = csv.require(latlon ? "lat" : "x");
  const int c_b = csv.require(latlon ? "lon" : "y");
  const int c_depth = csv.require("depth");
  const int c_heading = csv.require("heading");
  const int c_roll = csv.column("roll"), c_pitch = csv.column("pitch");
  std::vector<NavSample> nav;
  while (csv.next()) {
    NavSample s;
    s.time = csv.number(c_time);
    if (!nav.empty() && !(s.time > nav.back().time))
      csv.fail("time " + std::to_string(s.time) + " does not increase (previous " +
               std::to_string(nav.back().time) + ")");
    const double a = csv.number(c_a), b = csv.number(c_b);
    if (latlon) {
      if (a < -90 || a > 90) csv.fail("column 'lat': out of range");
      if (b < -180 || b > 180) csv.fail("column 'lon': out of range");
      if (!geo.valid) geo = make_georeference(a, b);
      const Eigen::Vector2d xy = latlon_to_local(geo, a, b);
      s.x = xy.x();
      s.y = xy.y();
    } else {
      s.x = a;
      s.y = b;
    }
    s.depth = csv.number(c_depth);
    s.heading_deg = csv.number(c_heading);
    if (c_roll >= 0) s.roll_deg = csv.number(c_roll);
    if (c_pitch >= 0) s.pitch_deg = csv.number(c_pitch);
    nav.push_back(s);
  }
  if (nav.size() < 2) throw InputError::in_file(csv.file(), "needs at least two navigation rows");
  if (latlon_out) *latlon_out = latlon;
  return nav;
}

namespace {

GeoReference read_survey_yaml(const fs::path& file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw InputError::at_line(file.string(), e.mark.line + 1, e.msg);
  }
  if (!root.IsMap()) throw InputError::in_file(file.string(), "expected a mapping");
  double lat = 0, lon = 0;
  int zone = 0;
  bool have_lat = false, have_lon = false;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    try {
      if (key == "origin_lat") lat = kv.second.as<double>(), have_lat = true;
      else if (key == "origin_lon") lon = kv.second.as<double>(), have_lon = true;
      else if (key == "utm_zone") zone = kv.second.as<int>();
      else if (key == "name" || key == "description") continue;
      else throw InputError::at_line(file.string(), kv.first.Mark().line + 1,
                                     "unknown key '" + key + "'");
    } catch (const YAML::Exception& e) {
      throw InputError::at_line(file.string(), kv.second.Mark().line + 1,
                                "key '" + key + "': " + e.msg);
    }
  }
  if (have_lat != have_lon)
    throw InputError::in_file(file.string(), "origin_lat and origin_lon must be given together");
  if (!have_lat) return {};
  try {
    return make_georeference(lat, lon, zone);
  } catch (const InputError& e) {
    throw InputError::in_file(file.string(), e.what());
  }
}

std::vector<Ping> read_pings_csv(const fs::path& file) {
  CsvReader csv(file);
  const int c_ping = csv.require("ping"), c_time = csv.require("time");
  const int c_beam = csv.require("beam"), c_along = csv.require("along");
  const int c_across = csv.require("across"), c_depth = csv.require("depth");
  const int c_flag = csv.column("flag");
  std::vector<Ping> pings;
  Progress progress("reading " + file.filename().string(), csv.bytes_total(), "bytes");
  while (csv.next()) {
    if ((csv.line() & 0xffff) == 0) progress.set_done(csv.bytes_read());
    const long id = csv.integer(c_ping);
    const double t = csv.number(c_time);
    if (pings.empty() || id != pings.back().id) {
      if (!pings.empty() && id < pings.back().id)
        csv.fail("ping " + std::to_string(id) + " after ping " + std::to_string(pings.back().id) +
                 " (ping numbers must not decrease)");
      if (!pings.empty() && t < pings.back().time)
        csv.fail("ping time goes backwards");
      pings.push_back(Ping{id, t, {}});
      pings.back().beams.reserve(pings.size() > 1 ? pings[pings.size() - 2].beams.size() : 64);
    } else if (t != pings.back().time) {
      csv.fail("beams of ping " + std::to_string(id) + " have different times");
    }
    Beam b;
    b.beam = static_cast<int>(csv.integer(c_beam));
    b.along = static_cast<float>(csv.number(c_along));
    b.across = static_cast<float>(csv.number(c_across));
    b.depth = static_cast<float>(csv.number(c_depth));
    b.flag = c_flag >= 0 ? static_cast<int>(csv.integer(c_flag)) : 0;
    pings.back().beams.push_back(b);
  }
  if (pings.empty()) throw InputError::in_file(csv.file(), "no pings");
  progress.set_done(csv.bytes_total());
  return pings;
}

}  // namespace

Survey read_survey_dir(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError::in_file(dir.string(), "not a survey directory");
  Survey s;
  s.name = dir.filename().string();
  if (fs::exists(dir / "survey.yaml")) s.geo = read_survey_yaml(dir / "survey.yaml");
  s.nav = read_nav_csv(dir / "nav.csv", s.geo, &s.nav_latlon);
  s.pings = read_pings_csv(dir / "pings.csv");
  const double t0 = s.nav.front().time, t1 = s.nav.back().time;
  for (const Ping& p : s.pings)
    if (p.time < t0 || p.time > t1)
      throw InputError::in_file((dir / "pings.csv").string(),
                                "ping " + std::to_string(p.id) + " at time " +
                                    std::to_string(p.time) + " is outside the nav.csv time span [" +
                                    std::to_string(t0) + ", " + std::to_string(t1) + "]");
  if (fs::exists(dir / "nav_truth.csv")) {
    s.nav_truth = read_nav_csv(dir / "nav_truth.csv", s.geo);
  }
  return s;
}

void write_nav_csv(const fs::path& file, const std::vector<NavSample>& nav, bool latlon,
                   const GeoReference& geo) {
  if (latlon && !geo.valid)
    throw InputError::in_file(file.string(), "lat/lon output needs a georeference");
  AtomicFile out(file);
  auto& os = out.stream();
  os << (latlon ? "time,lat,lon,depth,heading,roll,pitch\n" : "time,x,y,depth,heading,roll,pitch\n");
  char buf[256];
  for (const NavSample& n : nav) {
    double a = n.x, b = n.y;
    if (latlon) {
      const Eigen::Vector2d ll = local_to_latlon(geo, n.x, n.y);
      std::snprintf(buf, sizeof buf, "%.4f,%.9f,%.9f,%.4f,%.5f,%.4f,%.4f\n", n.time, ll.x(), ll.y(),
                    n.depth, n.heading_deg, n.roll_deg, n.pitch_deg);
    } else {
      std::snprintf(buf, sizeof buf, "%.4f,%.4f,%.4f,%.4f,%.5f,%.4f,%.4f\n", n.time, a, b, n.depth,
                    n.heading_deg, n.roll_deg, n.pitch_deg);
    }
    os << buf;
  }
  out.commit();
}

void write_survey_dir(const Survey& survey, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError::in_file(dir.string(), "cannot create output directory: " + ec.message());
  if (survey.geo.valid) {
    AtomicFile y(dir / "survey.yaml");
    y.stream().precision(12);
    y.stream() << "origin_lat: " << survey.geo.origin_lat << "\norigin_lon: " << survey.geo.origin_lon
               << "\nutm_zone: " << survey.geo.utm_zone << "\n";
    y.commit();
  }
  write_nav_csv(dir / "nav.csv", survey.nav, survey.nav_latlon, survey.geo);
  if (survey.nav_truth) write_nav_csv(dir / "nav_truth.csv", *survey.nav_truth, false, survey.geo);
  AtomicFile out(dir / "pings.csv");
  auto& os = out.stream();
  os << "ping,time,beam,along,across,depth,flag\n";
  std::string chunk;
  chunk.reserve(1 << 20);
  char buf[160];
  for (const Ping& p : survey.pings) {
    for (const Beam& b : p.beams) {
      const int n = std::snprintf(buf, sizeof buf, "%ld,%.4f,%d,%.3f,%.3f,%.3f,%d\n", p.id, p.time,
                                  b.beam, b.along, b.across, b.depth, b.flag);
      chunk.append(buf, static_cast<std::size_t>(n));
    }
    if (chunk.size() > (1 << 20) - 4096) {
      os << chunk;
      chunk.clear();
    }
  }
  os << chunk;
  out.commit();
}

}  // namespace slam
