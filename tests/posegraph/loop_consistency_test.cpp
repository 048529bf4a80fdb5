// Pairwise consistency of loop closures (posegraph/loop_consistency.hpp) and the wrong-loop
// injection used to test it (posegraph/loop_injection.hpp), on synthetic graphs with truth.
#include "posegraph/loop_consistency.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "posegraph/loop_injection.hpp"
#include "synthetic_graph.hpp"

namespace slam {
namespace {

using Dof = PoseGraphOptions::Dof;

Matrix6d diag_information(double sigma_t, double sigma_r) {
  Matrix6d I = Matrix6d::Zero();
  I.diagonal() << Eigen::Vector3d::Constant(1 / (sigma_t * sigma_t)),
      Eigen::Vector3d::Constant(1 / (sigma_r * sigma_r));
  return I;
}

PoseGraphEdge edge(int a, int b, const Eigen::Isometry3d& T, const Matrix6d& info, bool loop) {
  PoseGraphEdge e;
  e.from = a, e.to = b, e.T_from_to = T, e.information = info, e.is_loop = loop;
  return e;
}

Eigen::Isometry3d along_x(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().x() = x;
  return T;
}

// Three nodes on a line: odometry 0->1->2, loops 0->2 and 1->2. The cycle
// Z(0,2) * Z(1,2)^-1 * P(1 -> 0) has error 1.0 - 0.8 - 0.5 = -0.3 m in x and the variance of
// three independent 0.1 m measurements (rotations are certain, so no lever-arm terms).
TEST(LoopConsistency, CycleChi2MatchesHandComputedValue) {
  PoseGraph g;
  for (int i = 0; i < 3; ++i) g.nodes.push_back({i, along_x(0.5 * i), i == 0});
  const Matrix6d info = diag_information(0.1, 1e-5);
  g.edges.push_back(edge(0, 1, along_x(0.5), info, false));
  g.edges.push_back(edge(1, 2, along_x(0.5), info, false));
  g.edges.push_back(edge(0, 2, along_x(1.0), info, true));
  g.edges.push_back(edge(1, 2, along_x(0.8), info, true));
  const double expected = 0.3 * 0.3 / (3 * 0.01);
  EXPECT_NEAR(loop_pair_chi2(g, 2, 3, Dof::kSix), expected, 1e-6 * expected);
  EXPECT_NEAR(loop_pair_chi2(g, 2, 3, Dof::kFour), expected, 1e-6 * expected);
  EXPECT_NEAR(loop_pair_chi2(g, 3, 2, Dof::kFour), expected, 1e-6 * expected);  // symmetric

  // A rotated frame: the same geometry seen from a yawed, shifted world must give the same chi2.
  PoseGraph h = g;
  const Eigen::Isometry3d W = make_pose(3, -2, 1, 0, 0, 0.7);
  for (PoseGraphNode& n : h.nodes) n.T_world_node = W * n.T_world_node;
  EXPECT_NEAR(loop_pair_chi2(h, 2, 3, Dof::kFour), expected, 1e-6 * expected);
}

// Lever arm: the odometry's yaw uncertainty moves the far end sideways. Two loops 0->2 that
// differ by 0.5 m in y, with a 2-edge 10 m odometry path between node 0 and itself... here
// the loops share both endpoints, so only their own covariances count: y variance 2 * 0.1^2.
TEST(LoopConsistency, SharedEndpointsUseOnlyTheLoopCovariances) {
  PoseGraph g;
  for (int i = 0; i < 3; ++i) g.nodes.push_back({i, along_x(10.0 * i), i == 0});
  const Matrix6d odo = diag_information(1.0, 0.05);  // poor odometry must not matter
  const Matrix6d reg = diag_information(0.1, 1e-5);
  g.edges.push_back(edge(0, 1, along_x(10), odo, false));
  g.edges.push_back(edge(1, 2, along_x(10), odo, false));
  Eigen::Isometry3d Z2 = along_x(20);
  Z2.translation().y() = 0.5;
  g.edges.push_back(edge(0, 2, along_x(20), reg, true));
  g.edges.push_back(edge(0, 2, Z2, reg, true));
  const double expected = 0.25 / (2 * 0.01);
  EXPECT_NEAR(loop_pair_chi2(g, 2, 3, Dof::kFour), expected, 1e-6 * expected);
}

TEST(LoopConsistency, DisconnectedOdometryIsUnknownNotInconsistent) {
  PoseGraph g;
  for (int i = 0; i < 4; ++i) g.nodes.push_back({i, along_x(i), i == 0});
  const Matrix6d info = diag_information(0.1, 0.01);
  g.edges.push_back(edge(0, 1, along_x(1), info, false));
  g.edges.push_back(edge(2, 3, along_x(1), info, false));  // no odometry 1 -> 2
  g.edges.push_back(edge(0, 2, along_x(2), info, true));
  g.edges.push_back(edge(0, 1, along_x(50), info, true));  // 2 -> 1 has no odometry path
  EXPECT_LT(loop_pair_chi2(g, 2, 3, Dof::kFour), 0);
  const LoopConsistencyResult r = check_loop_consistency(g, {});
  EXPECT_TRUE(r.rejected.empty());
  EXPECT_EQ(r.loops[0].checked, 0);
}

// The lawn-mower geometry with survey-like uncertainties: odometry 0.1 m and 0.01 rad per
// 10 m leg, loop closures 0.1 m and 0.005 rad (diagonal; the hand tests above cover coupling).
PoseGraph survey_graph(int rows, int cols, std::mt19937& rng) {
  PoseGraph g = testing::lawnmower_graph(rows, cols, rng, 0.01);
  for (PoseGraphEdge& e : g.edges)
    e.information = e.is_loop ? diag_information(0.1, 0.005) : diag_information(0.1, 0.01);
  return g;
}

struct Scores {
  double precision = 0, recall = 0;
  int false_rejections = 0;
};

Scores score(const std::vector<int>& rejected, const std::vector<InjectedLoop>& injected) {
  std::set<int> bad;
  for (const InjectedLoop& i : injected) bad.insert(i.edge);
  int hits = 0;
  for (int e : rejected) hits += bad.count(e);
  Scores s;
  s.precision = rejected.empty() ? 1.0 : double(hits) / rejected.size();
  s.recall = injected.empty() ? 1.0 : double(hits) / injected.size();
  s.false_rejections = static_cast<int>(rejected.size()) - hits;
  return s;
}

// Lawn-mower graph with noisy measurements drawn from their covariances: the clean graph loses
// (almost) nothing, and 20 % injected wrong loops are all found, for several seeds and both
// DOF settings.
class InjectedLoops : public ::testing::TestWithParam<std::tuple<int, Dof>> {};

TEST_P(InjectedLoops, AreRejectedAndRealLoopsKept) {
  const auto [seed, dof] = GetParam();
  std::mt19937 rng(seed);
  PoseGraph g = survey_graph(5, 8, rng);
  // Measurement noise drawn from each edge's covariance (e = L^-T z for information L L^T).
  std::normal_distribution<double> n(0.0, 1.0);
  for (PoseGraphEdge& e : g.edges) {
    Vector6d z;
    for (int i = 0; i < 6; ++i) z[i] = n(rng);
    const Matrix6d U = Eigen::LLT<Matrix6d>(e.information).matrixU();
    const Vector6d d = U.triangularView<Eigen::Upper>().solve(z);
    Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
    D.linear() = so3_exp(d.tail<3>());
    D.translation() = d.head<3>();
    e.T_from_to = e.T_from_to * D;
  }
  int loops = 0;
  for (const PoseGraphEdge& e : g.edges) loops += e.is_loop;
  ASSERT_GE(loops, 12);

  LoopConsistencyOptions options;
  options.dof = dof;
  const LoopConsistencyResult clean = check_loop_consistency(g, options);
  EXPECT_TRUE(clean.exact);
  // 120 pairs at a 99.9 % bound, first-order propagation: rare false rejections (seed 3: 2).
  EXPECT_LE(clean.rejected.size(), 2u);

  LoopInjectionOptions inject;
  inject.fraction = 0.2;
  inject.seed = 100 + seed;
  const std::vector<InjectedLoop> injected = inject_wrong_loops(g, inject);
  ASSERT_EQ(injected.size(), static_cast<std::size_t>(std::lround(0.2 * loops)));
  for (const InjectedLoop& i : injected) {
    EXPECT_TRUE(g.edges[i.edge].is_loop);
    EXPECT_GE(i.shift, inject.min_shift);
    EXPECT_LE(std::abs(i.yaw), inject.max_yaw);
  }
  const LoopConsistencyResult r = check_loop_consistency(g, options);
  const Scores s = score(r.rejected, injected);
  EXPECT_EQ(s.recall, 1.0);
  EXPECT_LE(s.false_rejections, static_cast<int>(clean.rejected.size()));
  for (const LoopVerdict& v : r.loops)
    if (!v.kept) {
      EXPECT_NE(v.reason.find("pairwise inconsistent"), std::string::npos) << v.reason;
      EXPECT_GT(v.conflicts_in_clique, 0);
      EXPECT_GT(v.worst_chi2, chi2_bound_999(dof));
    }
  std::printf(
      "seed %d dof %d: %zu loops + %zu injected, rejected %zu, precision %.2f recall %.2f\n", seed,
      dof == Dof::kFour ? 4 : 6, static_cast<std::size_t>(loops), injected.size(),
      r.rejected.size(), s.precision, s.recall);
}

INSTANTIATE_TEST_SUITE_P(Seeds, InjectedLoops,
                         ::testing::Combine(::testing::Values(1, 2, 3),
                                            ::testing::Values(Dof::kFour, Dof::kSix)));

// Wrong loops that agree with each other still lose against a larger consistent set.
TEST(LoopConsistency, MutuallyConsistentOutliersLoseToTheLargerSet) {
  std::mt19937 rng(7);
  PoseGraph g = survey_graph(4, 6, rng);
  int loops = 0;
  for (const PoseGraphEdge& e : g.edges) loops += e.is_loop;
  // Two copies of the same wrong measurement between nodes 0 and 11.
  const Eigen::Isometry3d T =
      g.nodes[0].T_world_node.inverse() * g.nodes[11].T_world_node * make_pose(5, 0, 0, 0, 0, 0.1);
  std::vector<int> wrong;
  for (int k = 0; k < 2; ++k) {
    wrong.push_back(static_cast<int>(g.edges.size()));
    g.edges.push_back(edge(0, 11, T, diag_information(0.1, 0.01), true));
  }
  const LoopConsistencyResult r = check_loop_consistency(g, {});
  EXPECT_EQ(r.clique_size, loops);
  EXPECT_EQ(r.rejected, wrong);
}

// Verdicts with the cache equal those without, field by field.
void expect_same(const LoopConsistencyResult& a, const LoopConsistencyResult& b) {
  EXPECT_EQ(a.rejected, b.rejected);
  EXPECT_EQ(a.clique_size, b.clique_size);
  ASSERT_EQ(a.loops.size(), b.loops.size());
  for (std::size_t i = 0; i < a.loops.size(); ++i) {
    EXPECT_EQ(a.loops[i].edge, b.loops[i].edge);
    EXPECT_EQ(a.loops[i].checked, b.loops[i].checked);
    EXPECT_EQ(a.loops[i].consistent, b.loops[i].consistent);
    EXPECT_EQ(a.loops[i].worst_chi2, b.loops[i].worst_chi2);  // bit for bit
    EXPECT_EQ(a.loops[i].reason, b.loops[i].reason);
  }
}

// The pipeline's use: the graph grows one loop at a time (with a wrong one among them) and is
// checked after each; then a loop is replaced at the same index (a refinement pass). With the
// cache every pair is computed once, and the verdicts are those of a fresh check each time.
TEST(LoopConsistency, CacheOnAGrowingGraphGivesTheFreshVerdicts) {
  std::mt19937 rng(5);
  PoseGraph full = survey_graph(4, 6, rng);
  const Eigen::Isometry3d wrong = full.nodes[0].T_world_node.inverse() *
                                  full.nodes[11].T_world_node * make_pose(5, 0, 0, 0, 0, 0.1);
  full.edges.push_back(edge(0, 11, wrong, diag_information(0.1, 0.01), true));
  PoseGraph g = full;
  g.edges.clear();
  LoopConsistencyCache cache;
  LoopConsistencyOptions options;
  options.num_threads = 2;
  int loops = 0;
  for (const PoseGraphEdge& e : full.edges) {
    g.edges.push_back(e);
    if (!e.is_loop) continue;
    ++loops;
    expect_same(check_loop_consistency(g, options, &cache), check_loop_consistency(g, {}));
  }
  ASSERT_GE(loops, 8);
  EXPECT_EQ(cache.computed(), static_cast<std::size_t>(loops * (loops - 1) / 2));
  const LoopConsistencyResult last = check_loop_consistency(g, options, &cache);
  EXPECT_EQ(last.rejected, std::vector<int>{static_cast<int>(g.edges.size()) - 1});

  // Replace the first loop by a wrong measurement: its pairs (loops - 1) are computed again.
  std::size_t first = 0;
  while (!g.edges[first].is_loop) ++first;
  g.edges[first].T_from_to = g.edges[first].T_from_to * make_pose(4, 3, 0, 0, 0, 0.2);
  const std::size_t before = cache.computed();
  const LoopConsistencyResult replaced = check_loop_consistency(g, options, &cache);
  expect_same(replaced, check_loop_consistency(g, {}));
  EXPECT_EQ(cache.computed() - before, static_cast<std::size_t>(loops - 1));
  EXPECT_NE(std::find(replaced.rejected.begin(), replaced.rejected.end(), static_cast<int>(first)),
            replaced.rejected.end());

  // Changed odometry: everything is computed again, still the fresh verdicts.
  g.edges[0].T_from_to = g.edges[0].T_from_to * make_pose(0.3, 0, 0, 0, 0, 0);
  expect_same(check_loop_consistency(g, options, &cache), check_loop_consistency(g, {}));
  EXPECT_EQ(cache.computed() - before,
            static_cast<std::size_t>(loops - 1 + loops * (loops - 1) / 2));
}

TEST(LoopConsistency, SearchBudgetIsReported) {
  std::mt19937 rng(3);
  PoseGraph g = testing::lawnmower_graph(4, 6, rng, 0.0);
  LoopConsistencyOptions options;
  options.max_search_nodes = 2;
  const LoopConsistencyResult r = check_loop_consistency(g, options);
  EXPECT_FALSE(r.exact);
  options.enabled = false;
  EXPECT_TRUE(check_loop_consistency(g, options).rejected.empty());
}

}  // namespace
}  // namespace slam
