// pose_marginals: covariances of optimised poses against closed forms — a chain adds its
// edges' covariances, a loop closure combines two paths like parallel resistors, a yaw error
// acts through the lever arm of the next edge — in 4-DOF and 6-DOF; the gauge node is exact.
#include "posegraph/marginals.hpp"

#include <gtest/gtest.h>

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

INSTANTIATE_TEST_SUITE_P(Dofs, Marginals, ::testing::Values(Dof::kFour, Dof::kSix),
                         [](const auto& info) {
                           return info.param == Dof::kFour ? "FourDof" : "SixDof";
                         });

}  // namespace
}  // namespace slam
