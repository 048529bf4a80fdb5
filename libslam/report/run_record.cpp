#include "report/run_record.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "io/csv_reader.hpp"

namespace slam {
namespace fs = std::filesystem;
namespace {

std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\')
      o += '\\', o += c;
    else if (c == '\n')
      o += "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
    } else
      o += c;
  }
  return o + "\"";
}

std::string num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

fs::path need(const fs::path& dir, const char* name) {
  const fs::path p = dir / name;
  if (!fs::is_regular_file(p))
    throw InputError::in_file(p.string(),
                              "missing: not the output directory of a complete `bathyslam run`");
  return p;
}

YAML::Node load_json(const fs::path& p) {
  try {
    return YAML::LoadFile(p.string());
  } catch (const YAML::Exception& e) {
    throw InputError::at_line(p.string(), e.mark.line + 1, e.msg);
  }
}

template <typename T>
T get(const YAML::Node& n, const char* key, const fs::path& file, T fallback) {
  const YAML::Node v = n[key];
  if (!v) return fallback;
  try {
    return v.as<T>();
  } catch (const YAML::Exception&) {
    throw InputError::at_line(file.string(), v.Mark().line + 1,
                              std::string("'") + key + "': wrong type");
  }
}

// A number field that may be written as nan / inf (e.g. a factor never solved).
double lenient(const CsvReader& r, int col) {
  const std::string s(r.text(col));
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0')
    r.fail("column '" + r.header()[col] + "': not a number: '" + s + "'");
  return v;
}

// run.json: the survey and the command.
RunInfo read_run_info(const fs::path& dir) {
  const fs::path p = need(dir, "run.json");
  const YAML::Node n = load_json(p);
  RunInfo i;
  i.command_line = get<std::string>(n, "command_line", p, "");
  i.survey_path = get<std::string>(n, "survey_path", p, "");
  i.survey_name = get<std::string>(n, "survey_name", p, "");
  i.source_format = get<std::string>(n, "source_format", p, "");
  i.pings = get<long>(n, "pings", p, 0);
  i.soundings = get<long>(n, "soundings", p, 0);
  i.nav_samples = get<long>(n, "nav_samples", p, 0);
  i.first_time = get<double>(n, "first_time", p, 0);
  i.last_time = get<double>(n, "last_time", p, 0);
  i.epsg = get<int>(n, "epsg", p, 0);
  i.origin_easting = get<double>(n, "origin_easting", p, 0);
  i.origin_northing = get<double>(n, "origin_northing", p, 0);
  i.has_truth = get<bool>(n, "has_truth", p, false);
  return i;
}

// config.yaml, as written.
std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// metrics.json: the stage times and the maps' metrics.
void read_metrics(const fs::path& dir, RunRecord& rec) {
  const fs::path p = need(dir, "metrics.json");
  const YAML::Node n = load_json(p);
  const YAML::Node t = n["time_s"];
  if (t && t.IsMap())
    for (const auto& kv : t) {
      if (!kv.second.IsScalar()) continue;
      const std::string k = kv.first.as<std::string>();
      const double v = get<double>(t, k.c_str(), p, 0);
      if (k == "total")
        rec.time_total = v;
      else
        rec.stage_times.emplace_back(k, v);
    }
  const YAML::Node maps = n["maps"];
  if (!maps || !maps.IsMap()) throw InputError::in_file(p.string(), "no 'maps' object");
  for (const char* name : {"dead_reckoning", "optimized", "ground_truth"}) {
    const YAML::Node m = maps[name];
    if (!m) continue;
    MapRow r;
    r.name = name;
    r.consistency_rms = get<double>(m, "consistency_rms", p, 0);
    r.consistency_mean = get<double>(m, "consistency_mean", p, 0);
    r.consistency_max = get<double>(m, "consistency_max", p, 0);
    r.consistency_cells = get<long>(m, "consistency_cells", p, 0);
    r.has_truth = static_cast<bool>(m["submap_ate_rms"]);
    r.submap_ate_rms = get<double>(m, "submap_ate_rms", p, 0);
    r.submap_ate_max = get<double>(m, "submap_ate_max", p, 0);
    r.nav_ate_rms = get<double>(m, "nav_ate_rms", p, 0);
    r.nav_ate_max = get<double>(m, "nav_ate_max", p, 0);
    r.has_height = static_cast<bool>(m["height_rms"]);
    r.height_rms = get<double>(m, "height_rms", p, 0);
    r.height_mean = get<double>(m, "height_mean", p, 0);
    rec.maps.push_back(r);
  }
}

