// optimize_pose_graph / edge_chi2: information weighting by hand, Jacobians against numeric
// differentiation, and recovery of a known truth from perturbed starts (4-DOF and 6-DOF).
#include "posegraph/pose_graph.hpp"

#include <gtest/gtest.h>

#include "posegraph/edge_residual.hpp"
#include "posegraph/information.hpp"
#include "posegraph/synthetic_graph.hpp"

namespace slam {
namespace {

using Dof = PoseGraphOptions::Dof;
using Objective = PoseGraphOptions::Objective;

// Two nodes whose edge error is exactly e = (t_err, w): T_world_to = T_world_from * T_m * T_err.
PoseGraph two_node_graph(const Vector6d& e, const Matrix6d& info) {
  PoseGraph g;
  g.nodes.resize(2);
  g.nodes[0].id = 0;
  g.nodes[1].id = 1;
  g.nodes[0].T_world_node = make_pose(1.0, -2.0, 0.5, 0.1, -0.2, 0.7);
  PoseGraphEdge edge;
  edge.from = 0;
  edge.to = 1;
  edge.T_from_to = make_pose(3.0, 0.4, -0.3, 0.05, 0.02, -0.4);
  edge.information = info;
  Eigen::Isometry3d T_err = Eigen::Isometry3d::Identity();
  T_err.linear() = so3_exp(e.tail<3>());
  T_err.translation() = e.head<3>();
  g.nodes[1].T_world_node = g.nodes[0].T_world_node * edge.T_from_to * T_err;
  g.edges.push_back(edge);
  return g;
}

double hand_quadratic_form(const Eigen::VectorXd& e, const Eigen::MatrixXd& A) {
  double s = 0;
  for (int i = 0; i < e.size(); ++i)
    for (int j = 0; j < e.size(); ++j) s += e[i] * A(i, j) * e[j];
  return s;
}

Eigen::VectorXd raw_params(const Eigen::Isometry3d& T, Dof dof) {
  Eigen::VectorXd p(dof == Dof::kSix ? 7 : 4);
  p.head<3>() = T.translation();
  if (dof == Dof::kSix)
    p.tail<4>() = Eigen::Quaterniond(T.linear()).coeffs();
  else
    p[3] = rpy_of(T.linear())[2];
  return p;
}

Eigen::Quaterniond roll_pitch_part(const Eigen::Isometry3d& T) {
  const double yaw = rpy_of(T.linear())[2];
  return Eigen::Quaterniond(Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ())) *
         Eigen::Quaterniond(T.linear());
}

TEST(InformationWeighting, Chi2MatchesHandComputedQuadraticForm) {
  std::mt19937 rng(7);
  const Matrix6d info = testing::random_information(rng);
  ASSERT_GT((info - Matrix6d(info.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 0.1);
  Vector6d e;
  e << 0.3, -0.2, 0.1, 0.05, -0.08, 0.12;
  const PoseGraph g = two_node_graph(e, info);
  const double expected = hand_quadratic_form(e, info);
  EXPECT_NEAR(edge_chi2(g, g.edges[0]), expected, 1e-9 * expected);

  // The solver's 6-DOF residual: |r|^2 = e^T info e (U = L^T, not L as in Ceres' example).
  PoseGraphOptions six;
  six.dof = Dof::kSix;
  const EdgeResidual r =
      evaluate_edge_residual(g.edges[0], six, raw_params(g.nodes[0].T_world_node, Dof::kSix),
                             raw_params(g.nodes[1].T_world_node, Dof::kSix));
  EXPECT_NEAR(r.residual.squaredNorm(), expected, 1e-9 * expected);
  const Matrix6d L = Eigen::LLT<Matrix6d>(info).matrixL();
  EXPECT_GT(std::abs((L * e).squaredNorm() - expected), 1e-3 * expected)
      << "test needs an information where the L-vs-L^T mistake shows";
}

TEST(InformationWeighting, FourDofUsesTheMarginal) {
  std::mt19937 rng(11);
  const Matrix6d cov = testing::random_information(rng);  // any SPD matrix will do
  const Matrix6d info = cov.inverse();
  const int idx[4] = {0, 1, 2, 5};
  Eigen::Matrix4d cov4;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) cov4(r, c) = cov(idx[r], idx[c]);
  const Eigen::Matrix4d info4 = cov4.inverse();
  EXPECT_LT((four_dof_information(info) - info4).norm(), 1e-8 * info4.norm());

  // A yaw-and-translation-only error, evaluated through the 4-DOF residual.
  Vector6d e;
  e << 0.2, 0.1, -0.3, 0, 0, 0.15;
  PoseGraph g = two_node_graph(e, info);
  // 4-DOF nodes: zero roll/pitch so that e has no roll/pitch part.
  g.nodes[0].T_world_node = make_pose(1, 2, 3, 0, 0, 0.3);
  g.edges[0].T_from_to = make_pose(2, -1, 0.5, 0, 0, -0.6);
  Eigen::Isometry3d T_err = make_pose(e[0], e[1], e[2], 0, 0, e[5]);
  g.nodes[1].T_world_node = g.nodes[0].T_world_node * g.edges[0].T_from_to * T_err;
  PoseGraphOptions four;
  four.dof = Dof::kFour;
  const EdgeResidual r =
      evaluate_edge_residual(g.edges[0], four, raw_params(g.nodes[0].T_world_node, Dof::kFour),
                             raw_params(g.nodes[1].T_world_node, Dof::kFour));
  const Eigen::Vector4d e4(e[0], e[1], e[2], e[5]);
  const double expected = hand_quadratic_form(e4, info4);
  EXPECT_NEAR(r.residual.squaredNorm(), expected, 1e-9 * expected);
  EXPECT_NEAR(edge_chi2(g, g.edges[0], Dof::kFour), expected, 1e-9 * expected);
  EXPECT_NEAR(edge_chi2(g, g.edges[0], Dof::kSix), edge_chi2(g, g.edges[0]), 0.0);
}

struct JacobianCase {
  const char* name;
  Dof dof;
  Objective objective;
};

class EdgeJacobian : public ::testing::TestWithParam<JacobianCase> {};

TEST_P(EdgeJacobian, MatchesCentralDifferences) {
  const JacobianCase c = GetParam();
  std::mt19937 rng(3);
  PoseGraphOptions options;
  options.dof = c.dof;
  options.objective = c.objective;
  PoseGraphEdge edge;
  edge.T_from_to = make_pose(1.5, -0.7, 0.2, 0.1, 0.3, -1.1);
  edge.information = testing::random_information(rng, 5.0);
  const Eigen::Isometry3d Ta = make_pose(0.3, 0.2, -1.0, 0.2, -0.1, 2.5);
  const Eigen::Isometry3d Tb = Ta * edge.T_from_to * make_pose(0.1, -0.2, 0.15, 0.2, -0.1, 0.3);
  const Eigen::Quaterniond rp_a = roll_pitch_part(Ta), rp_b = roll_pitch_part(Tb);
  const Eigen::VectorXd pa = raw_params(Ta, c.dof), pb = raw_params(Tb, c.dof);
  const EdgeResidual at = evaluate_edge_residual(edge, options, pa, pb, rp_a, rp_b);
  ASSERT_GT(at.residual.norm(), 1e-2);
  const double h = 1e-6;
  for (int side = 0; side < 2; ++side) {
    const Eigen::MatrixXd& J = side == 0 ? at.J_from : at.J_to;
    for (int k = 0; k < pa.size(); ++k) {
      Eigen::VectorXd ap = pa, am = pa, bp = pb, bm = pb;
      (side == 0 ? ap : bp)[k] += h;
      (side == 0 ? am : bm)[k] -= h;
      const Eigen::VectorXd numeric =
          (evaluate_edge_residual(edge, options, ap, bp, rp_a, rp_b).residual -
           evaluate_edge_residual(edge, options, am, bm, rp_a, rp_b).residual) /
          (2 * h);
      EXPECT_LT((J.col(k) - numeric).norm(), 1e-6 * std::max(1.0, numeric.norm()))
          << "side " << side << " parameter " << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Residuals, EdgeJacobian,
    ::testing::Values(JacobianCase{"SixLog", Dof::kSix, Objective::kLog},
                      JacobianCase{"SixG2o", Dof::kSix, Objective::kG2o},
                      JacobianCase{"SixChordal", Dof::kSix, Objective::kChordal},
                      JacobianCase{"FourLog", Dof::kFour, Objective::kLog},
                      JacobianCase{"FourG2o", Dof::kFour, Objective::kG2o}),
    [](const ::testing::TestParamInfo<JacobianCase>& i) { return std::string(i.param.name); });

struct RecoveryCase {
  const char* name;
  Dof dof;
  Objective objective;
};

class Recovery : public ::testing::TestWithParam<RecoveryCase> {};

TEST_P(Recovery, KnownTruthFromPerturbedStart) {
  const RecoveryCase c = GetParam();
  std::mt19937 rng(42);
  const bool four = c.dof == Dof::kFour;
  const PoseGraph truth = testing::lawnmower_graph(4, 6, rng, four ? 0.05 : 0.3);
  PoseGraph g = truth;
  testing::perturb(g, rng, 1.0, 0.1, four);
  const auto [dt0, dr0] = testing::max_pose_error(truth, g);
  ASSERT_GT(dt0, 1.0);
  PoseGraphOptions options;
  options.dof = c.dof;
  options.objective = c.objective;
  options.loss = PoseGraphOptions::Loss::kNone;
  const PoseGraphSummary s = optimize_pose_graph(g, options);
  EXPECT_TRUE(s.converged) << s.message;
  EXPECT_GT(s.initial_cost, 1.0);
  EXPECT_LT(s.final_cost, 1e-12);
  const auto [dt, dr] = testing::max_pose_error(truth, g);
  EXPECT_LT(dt, 1e-6);
  EXPECT_LT(dr, 1e-7);
  EXPECT_TRUE(g.nodes[0].T_world_node.isApprox(truth.nodes[0].T_world_node, 1e-15));
  for (const PoseGraphEdge& e : g.edges) EXPECT_LT(edge_chi2(g, e), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(
    Graphs, Recovery,
    ::testing::Values(RecoveryCase{"FourDofLog", Dof::kFour, Objective::kLog},
                      RecoveryCase{"FourDofG2o", Dof::kFour, Objective::kG2o},
                      RecoveryCase{"SixDofLog", Dof::kSix, Objective::kLog},
                      RecoveryCase{"SixDofG2o", Dof::kSix, Objective::kG2o},
                      RecoveryCase{"SixDofChordal", Dof::kSix, Objective::kChordal}),
    [](const ::testing::TestParamInfo<RecoveryCase>& i) { return std::string(i.param.name); });

// One loop edge 20 m wrong: the robust loss limits its pull; switching it off removes it.
class OutlierLoop : public ::testing::TestWithParam<Dof> {};

TEST_P(OutlierLoop, RobustLossAndDisabledEdges) {
  std::mt19937 rng(5);
  const PoseGraph truth = testing::lawnmower_graph(4, 6, rng, 0.05);
  PoseGraph bad = truth;
  PoseGraphEdge outlier;
  outlier.from = 2;
  outlier.to = 20;
  outlier.T_from_to = truth.nodes[2].T_world_node.inverse() * truth.nodes[20].T_world_node *
                      make_pose(20, -15, 3, 0, 0, 0.8);
  outlier.information = Matrix6d::Identity() * 10;
  outlier.is_loop = true;
  bad.edges.push_back(outlier);
  PoseGraphOptions options;
  options.dof = GetParam();

  PoseGraph plain = bad;
  options.loss = PoseGraphOptions::Loss::kNone;
  optimize_pose_graph(plain, options);
  PoseGraph robust = bad;
  options.loss = PoseGraphOptions::Loss::kCauchy;
  optimize_pose_graph(robust, options);
  const double err_plain = testing::max_pose_error(truth, plain).first;
  const double err_robust = testing::max_pose_error(truth, robust).first;
  EXPECT_GT(err_plain, 0.5);
  EXPECT_LT(err_robust, 0.2 * err_plain);

  PoseGraph off = bad;
  off.edges.back().enabled = false;
  testing::perturb(off, rng, 0.5, 0.05, true);
  optimize_pose_graph(off, options);
  EXPECT_LT(testing::max_pose_error(truth, off).first, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Dofs, OutlierLoop, ::testing::Values(Dof::kFour, Dof::kSix),
                         [](const ::testing::TestParamInfo<Dof>& i) {
                           return std::string(i.param == Dof::kFour ? "Four" : "Six");
                         });

TEST(PoseGraphSolver, FixedNodesAndThreadCountDoNotChangeTheAnswer) {
  std::mt19937 rng(9);
  PoseGraph truth = testing::lawnmower_graph(5, 8, rng, 0.2);
  for (PoseGraphEdge& e : truth.edges) {  // noisy measurements: a non-trivial optimum
    std::normal_distribution<double> n(0.0, 0.05);
    e.T_from_to = e.T_from_to * make_pose(n(rng), n(rng), n(rng), n(rng), n(rng), n(rng));
  }
  truth.nodes[0].fixed = false;
  truth.nodes[7].fixed = true;
  PoseGraph start = truth;
  testing::perturb(start, rng, 0.5, 0.05, false);
  PoseGraphOptions options;
  options.dof = Dof::kSix;
  PoseGraph one = start, two = start;
  options.num_threads = 1;
  const PoseGraphSummary s1 = optimize_pose_graph(one, options);
  options.num_threads = 2;
  const PoseGraphSummary s2 = optimize_pose_graph(two, options);
  EXPECT_EQ(s1.iterations, s2.iterations);
  EXPECT_EQ(s1.final_cost, s2.final_cost);
  for (size_t i = 0; i < one.nodes.size(); ++i)
    EXPECT_TRUE(one.nodes[i].T_world_node.matrix() == two.nodes[i].T_world_node.matrix()) << i;
  EXPECT_TRUE(one.nodes[7].T_world_node.matrix() == start.nodes[7].T_world_node.matrix());
  EXPECT_FALSE(one.nodes[0].T_world_node.isApprox(start.nodes[0].T_world_node, 1e-6));
}

}  // namespace
}  // namespace slam
