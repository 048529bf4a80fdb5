#include "io/survey_csv.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <ostream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/georef.hpp"
#include "core/progress.hpp"
#include "core/text_format.hpp"
#include "io/csv_reader.hpp"
#include "io/fixes_csv.hpp"
#include "io/pings_bin.hpp"
#include "io/plausibility.hpp"

namespace slam {
namespace fs = std::filesystem;

std::vector<NavSample> read_nav_csv(const fs::path& file, GeoReference& geo, bool* latlon_out,
                                    GateReport* gates) {
  GateReport local;
  if (!gates) gates = &local;
  gates->file = file.string();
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
      Eigen::Vector2d xy;
      try {
        if (!geo.valid) geo = make_georeference(a, b);
        xy = latlon_to_local(geo, a, b);
      } catch (const InputError& e) {
        csv.fail(e.what());
      } catch (const std::exception& e) {  // GeographicLib: outside the survey's UTM zone
        csv.fail("lat, lon cannot be projected into UTM zone " + std::to_string(geo.utm_zone) +
                 ": " + e.what());
      }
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
    if (const char* why = nav_problem(s)) {
      gates->add(why, "line " + std::to_string(csv.line()));
      continue;
    }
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
      if (key == "origin_lat")
        lat = kv.second.as<double>(), have_lat = true;
      else if (key == "origin_lon")
        lon = kv.second.as<double>(), have_lon = true;
      else if (key == "utm_zone")
        zone = kv.second.as<int>();
      else if (key == "name" || key == "description")
        continue;
      else
        throw InputError::at_line(file.string(), kv.first.Mark().line + 1,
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

std::vector<Ping> read_pings_csv(const fs::path& file, GateReport& gates) {
  CsvReader csv(file);
  gates.file = file.string();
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
      if (!pings.empty() && t < pings.back().time) csv.fail("ping time goes backwards");
      pings.push_back(Ping{id, t, {}});
      pings.back().beams.reserve(pings.size() > 1 ? pings[pings.size() - 2].beams.size() : 64);
    } else if (t != pings.back().time) {
      csv.fail("beams of ping " + std::to_string(id) + " have different times");
    }
    Beam b;
    b.beam = static_cast<int>(csv.integer(c_beam));
    b.flag = c_flag >= 0 ? static_cast<int>(csv.integer(c_flag)) : 0;
    const double along = csv.number(c_along), across = csv.number(c_across);
    const double depth = csv.number(c_depth);
    const bool fits_float =
        std::abs(along) < 1e30 && std::abs(across) < 1e30 && std::abs(depth) < 1e30;
    if (fits_float) {  // a double beyond float's range would not convert
      b.along = static_cast<float>(along);
      b.across = static_cast<float>(across);
      b.depth = static_cast<float>(depth);
    }
    const char* why = fits_float ? beam_problem(b) : "beam value out of range";
    if (why) {
      gates.add(why, "line " + std::to_string(csv.line()));
      continue;
    }
    pings.back().beams.push_back(b);
  }
  if (pings.empty()) throw InputError::in_file(csv.file(), "no pings");
  progress.set_done(csv.bytes_total());
  return pings;
}

}  // namespace

Survey read_survey_dir(const fs::path& dir, std::ostream* log) {
  if (!fs::is_directory(dir)) throw InputError::in_file(dir.string(), "not a survey directory");
  Survey s;
  s.name = dir.filename().string();
  if (fs::exists(dir / "survey.yaml")) s.geo = read_survey_yaml(dir / "survey.yaml");
  GateReport nav_gates, ping_gates, truth_gates;
  s.nav = read_nav_csv(dir / "nav.csv", s.geo, &s.nav_latlon, &nav_gates);
  const bool has_bin = fs::exists(dir / "pings.bin");
  if (has_bin && fs::exists(dir / "pings.csv"))
    throw InputError::in_file(dir.string(),
                              "holds both pings.csv and pings.bin: remove the one that is stale");
  const fs::path pings_file = dir / (has_bin ? "pings.bin" : "pings.csv");
  s.pings =
      has_bin ? read_pings_bin(pings_file, &ping_gates) : read_pings_csv(pings_file, ping_gates);
  const double t0 = s.nav.front().time, t1 = s.nav.back().time;
  for (const Ping& p : s.pings)
    if (p.time < t0 || p.time > t1)
      throw InputError::in_file(pings_file.string(),
                                "ping " + std::to_string(p.id) + " at time " +
                                    std::to_string(p.time) + " is outside the nav.csv time span [" +
                                    std::to_string(t0) + ", " + std::to_string(t1) + "]");
  if (fs::exists(dir / "nav_truth.csv")) {
    const fs::path truth = dir / "nav_truth.csv";
    s.nav_truth = read_nav_csv(truth, s.geo, nullptr, &truth_gates);
    // Scoring against a truth that does not cover the survey (stale, truncated) is refused.
    constexpr double kTolerance = 1e-3;  // [s]
    const double u0 = s.nav_truth->front().time, u1 = s.nav_truth->back().time;
    if (u0 > t0 + kTolerance || u1 < t1 - kTolerance)
      throw InputError::in_file(truth.string(),
                                "covers times [" + fixed(u0, 3) + ", " + fixed(u1, 3) + "] (" +
                                    std::to_string(s.nav_truth->size()) +
                                    " rows), not the nav.csv time span [" + fixed(t0, 3) + ", " +
                                    fixed(t1, 3) + "]: a truncated or stale ground truth");
  }
  if (fs::exists(dir / "fixes.csv")) s.fixes = read_fixes_csv(dir / "fixes.csv");
  if (log)
    for (const GateReport* g : {&nav_gates, &ping_gates, &truth_gates})
      if (g->total() > 0) *log << "warning: " << g->summary() << "\n";
  return s;
}

