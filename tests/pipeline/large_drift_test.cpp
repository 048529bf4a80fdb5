// Issue 5, large drift (small scenes, seed 1).
//  - Systematic heading drift (simulate --bias 8: the compass bias and deviation x 8,
//    97 m / 40 m of accumulated DR error on pockmarks / pipeline): the default preset
//    fails; configs/*-large-drift.yaml comes within 2x of the default preset's submap ATE
//    on the default-drift survey, and without its pose vote it does not.
//  - Pairs looked for at the poses solved so far (overlap.predicted_poses) add real
//    crossings that the dead-reckoning footprints miss.
//  - Refinement passes (every pair registered again from the solved poses) improve on the
//    first pass of the earlier 130 m-submap configuration, on a survey with every DR error x 2
//    (measured 0.627 -> 0.512 m).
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

SimulatedSurvey survey(const std::string& scene, double bias, double drift = 1) {
  SimulationConfig sc;
  sc.scene = scene;
  sc.scale = "small";
  sc.seed = 1;
  sc.bias_factor = bias;
  sc.drift_factor = drift;
  return simulate(sc);
}

class SystematicDrift : public ::testing::TestWithParam<std::string> {};

TEST_P(SystematicDrift, LargeDriftPresetComesWithinTwiceTheSmallDriftAte) {
  const std::string scene = GetParam();
  const double reference = submap_ate(survey(scene, 1), scene + ".yaml", {});
  const SimulatedSurvey sim = survey(scene, 8);
  double dr = 0;
  const double plain = submap_ate(sim, scene + ".yaml", {}, &dr);
  const double preset = submap_ate(sim, scene + "-large-drift.yaml", {});
  const double no_vote =
      submap_ate(sim, scene + "-large-drift.yaml", {"validation.pose_vote=false"});
  std::cout << scene << " submap ATE: small drift " << reference << " m; bias x8: DR " << dr
            << " m, " << scene << ".yaml " << plain << " m, large-drift preset " << preset
            << " m, without the pose vote " << no_vote << " m\n";
  EXPECT_GT(dr, 8.0);
  EXPECT_GT(plain, 5 * reference);  // beyond the fine registration's basin: the failure
  EXPECT_LT(preset, 2 * reference);
  EXPECT_GT(no_vote, 2 * reference);
}

INSTANTIATE_TEST_SUITE_P(BothScenes, SystematicDrift, ::testing::Values("pockmarks", "pipeline"));

TEST(LargeDrift, PairsAreAlsoFoundAtThePosesSolvedSoFar) {
  // Compass errors x 16 (189 m of accumulated DR error): by the end of the survey the DR
  // footprints of real crossings no longer overlap, even widened by the 40 m cap.
  const SimulatedSurvey sim = survey("pockmarks", 16);
  PipelineConfig cfg = load_pipeline_config(
      std::string(BATHYSLAM_SOURCE_DIR) + "/configs/pockmarks-large-drift.yaml", {});
  const PipelineResult with = run_pipeline(sim.survey, cfg, nullptr);
  cfg.overlap.predicted_poses = false;
  const PipelineResult without = run_pipeline(sim.survey, cfg, nullptr);
  auto has = [](const PipelineResult& r, int a, int b) {
    for (const PairReport& p : r.pairs)
      if (p.pair.target == a && p.pair.source == b) return true;
    return false;
  };
  int found = 0, right = 0;
  for (const PairReport& p : with.pairs) {
    if (has(without, p.pair.target, p.pair.source)) continue;
    ++found;
    right += p.accepted && p.truth_translation_error < 0.5;
  }
  std::cout << "pairs: " << with.pairs.size() << " with predicted poses, " << without.pairs.size()
            << " without; " << found << " found only at the solved poses, " << right
            << " of them accepted within 0.5 m of the truth\n";
  EXPECT_GE(found, 1);
  EXPECT_GE(right, 1);
  EXPECT_EQ(with.pairs.size(), without.pairs.size() + found);
}

TEST(LargeDrift, RefinementPassImprovesOnTheFirstPass) {
  // Every DR error x 2 bends the submaps; the earlier large-drift configuration (130 m
  // submaps, default degeneracy and loop-consistency bounds) starts its first pass from
  // predictions metres off; a second pass from the solved poses does better.
  const SimulatedSurvey sim = survey("pockmarks", 1, 2);
  const std::vector<std::string> cfg{"submaps.max_length=130", "registration.degeneracy_ratio=1e-3",
                                     "validation.loop_consistency_chi2=0"};
  std::vector<std::string> refine = cfg;
  refine.push_back("refine_passes=1");
  const double first = submap_ate(sim, "pockmarks-large-drift.yaml", cfg);
  const double refined = submap_ate(sim, "pockmarks-large-drift.yaml", refine);
  std::cout << "pockmarks drift x2, 130 m submaps: first pass " << first << " m, refined "
            << refined << " m\n";
  EXPECT_LT(refined, first);
}

TEST(LargeDrift, RefinePassesOutOfRangeIsAConfigError) {
  EXPECT_THROW(load_pipeline_config("", {"refine_passes=-1"}), ConfigError);
  EXPECT_THROW(load_pipeline_config("", {"refine_passes=11"}), ConfigError);
}

TEST(LargeDrift, PoseVoteBoundsMustBePositive) {
  EXPECT_THROW(load_pipeline_config("", {"validation.vote_distance=0"}), ConfigError);
  EXPECT_THROW(load_pipeline_config("", {"validation.vote_yaw=-1"}), ConfigError);
}

TEST(LargeDrift, NegativeDriftFactorsAreAnInputError) {
  SimulationConfig sc;
  sc.bias_factor = -1;
  EXPECT_THROW(simulate(sc), InputError);
}

}  // namespace
}  // namespace slam
