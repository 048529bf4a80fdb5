// Issue 5, large drift (small pockmarks scene, seed 1, drift x 2: 35 m of accumulated DR
// error): the default preset fails (metres of ATE); configs/pockmarks-large-drift.yaml
// (widened candidates, coarse alignment as fallback) recovers to decimetres, and its
// refinement pass (every pair registered again from the solved poses) improves on that.
#include <gtest/gtest.h>

#include <iostream>

#include "config/config_yaml.hpp"
#include "core/error.hpp"
#include "pipeline/pipeline.hpp"
#include "sim/simulator.hpp"

namespace slam {
namespace {

double submap_ate(const SimulatedSurvey& sim, const std::string& preset,
                  const std::vector<std::string>& overrides, double* dr = nullptr) {
  const PipelineConfig cfg =
      load_pipeline_config(std::string(BATHYSLAM_SOURCE_DIR) + "/configs/" + preset, overrides);
  const PipelineResult r = run_pipeline(sim.survey, cfg, nullptr);
  if (dr) *dr = r.metrics_dr.submap_ate.ate_rms;
  return r.metrics_optimized.submap_ate.ate_rms;
}

TEST(LargeDrift, CoarseFallbackAndRefinementRecoverTheMap) {
  SimulationConfig sc;
  sc.scene = "pockmarks";
  sc.scale = "small";
  sc.seed = 1;
  sc.drift_factor = 2;
  const SimulatedSurvey sim = simulate(sc);
  double dr = 0;
  const double plain = submap_ate(sim, "pockmarks.yaml", {}, &dr);
  const double no_refine = submap_ate(sim, "pockmarks-large-drift.yaml", {"refine_passes=0"});
  const double refined = submap_ate(sim, "pockmarks-large-drift.yaml", {});
  std::cout << "submap ATE: DR " << dr << " m, pockmarks.yaml " << plain
            << " m, large-drift preset without refinement " << no_refine << " m, with " << refined
            << " m\n";
  EXPECT_GT(dr, 5.0);
  EXPECT_GT(plain, 1.5);  // beyond the fine registration's basin: the failure
  EXPECT_LT(no_refine, 0.8);
  EXPECT_LT(refined, no_refine);
}

TEST(LargeDrift, RefinePassesOutOfRangeIsAConfigError) {
  EXPECT_THROW(load_pipeline_config("", {"refine_passes=-1"}), ConfigError);
  EXPECT_THROW(load_pipeline_config("", {"refine_passes=11"}), ConfigError);
}

}  // namespace
}  // namespace slam
