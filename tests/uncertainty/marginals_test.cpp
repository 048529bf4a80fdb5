// pose_marginals: covariances of optimised poses against closed forms — a chain adds its
// edges' covariances, a loop closure combines two paths like parallel resistors, a yaw error
// acts through the lever arm of the next edge — in 4-DOF and 6-DOF; the gauge node is exact.
#include "posegraph/marginals.hpp"

#include <gtest/gtest.h>

#include "posegraph/variance_factors.hpp"

namespace slam {
namespace {

using Dof = PoseGraphOptions::Dof;

Eigen::Isometry3d along_x(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, 0, 0);
  return T;
}

// Nodes every L metres along x; odometry edges with translation sigma s and yaw sigma sy
// (roll, pitch as tight as yaw); optionally a loop edge 0 -> last with the chain's measurement.
PoseGraph chain(int n, double L, double s, double sy, double loop_sigma = 0) {
  PoseGraph g;
  for (int i = 0; i < n; ++i) g.nodes.push_back({i, along_x(i * L), i == 0});
  Vector6d var;
  var << s * s, s * s, s * s, sy * sy, sy * sy, sy * sy;
  for (int i = 0; i + 1 < n; ++i) {
    PoseGraphEdge e;
    e.from = i, e.to = i + 1;
    e.T_from_to = along_x(L);
    e.information = var.cwiseInverse().asDiagonal();
    g.edges.push_back(e);
  }
  if (loop_sigma > 0) {
    PoseGraphEdge e;
    e.from = 0, e.to = n - 1;
    e.T_from_to = along_x((n - 1) * L);
    Vector6d v = var;
    v.head<3>().setConstant(loop_sigma * loop_sigma);
    e.information = v.cwiseInverse().asDiagonal();
    e.is_loop = true;
    g.edges.push_back(e);
  }
  return g;
}

class Marginals : public ::testing::TestWithParam<Dof> {
 protected:
  PoseGraphOptions options() const {
    PoseGraphOptions o;
    o.dof = GetParam();
    o.loss = PoseGraphOptions::Loss::kNone;
    return o;
  }
};

TEST_P(Marginals, ChainAddsEdgeCovariancesAndGaugeIsExact) {
  // Yaw held tight: position variance is the sum over the edges, node k: k s^2.
  const PoseMarginals m = pose_marginals(chain(5, 10.0, 0.3, 1e-7), options());
  ASSERT_TRUE(m.valid) << m.message;
  EXPECT_FALSE(m.estimated[0]);
  EXPECT_EQ(m.covariance[0], Matrix6d::Zero());
  for (int k = 1; k < 5; ++k) {
    EXPECT_TRUE(m.estimated[k]);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(m.covariance[k](a, a), k * 0.09, 1e-6) << k << " " << a;
  }
}

TEST_P(Marginals, LoopClosureCombinesTwoPathsLikeParallelResistors) {
  // Node 4: chain 4 s^2 in parallel with the loop s^2 -> 4 s^2 * s^2 / (5 s^2) = 0.8 s^2.
  const double s = 0.5;
  const PoseMarginals m = pose_marginals(chain(5, 10.0, s, 1e-7, s), options());
  ASSERT_TRUE(m.valid);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(m.covariance[4](a, a), 0.8 * s * s, 1e-6);
  // Node 2, in the middle: 2 s^2 parallel to (2 + 1) s^2 -> 1.2 s^2.
  EXPECT_NEAR(m.covariance[2](1, 1), 1.2 * s * s, 1e-6);
}

TEST_P(Marginals, YawErrorActsThroughTheLeverArm) {
  // Node 2 = node 1 plus L along its heading: var(y2) = 2 s^2 + L^2 sy^2, var(yaw2) = 2 sy^2,
  // and y2 correlates with yaw2 through node 1's yaw: cov = L sy^2.
  const double L = 50, s = 0.1, sy = 0.01;
  const PoseMarginals m = pose_marginals(chain(3, L, s, sy), options());
  ASSERT_TRUE(m.valid);
  const Matrix6d& C = m.covariance[2];
  EXPECT_NEAR(C(1, 1), 2 * s * s + L * L * sy * sy, 1e-6);
  EXPECT_NEAR(C(5, 5), 2 * sy * sy, 1e-9);
  EXPECT_NEAR(C(1, 5), L * sy * sy, 1e-7);
  EXPECT_NEAR(C(0, 0), 2 * s * s, 1e-6);
}

TEST_P(Marginals, VerticalPriorBoundsTheChain) {
  // An absolute z prior of sigma p on every node: z no longer walks along the chain.
  const double p = 0.05;
  const PoseMarginals free = pose_marginals(chain(6, 10.0, 0.1, 1e-7), options());
  const PoseMarginals bound = pose_marginals(chain(6, 10.0, 0.1, 1e-7), options(), p);
  ASSERT_TRUE(free.valid && bound.valid);
  EXPECT_NEAR(free.covariance[5](2, 2), 5 * 0.01, 1e-6);
  EXPECT_LT(bound.covariance[5](2, 2), p * p);
  EXPECT_NEAR(bound.covariance[5](0, 0), free.covariance[5](0, 0), 1e-9);  // x untouched
}

TEST_P(Marginals, NodeWithoutEdgesIsNotEstimated) {
  PoseGraph g = chain(3, 10.0, 0.1, 0.01);
  g.nodes.push_back({3, along_x(40), false});
  const PoseMarginals m = pose_marginals(g, options());
  ASSERT_TRUE(m.valid);
  EXPECT_FALSE(m.estimated[3]);
}

TEST_P(Marginals, OdometryModelScaleErrorGrowsLinearlyNotAsTheSquareRoot) {
  // A DVL scale error s common to the survey: node k is off by s * k L along the track, so
  // var(x_k) = (s k L)^2 (coherent), plus the white part k * xy^2 * L; across track nothing.
  const double L = 100, s = 0.002, xy = 0.01;
  OdometryErrorModel model;
  model.scale_sigma = s;
  model.xy_per_sqrt_m = xy;
  const PoseMarginals m = pose_marginals(chain(5, L, 10.0, 1e-7), options(), 0, &model);
  ASSERT_TRUE(m.valid) << m.message;
  for (int k = 1; k < 5; ++k) {
    EXPECT_NEAR(m.covariance[k](0, 0), std::pow(s * k * L, 2) + k * xy * xy * L, 1e-6) << k;
    EXPECT_NEAR(m.covariance[k](1, 1), k * xy * xy * L, 1e-6) << k;
  }
}

TEST_P(Marginals, OdometryModelCompassDeviationShowsOnReciprocalLines) {
  // Out along +x (yaw 0), a turn, back along -x (yaw pi): the deviation eps = a cos(yaw) +
  // b sin(yaw) differs by 2a between the lines, so the edge over the turn is off in yaw by
  // -2a; on straight edges it cancels. With only a (sigma d) and no white noise, the yaw of
  // the return nodes has variance (2 d)^2, the outbound nodes none.
  const double d = 0.005;
  PoseGraph g;
  auto pose = [](double x, double y, double yaw) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(x, y, 0);
    return T;
  };
  const Eigen::Isometry3d P[4] = {pose(0, 0, 0), pose(100, 0, 0), pose(100, 50, kPi),
                                  pose(0, 50, kPi)};
  for (int i = 0; i < 4; ++i) g.nodes.push_back({i, P[i], i == 0});
  for (int i = 0; i + 1 < 4; ++i) {
    PoseGraphEdge e;
    e.from = i, e.to = i + 1;
    e.T_from_to = P[i].inverse() * P[i + 1];
    e.information = Matrix6d::Identity() * 1e4;
    g.edges.push_back(e);
  }
  OdometryErrorModel model;
  model.deviation_sigma = d;
  const PoseMarginals m = pose_marginals(g, options(), 0, &model);
  ASSERT_TRUE(m.valid) << m.message;
  EXPECT_NEAR(m.covariance[1](5, 5), 0.0, 1e-9);
  EXPECT_NEAR(m.covariance[2](5, 5), 4 * d * d, 1e-8);
  EXPECT_NEAR(m.covariance[3](5, 5), 4 * d * d, 1e-8);
}

