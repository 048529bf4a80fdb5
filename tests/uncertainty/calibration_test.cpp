// Calibration of the stated uncertainty on simulated surveys with known truth: the share of
// soundings whose true error lies inside their 95 % THU / TVU.
#include <gtest/gtest.h>

#include <cstdlib>

#include "config/config_yaml.hpp"
#include "pipeline/pipeline.hpp"
#include "sim/simulator.hpp"

namespace slam {
namespace {

void print(const char* name, const MapUncertainty& m) {
  std::cout << "  " << name << ": soundings " << m.coverage.samples << " within THU "
            << m.coverage.within_thu << " within TVU " << m.coverage.within_tvu << " (median THU "
            << m.coverage.median_thu << " vs |e_h| " << m.coverage.median_h_error << ", TVU "
            << m.coverage.median_tvu << " vs |e_v| " << m.coverage.median_v_error << "; r95 h "
            << m.coverage.ratio_h_95 << " v " << m.coverage.ratio_v_95 << "); grid cells "
            << m.grid_coverage.samples << " within U " << m.grid_coverage.within_tvu << " (median U "
            << m.grid_coverage.median_tvu << " vs |e| " << m.grid_coverage.median_v_error << " r95 "
            << m.grid_coverage.ratio_v_95 << ")\n";
}

TEST(UncertaintyCalibration, Explore) {
  const char* scene = std::getenv("UNC_SCENE");
  const char* seed = std::getenv("UNC_SEED");
  if (!scene) GTEST_SKIP() << "set UNC_SCENE";
  SimulationConfig sc;
  sc.scene = scene;
  sc.scale = std::getenv("UNC_SCALE") ? std::getenv("UNC_SCALE") : "small";
  sc.seed = seed ? std::strtoull(seed, nullptr, 10) : 101;
  const SimulatedSurvey sim = simulate(sc);
  const std::string cfgname = std::string(scene) == "pipeline" ? "pipeline.yaml" : "pockmarks.yaml";
  const PipelineConfig cfg = load_pipeline_config(std::string(BATHYSLAM_SOURCE_DIR) + "/configs/" + cfgname);
  const Terrain& terrain = sim.terrain;
  const PipelineResult r = run_pipeline(sim.survey, cfg, nullptr,
                                        [&](double x, double y) { return terrain.height(x, y); });
  const UncertaintyResult& u = r.uncertainty;
  ASSERT_TRUE(u.computed) << u.message;
  std::cout << scene << " " << sc.seed << ": " << r.submaps.size() << " submaps, ATE DR "
            << r.metrics_dr.submap_ate.ate_rms << " opt " << r.metrics_optimized.submap_ate.ate_rms
            << ", uncertainty " << u.time_s << " s of " << r.times.total << " s\n";
  print("dead reckoning", u.dr);
  print("optimized", u.optimized);
  for (const SubmapUncertainty& s : u.per_submap)
    std::cout << "    submap " << s.id << " at " << s.track_from_start << " m: THU DR " << s.thu_dr
              << " (err " << s.h_error_dr << ") opt " << s.thu_opt << " (err " << s.h_error_opt
              << "), TVU DR " << s.tvu_dr << " opt " << s.tvu_opt << "\n";
}

}  // namespace
}  // namespace slam
