// run_pipeline_releasing (`bathyslam run`, issue 18): the truth clouds on disk and the
// survey's beams released give exactly run_pipeline's answers; the scratch store is gone
// afterwards, and an unusable scratch location is an error naming it.
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "pipeline/pipeline.hpp"
#include "sim/simulator.hpp"
#include "support/scenes.hpp"
#include "support/test_util.hpp"

namespace slam {
namespace {

TEST(BoundedMemory, ReleasingRunGivesTheSameAnswersAndLeavesNoScratch) {
  const SimulatedSurvey& sim = slam_test::cached_survey("pockmarks", 3);
  PipelineConfig cfg;
  cfg.uncertainty.enabled = true;
  const auto seabed = [&](double x, double y) { return sim.terrain.height(x, y); };
  const PipelineResult a = run_pipeline(sim.survey, cfg, nullptr, seabed);
  Survey survey = sim.survey;
  slam_test::TempDir scratch;
  const PipelineResult b = run_pipeline_releasing(survey, cfg, nullptr, seabed, scratch.path());
  EXPECT_TRUE(std::filesystem::is_empty(scratch.path()));  // the store is gone
  EXPECT_EQ(survey.sounding_count(), sim.survey.sounding_count());
  std::size_t beams = 0;
  for (const Ping& p : survey.pings) beams += p.beams.size();
  EXPECT_EQ(beams, 0u);  // simulated beams carry no detection sigma: all released
  ASSERT_TRUE(a.metrics_truth.valid);
  ASSERT_EQ(a.T_world_submap_opt.size(), b.T_world_submap_opt.size());
  for (std::size_t i = 0; i < a.T_world_submap_opt.size(); ++i)
    EXPECT_EQ(a.T_world_submap_opt[i].matrix(), b.T_world_submap_opt[i].matrix()) << i;
  ASSERT_EQ(a.nav_corrected.size(), b.nav_corrected.size());
  for (std::size_t i = 0; i < a.nav_corrected.size(); ++i) {
    EXPECT_EQ(a.nav_corrected[i].x, b.nav_corrected[i].x) << i;
    EXPECT_EQ(a.nav_corrected[i].y, b.nav_corrected[i].y) << i;
    EXPECT_EQ(a.nav_corrected[i].depth, b.nav_corrected[i].depth) << i;
  }
  for (const auto& [x, y] : {std::pair(&a.metrics_dr, &b.metrics_dr),
                             std::pair(&a.metrics_optimized, &b.metrics_optimized),
                             std::pair(&a.metrics_truth, &b.metrics_truth)}) {
    EXPECT_EQ(x->consistency.rms, y->consistency.rms);
    EXPECT_EQ(x->consistency.cells, y->consistency.cells);
    EXPECT_EQ(x->height.rms, y->height.rms);
    EXPECT_EQ(x->nav_ate.ate_rms, y->nav_ate.ate_rms);
  }
  EXPECT_GT(a.metrics_truth.consistency.cells, 0);  // the truth map was scored from disk
  ASSERT_TRUE(a.uncertainty.computed);
  ASSERT_EQ(a.uncertainty.optimized.soundings.size(), b.uncertainty.optimized.soundings.size());
  for (std::size_t i = 0; i < a.uncertainty.optimized.soundings.size(); ++i) {
    EXPECT_EQ(a.uncertainty.optimized.soundings[i].thu, b.uncertainty.optimized.soundings[i].thu);
    EXPECT_EQ(a.uncertainty.optimized.soundings[i].tvu, b.uncertainty.optimized.soundings[i].tvu);
  }
  EXPECT_EQ(a.uncertainty.optimized.s44.meets, b.uncertainty.optimized.s44.meets);
}

TEST(BoundedMemory, UnusableScratchLocationIsAnErrorNamingIt) {
  const SimulatedSurvey& sim = slam_test::cached_survey("pockmarks", 3);
  Survey survey = sim.survey;
  slam_test::TempDir tmp;
  const std::filesystem::path missing = tmp / "no-such-dir";
  try {
    run_pipeline_releasing(survey, PipelineConfig{}, nullptr, nullptr, missing);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(missing));
}

}  // namespace
}  // namespace slam