TEST_P(Marginals, VarianceFactorsInflateLoopsThatDisagreeBeyondTheirSigmas) {
  // Two loop closures 0 -> 4 and 0 -> 3 whose measurements are 1 m off sideways in
  // opposite directions while they claim 0.1 m: the solution's residuals show the loops'
  // sigmas too small, so their factor is well above 1; consistent loops keep factor 1.
  PoseGraph g = chain(5, 10.0, 0.05, 1e-4, 0.1);
  PoseGraphEdge second = g.edges.back();
  second.to = 3;
  second.T_from_to = along_x(30.0);
  g.edges.push_back(second);
  const VarianceFactors consistent = estimate_variance_factors(g, options());
  EXPECT_DOUBLE_EQ(consistent.loops, 1.0);
  g.edges[g.edges.size() - 2].T_from_to.translation().y() += 1.0;
  g.edges.back().T_from_to.translation().y() -= 1.0;
  optimize_pose_graph(g, options());
  VarianceFactorOptions vce;
  vce.min_redundancy = 0.5;
  const VarianceFactors f = estimate_variance_factors(g, options(), vce);
  ASSERT_TRUE(f.estimated) << f.message;
  EXPECT_GT(f.loops, 10.0) << f.message;
  // Applied to a copy: the marginals widen, the graph itself is unchanged.
  const PoseMarginals before = pose_marginals(g, options());
  const PoseMarginals after = pose_marginals(scale_horizontal_covariances(g, f), options());
  EXPECT_GT(after.covariance[3](1, 1), before.covariance[3](1, 1));
}

INSTANTIATE_TEST_SUITE_P(Dofs, Marginals, ::testing::Values(Dof::kFour, Dof::kSix),
                         [](const auto& info) {
                           return info.param == Dof::kFour ? "FourDof" : "SixDof";
                         });

}  // namespace
}  // namespace slam
