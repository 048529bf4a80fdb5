// The refinement inside the pipeline: on a small pockmarks survey the refined navigation
// is closer to the truth than the submap graph's; its configuration block is checked at load.
#include <gtest/gtest.h>

#include <iostream>

#include "config/config_yaml.hpp"
#include "core/error.hpp"
#include "eval/trajectory_error.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/run_outputs.hpp"
#include "sim/simulator.hpp"

namespace slam {
namespace {

double nav_ate(const std::vector<NavSample>& nav, const std::vector<NavSample>& truth) {
  return nav_trajectory_error(nav, truth).ate_rms;
}

TEST(PipelineRefinement, RefinedNavigationBeatsTheSubmapGraph) {
  SimulationConfig sc;
  sc.seed = 13;
  const SimulatedSurvey sim = simulate(sc);
  PipelineConfig cfg;
  cfg.refinement.enabled = true;
  const PipelineResult r = run_pipeline(sim.survey, cfg, nullptr);
  ASSERT_TRUE(r.refinement.ran) << "solution check: " << r.solution_check.reason;
  // The same survey through the submap graph alone.
  PipelineConfig off = cfg;
  off.refinement.enabled = false;
  const PipelineResult g = run_pipeline(sim.survey, off, nullptr);
  const double dr = nav_ate(sim.survey.nav, *sim.survey.nav_truth);
  const double graph = nav_ate(g.nav_corrected, *sim.survey.nav_truth);
  const double refined = nav_ate(r.nav_corrected, *sim.survey.nav_truth);
  // Measured: DR 3.707 m, graph 0.266 m, refined 0.238 m (0.90 x). The graph's navigation has
  // improved twice since the 0.82 x bound was set (graph 0.292 m, refined 0.230 m: 0.79 x): the
  // transits re-integrated with the estimated compass deviation (0.274 m) and the continuous
  // track along the lines (0.266 m). The refinement stays off by default (issue 13).
  std::cout << "nav ATE: DR " << dr << " m, graph " << graph << " m, refined " << refined << " m\n";
  EXPECT_LT(refined, 0.95 * graph)
      << "DR " << dr << " m, graph " << graph << " m, refined " << refined << " m";
  EXPECT_NEAR(r.metrics_optimized.nav_ate.ate_rms, refined, 1e-9);  // the metrics use it
  // The graph's map scored beside it in the same run is the run without the refinement.
  ASSERT_TRUE(r.metrics_graph.valid);
  EXPECT_FALSE(g.metrics_graph.valid);
  EXPECT_NEAR(r.metrics_graph.nav_ate.ate_rms, graph, 1e-9);
  EXPECT_NEAR(r.metrics_graph.consistency.rms, g.metrics_optimized.consistency.rms, 1e-9);
  EXPECT_NE(metrics_json(r).find("\"submap_graph\""), std::string::npos);
  EXPECT_EQ(metrics_json(g).find("\"submap_graph\""), std::string::npos);
  // Every submap point placed by its own ping: the refined map has as many points.
  ASSERT_EQ(r.refinement.world_points.size(), r.submaps.size());
  for (std::size_t i = 0; i < r.submaps.size(); ++i)
    EXPECT_EQ(r.refinement.world_points[i].size(), r.submaps[i].cloud.size());
}

TEST(RefinementConfig, LossIsParsedIntoItsEnumWithTheAllowedValuesInTheError) {
  EXPECT_EQ(load_pipeline_config("", {"refinement.loss=huber"}).refinement.loss,
            RefineLoss::kHuber);
  try {
    load_pipeline_config("", {"refinement.loss=tukey"});
    FAIL() << "accepted an unknown loss";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("refinement.loss"), std::string::npos) << m;
    EXPECT_NE(m.find("allowed: huber, cauchy"), std::string::npos) << m;
  }
  EXPECT_THROW(load_pipeline_config("", {"refinement.knot_spacing=0"}), ConfigError);
  EXPECT_THROW(load_pipeline_config("", {"refinement.min_correspondence=5"}), ConfigError);
  EXPECT_THROW(load_pipeline_config("", {"refinement.knots=3"}), ConfigError);
  EXPECT_THROW(load_pipeline_config("", {"refinement.holdout_every=1"}), ConfigError);
  EXPECT_EQ(load_pipeline_config("", {"refinement.holdout_every=4"}).refinement.holdout_every, 4);
  // Written back as it was read.
  const PipelineConfig c =
      load_pipeline_config("", {"refinement.enabled=true", "refinement.loss=huber"});
  const std::string yaml = pipeline_config_yaml(c);
  EXPECT_NE(yaml.find("loss: huber"), std::string::npos);
}

}  // namespace
}  // namespace slam
