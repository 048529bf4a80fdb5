// End-to-end regression on small simulated surveys with known truth: the optimised
// submap poses must be at least twice as accurate as dead reckoning and the map
// more consistent.
#include <gtest/gtest.h>

#include "config/config_yaml.hpp"
#include "pipeline/pipeline.hpp"
#include "sim/simulator.hpp"

namespace slam {
namespace {

struct Scene {
  const char* scene;
  const char* config;
};
void PrintTo(const Scene& s, std::ostream* os) { *os << s.scene; }

class PipelineRegression : public ::testing::TestWithParam<Scene> {};

TEST_P(PipelineRegression, HalvesDeadReckoningAteAndImprovesConsistency) {
  SimulationConfig sc;
  sc.scene = GetParam().scene;
  sc.scale = "small";
  sc.seed = 3;
  const SimulatedSurvey sim = simulate(sc);
  const PipelineConfig cfg =
      load_pipeline_config(std::string(BATHYSLAM_SOURCE_DIR) + "/configs/" + GetParam().config);
  const Terrain& terrain = sim.terrain;
  const PipelineResult r = run_pipeline(sim.survey, cfg, nullptr,
                                        [&](double x, double y) { return terrain.height(x, y); });
  ASSERT_TRUE(r.metrics_dr.has_truth);
  const double dr = r.metrics_dr.submap_ate.ate_rms, opt = r.metrics_optimized.submap_ate.ate_rms;
  int accepted = 0;
  for (const auto& p : r.pairs) accepted += p.accepted;
  RecordProperty("ate_dr", std::to_string(dr));
  RecordProperty("ate_opt", std::to_string(opt));
  std::cout << GetParam().scene << ": " << r.submaps.size() << " submaps, " << r.pairs.size()
            << " pairs, " << accepted << " accepted; submap ATE DR " << dr << " m -> " << opt
            << " m; consistency " << r.metrics_dr.consistency.rms << " -> "
            << r.metrics_optimized.consistency.rms << " m (truth "
            << r.metrics_truth.consistency.rms << ")\n";
  EXPECT_GE(r.pairs.size(), 5u);
  EXPECT_GE(accepted, 4);
  EXPECT_GT(dr, 0.5);  // the survey really drifted
  EXPECT_LE(opt, 0.5 * dr);
  EXPECT_LT(r.metrics_optimized.consistency.rms, r.metrics_dr.consistency.rms);
  EXPECT_LT(r.metrics_optimized.nav_ate.ate_rms, r.metrics_dr.nav_ate.ate_rms);
  EXPECT_LT(r.metrics_optimized.height.rms, r.metrics_dr.height.rms);
  ASSERT_EQ(r.nav_corrected.size(), sim.survey.nav.size());
}

INSTANTIATE_TEST_SUITE_P(Scenes, PipelineRegression,
                         ::testing::Values(Scene{"pockmarks", "pockmarks.yaml"},
                                           Scene{"pipeline", "pipeline.yaml"}),
                         [](const auto& info) { return std::string(info.param.scene); });

TEST(PipelineDeterminism, SameInputSameAnswerAnyThreadCount) {
  SimulationConfig sc;
  sc.scene = "pockmarks";
  sc.seed = 5;
  const SimulatedSurvey sim = simulate(sc);
  PipelineConfig cfg =
      load_pipeline_config(std::string(BATHYSLAM_SOURCE_DIR) + "/configs/pockmarks.yaml");
  const PipelineResult a = run_pipeline(sim.survey, cfg, nullptr);
  const PipelineResult b = run_pipeline(sim.survey, cfg, nullptr);
  cfg = load_pipeline_config(std::string(BATHYSLAM_SOURCE_DIR) + "/configs/pockmarks.yaml",
                             {"num_threads=1"});
  const PipelineResult c = run_pipeline(sim.survey, cfg, nullptr);
  ASSERT_EQ(a.T_world_submap_opt.size(), b.T_world_submap_opt.size());
  ASSERT_EQ(a.T_world_submap_opt.size(), c.T_world_submap_opt.size());
  for (std::size_t i = 0; i < a.T_world_submap_opt.size(); ++i) {
    EXPECT_TRUE(a.T_world_submap_opt[i].isApprox(b.T_world_submap_opt[i], 1e-12)) << i;
    EXPECT_LT(
        (a.T_world_submap_opt[i].translation() - c.T_world_submap_opt[i].translation()).norm(),
        1e-4)
        << i;
  }
  EXPECT_EQ(a.metrics_optimized.consistency.rms, b.metrics_optimized.consistency.rms);
}

TEST(Simulator, IsReproduciblePerSeed) {
  SimulationConfig sc;
  sc.scene = "pipeline";
  sc.seed = 9;
  const SimulatedSurvey a = simulate(sc), b = simulate(sc);
  sc.seed = 10;
  const SimulatedSurvey c = simulate(sc);
  ASSERT_EQ(a.survey.pings.size(), b.survey.pings.size());
  EXPECT_EQ(a.survey.pings[100].beams[10].depth, b.survey.pings[100].beams[10].depth);
  EXPECT_EQ(a.survey.nav.back().x, b.survey.nav.back().x);
  EXPECT_NE(a.survey.nav.back().x, c.survey.nav.back().x);
}

TEST(Simulator, SoundingsLieOnTheTrueSeabedWithTrueNavigation) {
  SimulationConfig sc;
  sc.scene = "pockmarks";
  const SimulatedSurvey sim = simulate(sc);
  double ss = 0;
  std::size_t n = 0, spikes = 0;
  for (std::size_t i = 0; i < sim.survey.pings.size(); i += 10) {
    const Ping& p = sim.survey.pings[i];
    const Eigen::Isometry3d T = vehicle_pose(interpolate_nav(*sim.survey.nav_truth, p.time));
    for (std::size_t j = 0; j < p.beams.size(); ++j) {
      if (sim.spike_truth[i][j]) {
        ++spikes;
        continue;
      }
      const Eigen::Vector3d w = T * beam_point(p.beams[j]);
      const double e = w.z() - sim.terrain.height(w.x(), w.y());
      ss += e * e;
      ++n;
    }
  }
  ASSERT_GT(n, 10000u);
  EXPECT_LT(std::sqrt(ss / n), 0.15);  // sonar noise only
  EXPECT_GT(spikes, 0u);
}

}  // namespace
}  // namespace slam