// submaps.csv: the submaps' poses before and after.
std::vector<SubmapRow> read_submaps(const fs::path& dir) {
  std::vector<SubmapRow> out;
  CsvReader r(need(dir, "submaps.csv"));
  const int id = r.require("id"), pts = r.require("points"), xd = r.require("x_dr"),
            yd = r.require("y_dr"), wd = r.require("yaw_dr_deg"), xo = r.require("x_opt"),
            yo = r.require("y_opt"), wo = r.require("yaw_opt_deg");
  while (r.next())
    out.push_back({static_cast<int>(r.integer(id)), r.integer(pts), r.number(xd), r.number(yd),
                   r.number(wd), r.number(xo), r.number(yo), r.number(wo)});
  return out;
}

// pairs.csv: every registered pair with its verdict.
std::vector<PairRow> read_pairs(const fs::path& dir) {
  std::vector<PairRow> out;
  CsvReader r(need(dir, "pairs.csv"));
  const int tg = r.require("target"), sc = r.require("source"), ov = r.require("overlap"),
            ac = r.require("accepted"), vd = r.require("verdict"), it = r.require("iterations"),
            ir = r.require("inlier_ratio"), rms = r.require("rms_distance"),
            ts = r.require("time_s"), dx = r.require("dx"), dy = r.require("dy"),
            dz = r.require("dz"), dw = r.require("dyaw_deg"), chi = r.require("chi2_after"),
            te = r.require("truth_translation_error"), re = r.require("truth_rotation_error_deg");
  while (r.next()) {
    PairRow p;
    p.target = static_cast<int>(r.integer(tg));
    p.source = static_cast<int>(r.integer(sc));
    p.overlap = r.number(ov);
    p.accepted = r.integer(ac) != 0;
    p.verdict = std::string(r.text(vd));
    p.iterations = r.integer(it);
    p.inlier_ratio = lenient(r, ir);
    p.rms_distance = lenient(r, rms);
    p.time_s = lenient(r, ts);
    p.dx = lenient(r, dx), p.dy = lenient(r, dy), p.dz = lenient(r, dz);
    p.dyaw_deg = lenient(r, dw);
    p.chi2_after = lenient(r, chi);
    p.truth_translation_error = lenient(r, te);
    p.truth_rotation_error_deg = lenient(r, re);
    out.push_back(p);
  }
  return out;
}

// tracks.csv: the vehicle track before and after (and the truth: `has_truth` false if it
// has none).
std::vector<TrackSample> read_track(const fs::path& dir, bool& has_truth) {
  std::vector<TrackSample> out;
  CsvReader r(need(dir, "tracks.csv"));
  const int t = r.require("time"), xd = r.require("x_dr"), yd = r.require("y_dr"),
            xo = r.require("x_opt"), yo = r.require("y_opt");
  const int xt = r.column("x_truth"), yt = r.column("y_truth");
  while (r.next()) {
    TrackSample s{r.number(t), r.number(xd), r.number(yd), r.number(xo), r.number(yo), 0, 0};
    if (xt >= 0 && yt >= 0) s.x_truth = r.number(xt), s.y_truth = r.number(yt);
    out.push_back(s);
  }
  if (xt < 0 || yt < 0) has_truth = false;
  return out;
}

}  // namespace

std::string run_info_json(const RunInfo& i) {
  std::ostringstream o;
  o << "{\n  \"command_line\": " << json_string(i.command_line)
    << ",\n  \"survey_path\": " << json_string(i.survey_path)
    << ",\n  \"survey_name\": " << json_string(i.survey_name)
    << ",\n  \"source_format\": " << json_string(i.source_format) << ",\n  \"pings\": " << i.pings
    << ",\n  \"soundings\": " << i.soundings << ",\n  \"nav_samples\": " << i.nav_samples
    << ",\n  \"first_time\": " << num(i.first_time) << ",\n  \"last_time\": " << num(i.last_time)
    << ",\n  \"epsg\": " << i.epsg << ",\n  \"origin_easting\": " << num(i.origin_easting)
    << ",\n  \"origin_northing\": " << num(i.origin_northing)
    << ",\n  \"has_truth\": " << (i.has_truth ? "true" : "false") << "\n}\n";
  return o.str();
}

RunRecord read_run_record(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw InputError::in_file(dir.string(), "no such run directory");
  RunRecord rec;
  rec.dir = dir;
  rec.info = read_run_info(dir);
  rec.config_yaml = read_text(need(dir, "config.yaml"));
  read_metrics(dir, rec);
  rec.submaps = read_submaps(dir);
  rec.pairs = read_pairs(dir);
  rec.track = read_track(dir, rec.info.has_truth);
  return rec;
}

}  // namespace slam
