#pragma once
// The Ceres problem of a pose graph, built in one place for the solver (pose_graph.cpp) and
// the marginal covariances (marginals.cpp). Private to libslam/posegraph/*.cpp (includes
// Ceres).
#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "posegraph/pose_graph.hpp"

namespace slam::posegraph_detail {

/// Parameter blocks of one node. kSix: t and q (Eigen order x, y, z, w) on the Eigen
/// quaternion manifold, whose plus is Exp(delta) * q (a world-frame rotation). kFour:
/// p = (x, y, z, yaw); roll and pitch live in the constant q_rp, so that R = Rz(yaw) * q_rp
/// reproduces the initial rotation exactly before the first step (a yaw step is a rotation
/// about world z).
struct NodeBlocks {
  double t[3];
  double q[4];
  double p4[4];
  Eigen::Quaterniond q_rp;
  bool used = false;      ///< touched by an enabled edge
  bool constant = false;  ///< gauge: pose left untouched, bit for bit
};

NodeBlocks blocks_of(const Eigen::Isometry3d& T);
Eigen::Isometry3d pose_of(const NodeBlocks& b, PoseGraphOptions::Dof dof);

/// One parameter-block set per node that an enabled edge touches (in edge order), one
/// residual per enabled edge (options' robust loss on loop edges only), and the gauge: the
/// fixed nodes, or the first node if none is fixed (without it the problem is invariant to a
/// global transform and its normal equations are singular).
class GraphProblem {
 public:
  /// Throws std::invalid_argument naming `who` for an edge to an unknown node.
  GraphProblem(const PoseGraph& graph, const PoseGraphOptions& options, const std::string& who);
  GraphProblem(const GraphProblem&) = delete;
  GraphProblem& operator=(const GraphProblem&) = delete;

  ceres::Problem& problem() { return problem_; }
  std::vector<NodeBlocks>& blocks() { return blocks_; }
  bool six() const { return six_; }
  /// The block holding node i's position: z is its element 2 in both parameterisations.
  double* position(std::size_t i) { return six_ ? blocks_[i].t : blocks_[i].p4; }
  /// The residual block of each enabled edge, in edge order.
  const std::vector<ceres::ResidualBlockId>& edge_residuals() const { return edge_residuals_; }
  /// The survey-wide odometry terms (scale, a, b) when the options estimate them
  /// (posegraph/odometry_terms.hpp), else nullptr.
  const double* odometry_terms() const { return has_terms_ ? terms_ : nullptr; }

 private:
  void use_node(int i);
  ceres::CostFunction* with_terms(ceres::CostFunction* cost, const PoseGraph& graph,
                                  const PoseGraphEdge& e, int a, int b);
  void add_terms_prior(const PoseGraphOptions& options);

  bool six_;
  bool has_terms_ = false;
  double terms_[3] = {0, 0, 0};
  std::vector<NodeBlocks> blocks_;
  std::vector<ceres::ResidualBlockId> edge_residuals_;
  ceres::Problem problem_;
  // Owned here until the problem takes them (Ceres deletes each shared object once).
  std::unique_ptr<ceres::Manifold> manifold_owner_;
  ceres::Manifold* quaternion_manifold_ = nullptr;
};

}  // namespace slam::posegraph_detail