namespace slam {
namespace {

// Point-to-point ICP slides into local minima near its guess on this seabed. Whatever it
// returns, the checks (basin test, chi2 pruning) must keep the map no worse than DR.
TEST(PipelineSafety, BadRegistrationsNeverMakeTheMapWorseThanDeadReckoning) {
  SimulationConfig sc;
  sc.scene = "pockmarks";
  sc.seed = 3;
  const SimulatedSurvey sim = simulate(sc);
  const PipelineConfig cfg = load_pipeline_config(
      std::string(BATHYSLAM_SOURCE_DIR) + "/configs/pockmarks.yaml", {"registration.method=icp"});
  const PipelineResult r = run_pipeline(sim.survey, cfg, nullptr);
  int basin_rejections = 0;
  for (const auto& p : r.pairs)
    basin_rejections += p.outcome == Verdict::kBasinMismatch ||
                        p.outcome == Verdict::kBasinNoConvergence ||
                        p.outcome == Verdict::kNoHorizontalBasin;
  std::cout << "icp: " << basin_rejections << " of " << r.pairs.size()
            << " pairs failed the basin test; submap ATE DR " << r.metrics_dr.submap_ate.ate_rms
            << " -> " << r.metrics_optimized.submap_ate.ate_rms << " m\n";
  EXPECT_GT(basin_rejections, 0);
  EXPECT_LE(r.metrics_optimized.submap_ate.ate_rms, 1.02 * r.metrics_dr.submap_ate.ate_rms);
}

}  // namespace
}  // namespace slam
