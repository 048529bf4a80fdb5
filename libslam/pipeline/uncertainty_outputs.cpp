#include "pipeline/uncertainty_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/text_format.hpp"
#include "mapping/bag_writer.hpp"
#include "mapping/raster_geotiff.hpp"

namespace slam {
namespace fs = std::filesystem;
namespace {

GridRaster band(const UncertaintyGrid& g, const std::vector<float>& values) {
  GridRaster r;
  r.width = g.width, r.height = g.height, r.cell_size = g.cell_size;
  r.x_min = g.x_min, r.y_max = g.y_max, r.nodata = UncertaintyGrid::kNoData;
  r.values = values;
  return r;
}

template <class T, class F>
std::vector<float> per_cell(const UncertaintyGrid& g, const std::vector<T>& v, F f) {
  std::vector<float> out(v.size(), UncertaintyGrid::kNoData);
  for (std::size_t k = 0; k < v.size(); ++k)
    if (g.count[k] > 0) out[k] = f(v[k]);
  return out;
}

void coverage_json(JsonWriter& j, const char* name, const Coverage& c, bool horizontal) {
  j.begin_object(name).value("samples", c.samples);
  if (horizontal) {
    j.value("within_thu", c.within_thu, 4).value("median_thu", c.median_thu, 4);
    j.value("median_h_error", c.median_h_error, 4).value("ratio_h_95", c.ratio_h_95, 3);
  }
  j.value("within_tvu", c.within_tvu, 4).value("median_tvu", c.median_tvu, 4);
  j.value("median_v_error", c.median_v_error, 4).value("ratio_v_95", c.ratio_v_95, 3);
  j.end_object();
}

void map_json(JsonWriter& j, const char* name, const MapUncertainty& m, bool truth) {
  j.begin_object(name);
  j.begin_object("s44").value("cells", m.s44.cells);
  for (int k = 0; k < kS44Orders; ++k)
    j.value(s44_name(static_cast<S44Order>(k)), m.s44.meets[k], 4);
  j.end_object();
  if (truth) {
    coverage_json(j, "soundings", m.coverage, true);
    if (m.grid_coverage.samples > 0) coverage_json(j, "grid", m.grid_coverage, false);
  }
  j.end_object();
}

std::string pct(double v) { return fixed(100 * v, 1) + " %"; }

}  // namespace

std::vector<std::string> write_uncertainty_outputs(const fs::path& dir, const Survey& survey,
                                                   const PipelineConfig& cfg,
                                                   const PipelineResult& r) {
  std::vector<std::string> warnings;
  const UncertaintyResult& u = r.uncertainty;
  if (!u.computed) return warnings;
  const MapUncertainty& m = u.optimized;
  if (cfg.uncertainty.write_soundings) {
    AtomicFile f(dir / "soundings.csv", true);
    auto& os = f.stream();
    os << "submap,x,y,z,thu,tvu\n";
    for (std::size_t s = 0; s < r.submaps.size(); ++s) {
      const std::vector<Eigen::Vector3d> p = world_points(r.submaps[s], r.T_world_submap_opt[s]);
      const std::string id = std::to_string(r.submaps[s].span.id) + ",";
      for (std::size_t i = 0; i < p.size(); ++i)
        os << id << fixed(p[i].x(), 3) << "," << fixed(p[i].y(), 3) << "," << fixed(p[i].z(), 3)
           << "," << fixed(m.soundings[s].thu[i], 3) << "," << fixed(m.soundings[s].tvu[i], 3)
           << "\n";
    }
    f.commit();
  }
  const UncertaintyGrid& g = m.grid;
  if (g.width == 0) return warnings;
  const GridRaster depth = band(g, g.depth), unc = band(g, g.uncertainty);
  const GridRaster thu = band(g, g.thu), sd = band(g, g.stddev);
  const GridRaster count =
      band(g, per_cell(g, g.count, [](int c) { return static_cast<float>(c); }));
  const GridRaster order = band(
      g, per_cell(g, g.order, [](S44Order o) { return static_cast<float>(static_cast<int>(o)); }));
  write_raster_bands_geotiff(dir / "dem_uncertainty.tif", {&depth, &unc, &thu, &sd, &count, &order},
                             survey.geo,
                             {"depth [m, positive down]", "uncertainty [m, 95 %]", "THU [m, 95 %]",
                              "standard deviation [m]", "soundings",
                              "best IHO S-44 order (0 exclusive, 1 special, 2 order 1a/1b, 4 "
                              "order 2, 5 none)"});
  if (cfg.uncertainty.write_bag) {
    if (survey.geo.valid)
      write_bag(dir / "dem.bag", depth, unc, survey.geo,
                "bathyslam optimised surface: uncertainty-weighted mean depth per cell, "
                "uncertainty at 95 % from the pose-graph marginals and the sonar model",
                cfg.uncertainty.vertical_datum_epsg);
    else
      warnings.push_back("dem.bag not written: the survey has no georeference (BAG needs a CRS)");
  }
  return warnings;
}

void uncertainty_json(JsonWriter& j, const UncertaintyResult& u) {
  if (!u.computed) return;
  j.begin_object("uncertainty").value("gauge", "relative to the fixed first submap");
  j.value("time_s", u.time_s, 3).value("message", u.message);
  const VarianceFactors& f = u.variance_factors;
  j.begin_object("variance_factors").value("estimated", f.estimated).value("message", f.message);
  j.value("odometry_xy", f.odometry_xy, 4).value("odometry_yaw", f.odometry_yaw, 4);
  j.value("loops", f.loops, 4).value("redundancy_odometry_xy", f.redundancy_odometry_xy, 2);
  j.value("redundancy_odometry_yaw", f.redundancy_odometry_yaw, 2);
  j.value("redundancy_loops", f.redundancy_loops, 2);
  j.value("iterations", static_cast<long long>(f.iterations)).end_object();
  if (u.optimized.marginals.odometry_terms) {  // 1-sigma of the solve's survey-wide terms
    const Eigen::Matrix3d& C = u.optimized.marginals.odometry_terms_covariance;
    j.begin_object("odometry_terms_sigma");
    j.value("compass_deviation_a_deg", rad2deg(std::sqrt(std::max(0.0, C(1, 1)))), 4);
    j.value("compass_deviation_b_deg", rad2deg(std::sqrt(std::max(0.0, C(2, 2)))), 4);
    j.value("dvl_scale_error", std::sqrt(std::max(0.0, C(0, 0))), 6).end_object();
  }
  map_json(j, "dead_reckoning", u.dr, u.has_truth);
  map_json(j, "optimized", u.optimized, u.has_truth);
  j.begin_array("per_submap");
  for (const SubmapUncertainty& s : u.per_submap) {
    j.begin_object().value("id", static_cast<long long>(s.id));
    j.value("track_from_start", s.track_from_start, 1);
    j.value("thu_dr", s.thu_dr, 3).value("thu_opt", s.thu_opt, 3);
    j.value("tvu_dr", s.tvu_dr, 3).value("tvu_opt", s.tvu_opt, 3);
    if (u.has_truth) j.value("h_error_dr", s.h_error_dr, 3).value("h_error_opt", s.h_error_opt, 3);
    j.end_object();
  }
  j.end_array().end_object();
}

std::string s44_table(const UncertaintyResult& u, const std::string& label) {
  if (!u.computed) return "";
  std::ostringstream o;
  o << "| IHO S-44 (grid cells meeting) | exclusive | special | order 1a/1b | order 2 |\n"
       "|---|---|---|---|---|\n";
  auto row = [&](const std::string& name, const S44Shares& s) {
    o << "| " << name << " |";
    for (int k : {0, 1, 2, 4}) o << " " << pct(s.meets[k]) << " |";
    o << "\n";
  };
  row("dead reckoning", u.dr.s44);
  row(label, u.optimized.s44);
  if (u.has_truth) {
    o << "\ncalibration against the truth (share of true errors within the stated 95 %):"
      << " soundings within THU " << pct(u.optimized.coverage.within_thu) << ", within TVU "
      << pct(u.optimized.coverage.within_tvu);
    if (u.optimized.grid_coverage.samples > 0)
      o << "; grid cells within their uncertainty " << pct(u.optimized.grid_coverage.within_tvu);
    o << " (dead reckoning: THU " << pct(u.dr.coverage.within_thu) << ", TVU "
      << pct(u.dr.coverage.within_tvu) << ")\n";
  }
  return o.str();
}

}  // namespace slam