void write_nav_csv(const fs::path& file, const std::vector<NavSample>& nav, bool latlon,
                   const GeoReference& geo) {
  if (latlon && !geo.valid)
    throw InputError::in_file(file.string(), "lat/lon output needs a georeference");
  AtomicFile out(file);
  std::string text =
      latlon ? "time,lat,lon,depth,heading,roll,pitch\n" : "time,x,y,depth,heading,roll,pitch\n";
  for (const NavSample& n : nav) {
    double a = n.x, b = n.y;
    int ab_decimals = 4;
    if (latlon) {
      Eigen::Vector2d ll;
      try {
        ll = local_to_latlon(geo, n.x, n.y);
      } catch (const std::exception& e) {  // GeographicLib: far outside the UTM zone
        throw InputError::in_file(file.string(), "position at time " + fixed(n.time, 3) +
                                                     " cannot be written as lat, lon: " + e.what());
      }
      a = ll.x(), b = ll.y(), ab_decimals = 9;
    }
    append_fixed(text, n.time, 4), text += ',';
    append_fixed(text, a, ab_decimals), text += ',';
    append_fixed(text, b, ab_decimals), text += ',';
    append_fixed(text, n.depth, 4), text += ',';
    append_fixed(text, n.heading_deg, 5), text += ',';
    append_fixed(text, n.roll_deg, 4), text += ',';
    append_fixed(text, n.pitch_deg, 4), text += '\n';
  }
  out.stream() << text;
  out.commit();
}

const std::vector<std::string>& survey_dir_files() {
  static const std::vector<std::string> files = {"survey.yaml", "nav.csv",       "pings.csv",
                                                 "pings.bin",   "nav_truth.csv", "sim.yaml",
                                                 "spikes.csv",  "fixes.csv"};
  return files;
}

void write_survey_nav(const Survey& survey, const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError::in_file(dir.string(), "cannot create output directory: " + ec.message());
  if (survey.geo.valid) {
    AtomicFile y(dir / "survey.yaml");
    y.stream().precision(12);
    y.stream() << "origin_lat: " << survey.geo.origin_lat
               << "\norigin_lon: " << survey.geo.origin_lon << "\nutm_zone: " << survey.geo.utm_zone
               << "\n";
    y.commit();
  }
  write_nav_csv(dir / "nav.csv", survey.nav, survey.nav_latlon, survey.geo);
  if (survey.nav_truth) write_nav_csv(dir / "nav_truth.csv", *survey.nav_truth, false, survey.geo);
  if (!survey.fixes.empty()) write_fixes_csv(dir / "fixes.csv", survey.fixes);
}

struct PingFileWriter::Impl {
  // One of the two is used.
  std::unique_ptr<AtomicFile> csv;
  std::string chunk;
  std::unique_ptr<PingsBinWriter> bin;
};

PingFileWriter::PingFileWriter(const fs::path& dir, PingsFormat format, bool with_sigmas)
    : impl_(std::make_unique<Impl>()) {
  if (format == PingsFormat::kBinary) {
    impl_->bin = std::make_unique<PingsBinWriter>(dir / "pings.bin", with_sigmas);
    return;
  }
  impl_->csv = std::make_unique<AtomicFile>(dir / "pings.csv");
  impl_->csv->stream() << "ping,time,beam,along,across,depth,flag\n";
  impl_->chunk.reserve(1 << 20);
}

PingFileWriter::~PingFileWriter() = default;

void PingFileWriter::add(const Ping& p) {
  if (impl_->bin) return impl_->bin->add(p);
  std::string& chunk = impl_->chunk;
  for (const Beam& b : p.beams) {
    append_int(chunk, p.id), chunk += ',';
    append_fixed(chunk, p.time, 4), chunk += ',';
    append_int(chunk, b.beam), chunk += ',';
    append_fixed(chunk, b.along, 3), chunk += ',';
    append_fixed(chunk, b.across, 3), chunk += ',';
    append_fixed(chunk, b.depth, 3), chunk += ',';
    append_int(chunk, b.flag), chunk += '\n';
  }
  if (chunk.size() > (1 << 20) - 4096) {
    impl_->csv->stream() << chunk;
    chunk.clear();
  }
}

void PingFileWriter::commit() {
  if (impl_->bin) return impl_->bin->commit();
  impl_->csv->stream() << impl_->chunk;
  impl_->chunk.clear();
  impl_->csv->commit();
}

void write_survey_dir(const Survey& survey, const fs::path& dir, PingsFormat format) {
  write_survey_nav(survey, dir);
  PingFileWriter pings(dir, format,
                       format == PingsFormat::kBinary && pings_have_sigmas(survey.pings));
  for (const Ping& p : survey.pings) pings.add(p);
  pings.commit();
}

}  // namespace slam
