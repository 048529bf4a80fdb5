// solve_and_prune: a wrong loop among consistent ones is switched off (pairwise or after the
// solve) and the solved poses come back to the truth; consistent loops all stay on.
#include "pipeline/graph_pruning.hpp"

#include <gtest/gtest.h>

namespace slam {
namespace {

// A square loop of 8 poses 20 m apart, odometry edges from the truth with a small bias, and
// loop edges between every pose and the one 4 steps on (the truth), plus optionally one wrong.
PoseGraph square(std::vector<Eigen::Isometry3d>* truth, bool wrong_loop) {
  PoseGraph g;
  for (int i = 0; i < 8; ++i) {
    const double a = 0.25 * M_PI * i;
    truth->push_back(make_pose(40 * std::cos(a), 40 * std::sin(a), -20, 0, 0, a + M_PI / 2));
  }
  Vector6d odo_sigma, loop_sigma;
  odo_sigma << 0.3, 0.3, 0.05, 0.001, 0.001, 0.01;
  loop_sigma << 0.1, 0.1, 0.05, 0.001, 0.001, 0.005;
  const Matrix6d odo_info = odo_sigma.cwiseInverse().cwiseAbs2().asDiagonal();
  const Matrix6d loop_info = loop_sigma.cwiseInverse().cwiseAbs2().asDiagonal();
  Eigen::Isometry3d drift = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 8; ++i) {
    g.nodes.push_back({i, drift * (*truth)[i], i == 0});
    drift = make_pose(0.4, -0.3, 0, 0, 0, 0.01) * drift;  // dead-reckoning drift
  }
  for (int i = 0; i + 1 < 8; ++i) {
    PoseGraphEdge e;
    e.from = i, e.to = i + 1;
    e.T_from_to = (*truth)[i].inverse() * (*truth)[i + 1];
    e.information = odo_info;
    e.label = "odom";
    g.edges.push_back(e);
  }
  for (int i = 0; i < 4; ++i) {
    PoseGraphEdge e;
    e.from = i, e.to = i + 4;
    e.T_from_to = (*truth)[i].inverse() * (*truth)[i + 4];
    e.information = loop_info;
    e.is_loop = true;
    e.label = "loop " + std::to_string(i);
    g.edges.push_back(e);
  }
  if (wrong_loop) {
    PoseGraphEdge e;
    e.from = 1, e.to = 6;
    e.T_from_to = make_pose(6, -5, 0, 0, 0, 0.08) * (*truth)[1].inverse() * (*truth)[6];
    e.information = loop_info;
    e.is_loop = true;
    e.label = "wrong";
    g.edges.push_back(e);
  }
  return g;
}

double worst_error(const PoseGraph& g, const std::vector<Eigen::Isometry3d>& truth) {
  double worst = 0;
  for (std::size_t i = 0; i < truth.size(); ++i)
    worst =
        std::max(worst, (g.nodes[i].T_world_node.translation() - truth[i].translation()).norm());
  return worst;
}

TEST(SolveAndPrune, ConsistentLoopsStayOn) {
  std::vector<Eigen::Isometry3d> truth;
  PoseGraph g = square(&truth, false);
  PoseGraphOptions o;
  LoopConsistencyOptions c;
  const PrunedSolve r = solve_and_prune(g, o, c);
  EXPECT_TRUE(r.switched_off.empty());
  for (const PoseGraphEdge& e : g.edges) EXPECT_TRUE(e.enabled) << e.label;
  EXPECT_LT(worst_error(g, truth), 0.05);
  ASSERT_EQ(r.chi2.size(), g.edges.size());
  for (double x : r.chi2) EXPECT_LT(x, loop_chi2_bound(o.dof));
}

TEST(SolveAndPrune, WrongLoopIsSwitchedOffAndThePosesRecover) {
  for (const bool pairwise : {true, false}) {
    std::vector<Eigen::Isometry3d> truth;
    PoseGraph g = square(&truth, true);
    PoseGraphOptions o;
    LoopConsistencyOptions c;
    c.enabled = pairwise;
    const PrunedSolve r = solve_and_prune(g, o, c);
    ASSERT_EQ(r.switched_off.size(), 1u) << "pairwise " << pairwise;
    const PrunedEdge& off = r.switched_off[0];
    EXPECT_EQ(g.edges[off.edge].label, "wrong");
    EXPECT_FALSE(g.edges[off.edge].enabled);
    EXPECT_EQ(off.verdict, pairwise ? Verdict::kPairwiseInconsistent : Verdict::kGraphInconsistent);
    EXPECT_FALSE(off.reason.empty());
    EXPECT_LT(worst_error(g, truth), 0.05) << "pairwise " << pairwise;
  }
}

}  // namespace
}  // namespace slam
