// The truth-free check that the optimised navigation beats dead reckoning (loop
// cross-validation, pipeline/solution_check.hpp), on a survey whose registrations are right
// and on the same survey handed wrong ones.
#include <gtest/gtest.h>

#include <random>

#include "config/config_yaml.hpp"
#include "pipeline/factor_builder.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/submap_builder.hpp"
#include "sim/simulator.hpp"
#include "support/scenes.hpp"

namespace slam {
namespace {

const SimulatedSurvey& small_pockmarks() { return slam_test::cached_survey("pockmarks", 3); }

PipelineResult run(const std::vector<std::string>& overrides) {
  const PipelineConfig cfg = load_pipeline_config(
      std::string(BATHYSLAM_SOURCE_DIR) + "/configs/pockmarks.yaml", overrides);
  return run_pipeline(small_pockmarks().survey, cfg, nullptr);
}

TEST(SolutionCheck, KeepsAGoodSolution) {
  const PipelineResult r = run({});
  const SolutionCheck& c = r.solution_check;
  ASSERT_TRUE(c.ran);
  EXPECT_TRUE(c.passed) << c.reason;
  EXPECT_EQ(c.decision, "optimized");
  EXPECT_GE(c.folds, 2);
  EXPECT_LT(c.consistency_held_out, c.consistency_dr);
  EXPECT_LT(c.consistency_solved, c.consistency_dr);
  EXPECT_LT(r.metrics_optimized.nav_ate.ate_rms, 0.6 * r.metrics_dr.nav_ate.ate_rms);
}

// The check itself, on the submaps of a real simulated survey and a graph whose loop
// factors are built from the true relative poses: right, or each wrong by 4-10 m and 2-6 deg
// in a random direction (registrations settled in wrong minima), confidently.
struct TruthGraph {
  SubmapSet set;
  std::vector<Eigen::Isometry3d> T_dr;
  PoseGraph graph;
};

// Which loops the graph gets: every candidate pair (the truth, times the error); or one, on
// the pair whose dead-reckoning relative pose is furthest from the truth: the truth times the
// error, or dead reckoning's own relative pose times the error (a shift the seabed has to
// show, with nothing else corrected).
enum class Loops { kAll, kOneWhereDeadReckoningIsWorst, kOneShiftedFromDeadReckoning };

TruthGraph truth_graph(const PipelineConfig& cfg, double error_scale,
                       const SimulatedSurvey& survey = small_pockmarks(),
                       Loops loops = Loops::kAll) {
  const bool single_loop = loops != Loops::kAll;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  TruthGraph t;
  t.set = build_submaps(survey.survey, cfg);
  const int n = static_cast<int>(t.set.submaps.size());
  for (int i = 0; i < n; ++i) {
    t.T_dr.push_back(t.set.submaps[i].T_world_submap);
    t.graph.nodes.push_back({i, t.T_dr[i], i == 0});
  }
  for (int i = 0; i + 1 < n; ++i) {
    const double d = (t.T_dr[i + 1].translation() - t.T_dr[i].translation()).norm();
    t.graph.edges.push_back(odometry_edge(i, i + 1, t.T_dr[i], t.T_dr[i + 1], d, cfg.odometry));
  }
  std::pair<int, int> only{-1, -1};
  double worst_dr = -1;
  for (int i = 0; i < n && single_loop; ++i)
    for (int j = i + 2; j < n; ++j) {
      const Eigen::Isometry3d& Ti = t.set.truth_submaps[i].T_world_submap;
      const Eigen::Isometry3d& Tj = t.set.truth_submaps[j].T_world_submap;
      if ((Ti.translation() - Tj.translation()).head<2>().norm() > 60) continue;
      const double dr =
          ((t.T_dr[i].inverse() * t.T_dr[j]).translation() - (Ti.inverse() * Tj).translation())
              .norm();
      if (dr > worst_dr) worst_dr = dr, only = {i, j};
    }
  for (int i = 0; i < n; ++i)
    for (int j = i + 2; j < n; ++j) {
      const Eigen::Isometry3d& Ti = t.set.truth_submaps[i].T_world_submap;
      const Eigen::Isometry3d& Tj = t.set.truth_submaps[j].T_world_submap;
      if ((Ti.translation() - Tj.translation()).head<2>().norm() > 60) continue;
      if (single_loop && std::make_pair(i, j) != only) continue;
      PoseGraphEdge e;
      e.from = i, e.to = j;
      Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
      const double dir = 2 * M_PI * U(rng), shift = error_scale * (2 + 3 * U(rng));
      error.translate(Eigen::Vector3d(shift * std::cos(dir), shift * std::sin(dir), 0.0));
      const double yaw = error_scale * (1 + 2 * U(rng)) * (U(rng) < 0.5 ? -1 : 1);
      error.rotate(Eigen::AngleAxisd(yaw * M_PI / 180, Eigen::Vector3d::UnitZ()));
      e.T_from_to = (loops == Loops::kOneShiftedFromDeadReckoning ? t.T_dr[i].inverse() * t.T_dr[j]
                                                                  : Ti.inverse() * Tj) *
                    error;
      Vector6d sigma;
      sigma << 0.2, 0.2, 0.05, 1e-3, 1e-3, 1e-3;
      e.information = sigma.cwiseAbs2().cwiseInverse().asDiagonal();
      e.is_loop = true;
      t.graph.edges.push_back(e);
    }
  optimize_pose_graph(t.graph, cfg.graph);
  return t;
}

// RMS distance of the solved anchors from the truth (the truth's gauge: node 0 is fixed at
// its DR pose, which the simulator starts at the true pose).
double anchor_error(const TruthGraph& t) {
  double s = 0;
  for (std::size_t i = 0; i < t.graph.nodes.size(); ++i)
    s += (t.graph.nodes[i].T_world_node.translation() -
          t.set.truth_submaps[i].T_world_submap.translation())
             .squaredNorm();
  return std::sqrt(s / static_cast<double>(t.graph.nodes.size()));
}
double dr_anchor_error(const TruthGraph& t) {
  double s = 0;
  for (std::size_t i = 0; i < t.T_dr.size(); ++i)
    s += (t.T_dr[i].translation() - t.set.truth_submaps[i].T_world_submap.translation())
             .squaredNorm();
  return std::sqrt(s / static_cast<double>(t.T_dr.size()));
}

TEST(SolutionCheck, JudgesRightAndWrongLoopsWithoutTheTruth) {
  const PipelineConfig cfg =
      load_pipeline_config(std::string(BATHYSLAM_SOURCE_DIR) + "/configs/pockmarks.yaml");
  const TruthGraph right = truth_graph(cfg, 0.0);
  ASSERT_LT(anchor_error(right), 0.5 * dr_anchor_error(right));
  const SolutionCheck good = check_solution(right.graph, right.T_dr, right.set.submaps, cfg);
  ASSERT_TRUE(good.ran);
  EXPECT_GE(good.loops, 8);
  EXPECT_TRUE(good.passed) << good.reason;
  EXPECT_LT(good.consistency_held_out, good.consistency_dr);

  const TruthGraph wrong = truth_graph(cfg, 2.0);
  ASSERT_GT(anchor_error(wrong), dr_anchor_error(wrong))
      << "the wrong loops must make it worse than DR";
  const SolutionCheck bad = check_solution(wrong.graph, wrong.T_dr, wrong.set.submaps, cfg);
  ASSERT_TRUE(bad.ran);
  EXPECT_FALSE(bad.passed);
  EXPECT_EQ(bad.decision, "dead reckoning");
  EXPECT_GT(bad.consistency_held_out, bad.consistency_dr);

  PipelineConfig off = cfg;
  off.validation.solution_check = false;
  EXPECT_FALSE(check_solution(wrong.graph, wrong.T_dr, wrong.set.submaps, off).ran);
}

// One loop cannot be held out of its own solve, and its in-sample fit flatters it: on flat
// mud a loop that shifts a pair by metres from where dead reckoning put it fits the seabed
// better than dead reckoning did (the shift changes which soundings overlap). So the pipeline
// keeps only its vertical offset (hold_single_loop_horizontal), and the check then asks the
// in-sample fit to show at least check_min_gain.
TEST(SolutionCheck, ASingleLoopKeepsOnlyItsVerticalOffset) {
  const PipelineConfig cfg =
      load_pipeline_config(std::string(BATHYSLAM_SOURCE_DIR) + "/configs/pockmarks.yaml");
  const SimulatedSurvey& mud = slam_test::cached_survey("random", 101);  // flat mud, ship
  TruthGraph wrong = truth_graph(cfg, 1.0, mud, Loops::kOneShiftedFromDeadReckoning);
  const PoseGraphEdge* loop = nullptr;
  for (const PoseGraphEdge& e : wrong.graph.edges)
    if (e.is_loop) loop = &e;
  ASSERT_NE(loop, nullptr);
  const double moved =
      (wrong.graph.nodes[loop->to].T_world_node.translation() - wrong.T_dr[loop->to].translation())
          .norm();
  ASSERT_GT(moved, 1.0);
  const SolutionCheck flattered = check_solution(wrong.graph, wrong.T_dr, wrong.set.submaps, cfg);
  ASSERT_EQ(flattered.loops, 1);
  EXPECT_LT(flattered.consistency_solved, 0.99 * flattered.consistency_dr)
      << "the wrong loop no longer flatters itself: the in-sample test alone would do";

  // The loop's z is kept: give it a vertical offset of 0.3 m to check that it survives.
  const double dz = 0.3;
  PoseGraphEdge& e = wrong.graph.edges[static_cast<std::size_t>(loop - wrong.graph.edges.data())];
  e.T_from_to.translation().z() += dz;
  const double z_before = e.T_from_to.translation().z();
  ASSERT_TRUE(hold_single_loop_horizontal(wrong.graph, wrong.T_dr, cfg.graph));
  EXPECT_NEAR(e.T_from_to.translation().z(), z_before, 1e-12);
  for (std::size_t i = 0; i < wrong.graph.nodes.size(); ++i) {
    const Eigen::Isometry3d& T = wrong.graph.nodes[i].T_world_node;
    EXPECT_LT((T.translation() - wrong.T_dr[i].translation()).head<2>().norm(), 1e-3) << i;
    EXPECT_LT(std::abs(rpy_of(T.linear())[2] - rpy_of(wrong.T_dr[i].linear())[2]), 1e-5) << i;
  }
  const Eigen::Isometry3d rel = wrong.graph.nodes[loop->from].T_world_node.inverse() *
                                wrong.graph.nodes[loop->to].T_world_node;
  const Eigen::Isometry3d rel_dr = wrong.T_dr[loop->from].inverse() * wrong.T_dr[loop->to];
  EXPECT_GT(rel.translation().z() - rel_dr.translation().z(),
            0.5 * (z_before - rel_dr.translation().z()))
      << "the vertical offset is kept (the odometry shares it)";

  // A single loop that changes nothing shows no gain: dead reckoning, and the reason says why.
  TruthGraph idle = truth_graph(cfg, 0.0, mud, Loops::kOneShiftedFromDeadReckoning);
  for (std::size_t i = 0; i < idle.graph.nodes.size(); ++i)
    idle.graph.nodes[i].T_world_node = idle.T_dr[i];
  const SolutionCheck none = check_solution(idle.graph, idle.T_dr, idle.set.submaps, cfg);
  EXPECT_FALSE(none.passed);
  EXPECT_EQ(none.decision, "dead reckoning");
  EXPECT_NE(none.reason.find("single loop"), std::string::npos) << none.reason;
  // A graph with more loops is not touched.
  TruthGraph many = truth_graph(cfg, 0.0);
  EXPECT_FALSE(hold_single_loop_horizontal(many.graph, many.T_dr, cfg.graph));

  // On pockmarks one right loop, unheld, shows its correction and is kept.
  const TruthGraph right =
      truth_graph(cfg, 0.0, small_pockmarks(), Loops::kOneWhereDeadReckoningIsWorst);
  const SolutionCheck good = check_solution(right.graph, right.T_dr, right.set.submaps, cfg);
  ASSERT_TRUE(good.ran);
  EXPECT_EQ(good.loops, 1);
  EXPECT_TRUE(good.passed) << good.reason;
  EXPECT_LT(good.consistency_solved, 0.99 * good.consistency_dr);
}

}  // namespace
}  // namespace slam
