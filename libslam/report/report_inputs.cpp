#include "report/report_inputs.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "core/atomic_file.hpp"
#include "mapping/map_writers.hpp"
#include "mapping/raster_geotiff.hpp"

namespace slam {
namespace fs = std::filesystem;
namespace {

std::string source_format(const fs::path& p) {
  std::error_code ec;
  if (fs::is_directory(p, ec))
    return fs::exists(p / "nav.csv", ec) ? "interchange directory" : "directory of vendor files";
  std::string ext = p.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".all") return "Kongsberg .all";
  if (ext == ".kmall") return "Kongsberg .kmall";
  if (ext == ".gsf") return "GSF";
  return ext.empty() ? "unknown" : ext;
}

std::string f3(double v) {
  char b[48];
  std::snprintf(b, sizeof b, "%.3f", v);
  return b;
}

void write_tracks(const fs::path& file, const Survey& survey, const PipelineResult& r) {
  AtomicFile f(file);
  auto& os = f.stream();
  const bool truth = survey.nav_truth && !survey.nav_truth->empty();
  os << "time,x_dr,y_dr,x_opt,y_opt" << (truth ? ",x_truth,y_truth" : "") << "\n";
  const std::size_t n = std::min(survey.nav.size(), r.nav_corrected.size());
  for (std::size_t i = 0; i < n; ++i) {
    const NavSample& d = survey.nav[i];
    const NavSample& o = r.nav_corrected[i];
    os << f3(d.time) << "," << f3(d.x) << "," << f3(d.y) << "," << f3(o.x) << "," << f3(o.y);
    if (truth) {
      const auto& T = *survey.nav_truth;
      const double t = std::clamp(d.time, T.front().time, T.back().time);
      const NavSample g = interpolate_nav(T, t);
      os << "," << f3(g.x) << "," << f3(g.y);
    }
    os << "\n";
  }
  f.commit();
}

void write_consistency(const fs::path& file, const ConsistencyResult& c, const GeoReference& geo) {
  const GridRaster g = consistency_raster(c);
  if (g.width == 0) {  // no cell seen by two submaps: nothing to map (and no stale map left)
    std::error_code ec;
    fs::remove(file, ec);
    return;
  }
  write_raster_geotiff(file, g, geo, "consistency error [m]");
}

}  // namespace

void write_report_inputs(const fs::path& dir, const Survey& survey, const PipelineConfig& cfg,
                         const PipelineResult& r, RunInfo info) {
  info.survey_name = survey.name;
  info.source_format = source_format(info.survey_path);
  info.pings = static_cast<long>(survey.pings.size());
  info.soundings = static_cast<long>(survey.sounding_count());
  info.nav_samples = static_cast<long>(survey.nav.size());
  if (!survey.pings.empty())
    info.first_time = survey.pings.front().time, info.last_time = survey.pings.back().time;
  info.epsg = survey.geo.epsg();
  info.origin_easting = survey.geo.valid ? survey.geo.origin_easting : 0.0;
  info.origin_northing = survey.geo.valid ? survey.geo.origin_northing : 0.0;
  info.has_truth = survey.nav_truth.has_value();

  std::vector<Eigen::Isometry3d> T_dr;  // the DR map's points computed as they are read
  for (const Submap& m : r.submaps) T_dr.push_back(m.T_world_submap);
  if (!r.submaps.empty())
    write_dem_geotiff(dir / "dem_dr.tif", PlacedPoints(r.submaps, T_dr), cfg.output.dem_cell_size,
                      survey.geo);
  write_consistency(dir / "consistency.tif", r.metrics_optimized.consistency, survey.geo);
  write_consistency(dir / "consistency_dr.tif", r.metrics_dr.consistency, survey.geo);
  write_tracks(dir / "tracks.csv", survey, r);
  AtomicFile f(dir / "run.json");
  f.stream() << run_info_json(info);
  f.commit();
}

}  // namespace slam
