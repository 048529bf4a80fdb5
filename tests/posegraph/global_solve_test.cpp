// Chordal initialisation, SE-Sync's objective and the global solve on the benchmark files.
#include "posegraph/global_solve.hpp"

#include <gtest/gtest.h>

#include "posegraph/chordal_init.hpp"
#include "posegraph/data_dir.hpp"
#include "posegraph/edge_residual.hpp"
#include "posegraph/g2o_io.hpp"
#include "posegraph/sesync_objective.hpp"
#include "posegraph/synthetic_graph.hpp"

namespace slam {
namespace {

TEST(SeSyncObjective, ChordalResidualEqualsFrobeniusForm) {
  std::mt19937 rng(4);
  PoseGraphEdge e;
  e.T_from_to = make_pose(1, 2, -1, 0.4, -0.3, 2.0);
  e.information = testing::random_information(rng, 3.0);
  PoseGraph g;
  g.nodes.resize(2);
  g.nodes[1].id = 1;
  g.nodes[0].T_world_node = make_pose(0.5, 0.1, 0.2, 0.3, 0.2, -1.0);
  g.nodes[1].T_world_node = make_pose(2, 1, 0, -0.5, 0.9, 2.5);  // rotation error > 90 deg
  e.to = 1;
  g.edges.push_back(e);
  const SeSyncWeights w = sesync_weights(e.information);
  const Eigen::Matrix3d Ra = g.nodes[0].T_world_node.linear(),
                        Rb = g.nodes[1].T_world_node.linear();
  const Eigen::Vector3d ta = g.nodes[0].T_world_node.translation();
  const Eigen::Vector3d tb = g.nodes[1].T_world_node.translation();
  const double f = w.kappa * (Rb - Ra * e.T_from_to.linear()).squaredNorm() +
                   w.tau * (tb - ta - Ra * e.T_from_to.translation()).squaredNorm();
  EXPECT_NEAR(sesync_objective(g), f, 1e-12 * f);
  PoseGraphOptions o;
  o.dof = PoseGraphOptions::Dof::kSix;
  o.objective = PoseGraphOptions::Objective::kChordal;
  auto params = [](const Eigen::Isometry3d& T) {
    Eigen::VectorXd p(7);
    p << T.translation(), Eigen::Quaterniond(T.linear()).coeffs();
    return p;
  };
  const EdgeResidual r = evaluate_edge_residual(e, o, params(g.nodes[0].T_world_node),
                                                params(g.nodes[1].T_world_node));
  EXPECT_NEAR(r.residual.squaredNorm(), f, 1e-10 * f);
}

TEST(SeSyncObjective, WeightsAsSeSyncDerivesThem) {
  // g2o information diag(100 I, 25 I): tau = 3 / (3 / 100), kappa = 3 / (2 * 3 / 25).
  Vector6d d;
  d << 100, 100, 100, 25.0 / 4, 25.0 / 4, 25.0 / 4;  // ours = D * g2o * D
  const SeSyncWeights w = sesync_weights(Matrix6d(d.asDiagonal()));
  EXPECT_DOUBLE_EQ(w.tau, 100.0);
  EXPECT_DOUBLE_EQ(w.kappa, 12.5);
}

TEST(ChordalInit, ExactMeasurementsGiveTheTruth) {
  std::mt19937 rng(8);
  const PoseGraph truth = testing::lawnmower_graph(4, 5, rng, 0.5);
  PoseGraph g = truth;
  testing::perturb(g, rng, 20.0, 2.0, false);  // far from the truth: rotations arbitrary
  const ChordalInitResult r = chordal_initialize(g);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.num_components, 1);
  const auto [dt, dr] = testing::max_pose_error(truth, g);
  EXPECT_LT(dt, 1e-8);
  EXPECT_LT(dr, 1e-9);
}

// Reference optimum of a benchmark file: the global solve from the file's poses.
GlobalSolveResult reference(const PoseGraph& input, GlobalSolveOptions::Objective obj) {
  PoseGraph g = input;
  GlobalSolveOptions o;
  o.objective = obj;
  return solve_pose_graph_globally(g, o);
}

class GridFromPerturbedStarts : public ::testing::TestWithParam<const char*> {};

TEST_P(GridFromPerturbedStarts, ReachTheOptimum) {
  SLAM_REQUIRE_POSEGRAPH_FILE(path, std::string(GetParam()) + ".g2o");
  const PoseGraph input = read_g2o(path);
  for (const auto obj :
       {GlobalSolveOptions::Objective::kMl, GlobalSolveOptions::Objective::kChordal}) {
    const GlobalSolveResult ref = reference(input, obj);
    ASSERT_TRUE(ref.converged);
    EXPECT_LT(ref.final_objective, ref.initial_objective);
    std::mt19937 rng(17);
    for (int trial = 0; trial < 3; ++trial) {
      PoseGraph g = input;
      testing::perturb(g, rng, 2.0, 1.0, false);  // 1 rad rotations: far outside a local basin
      GlobalSolveOptions o;
      o.objective = obj;
      const GlobalSolveResult r = solve_pose_graph_globally(g, o);
      EXPECT_GT(r.initial_objective, 10 * ref.final_objective);
      EXPECT_NEAR(r.final_objective, ref.final_objective, 1e-6 * ref.final_objective)
          << GetParam() << " trial " << trial;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Files, GridFromPerturbedStarts,
                         ::testing::Values("tinyGrid3D", "smallGrid3D"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           return std::string(i.param);
                         });

TEST(GlobalSolve, MlFromChordalInitIsNoWorseThanFromChordalOptimum) {
  SLAM_REQUIRE_POSEGRAPH_FILE(path, "smallGrid3D.g2o");
  const PoseGraph input = read_g2o(path);
  PoseGraph chordal_opt = input;
  GlobalSolveOptions c;
  c.objective = GlobalSolveOptions::Objective::kChordal;
  solve_pose_graph_globally(chordal_opt, c);
  // ml solve started from the chordal optimum (no re-initialisation, no chordal stage)...
  GlobalSolveOptions from_opt;
  from_opt.chordal_init = false;
  from_opt.chordal_stage = false;
  const GlobalSolveResult a = solve_pose_graph_globally(chordal_opt, from_opt);
  // ...against the default ml solve from the file's poses.
  PoseGraph g = input;
  const GlobalSolveResult b = solve_pose_graph_globally(g, GlobalSolveOptions{});
  // Equal up to the solver's function tolerance (1e-6 relative per step, Ceres' default).
  EXPECT_LE(b.g2o_chi2, a.g2o_chi2 * (1 + 1e-6));
  EXPECT_EQ(b.chordal_solve.iterations, 0);
}

struct FStar {
  const char* file;
  double f_star;  // SE-Sync, IJRR 2019, Table 2 (3 significant digits)
};

class SeSyncOptimum : public ::testing::TestWithParam<FStar> {};

TEST_P(SeSyncOptimum, ChordalObjectiveWithinPointOnePercent) {
  SLAM_REQUIRE_POSEGRAPH_FILE(path, GetParam().file);
  PoseGraph g = read_g2o(path);
  GlobalSolveOptions o;
  o.objective = GlobalSolveOptions::Objective::kChordal;
  const GlobalSolveResult r = solve_pose_graph_globally(g, o);
  // f* is given to 3 digits: allow its rounding (0.05%) on top of the 0.1%.
  EXPECT_NEAR(r.sesync_f, GetParam().f_star, 1.5e-3 * GetParam().f_star) << GetParam().file;
}

INSTANTIATE_TEST_SUITE_P(Benchmarks, SeSyncOptimum,
                         ::testing::Values(FStar{"sphere2500.g2o", 1.687e3},
                                           FStar{"torus3D.g2o", 2.423e4},
                                           FStar{"parking-garage.g2o", 1.263e0}),
                         [](const ::testing::TestParamInfo<FStar>& i) {
                           std::string s = i.param.file;
                           s = s.substr(0, s.find('.'));
                           for (char& ch : s)
                             if (ch == '-') ch = '_';
                           return s;
                         });

}  // namespace
}  // namespace slam
