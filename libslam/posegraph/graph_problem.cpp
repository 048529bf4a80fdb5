#include "posegraph/graph_problem.hpp"

#include <stdexcept>

#include "posegraph/edge_terms.hpp"
#include "posegraph/odometry_terms.hpp"

namespace slam::posegraph_detail {

NodeBlocks blocks_of(const Eigen::Isometry3d& T) {
  NodeBlocks b;
  const Eigen::Quaterniond q(T.linear());
  for (int i = 0; i < 3; ++i) b.t[i] = b.p4[i] = T.translation()[i];
  for (int i = 0; i < 4; ++i) b.q[i] = q.coeffs()[i];
  const double yaw = rpy_of(T.linear())[2];
  b.p4[3] = yaw;
  b.q_rp = (Eigen::Quaterniond(Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ())) * q).normalized();
  return b;
}

Eigen::Isometry3d pose_of(const NodeBlocks& b, PoseGraphOptions::Dof dof) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (dof == PoseGraphOptions::Dof::kSix) {
    T.linear() = Eigen::Quaterniond(b.q[3], b.q[0], b.q[1], b.q[2]).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(b.t[0], b.t[1], b.t[2]);
  } else {
    const Eigen::Quaterniond qz(Eigen::AngleAxisd(b.p4[3], Eigen::Vector3d::UnitZ()));
    T.linear() = (qz * b.q_rp).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(b.p4[0], b.p4[1], b.p4[2]);
  }
  return T;
}

GraphProblem::GraphProblem(const PoseGraph& graph, const PoseGraphOptions& options,
                           const std::string& who)
    : six_(options.dof == PoseGraphOptions::Dof::kSix),
      has_terms_(options.estimates_odometry_terms()),
      manifold_owner_(six_ ? new ceres::EigenQuaternionManifold : nullptr) {
  quaternion_manifold_ = manifold_owner_.get();
  blocks_.reserve(graph.nodes.size());
  for (const PoseGraphNode& n : graph.nodes) blocks_.push_back(blocks_of(n.T_world_node));
  for (int k = 0; k < 3; ++k) terms_[k] = graph.odometry_terms[k];
  std::unique_ptr<ceres::LossFunction> loss_owner(make_loss(options));
  bool terms_edges = false;  // an odometry edge carries the terms
  ceres::LossFunction* loss = loss_owner.get();
  for (const PoseGraphEdge& e : graph.edges) {
    if (!e.enabled) continue;
    const int a = graph.index_of(e.from), b = graph.index_of(e.to);
    if (a < 0 || b < 0)
      throw std::invalid_argument(who + ": edge " + std::to_string(e.from) + "-" +
                                  std::to_string(e.to) + " refers to an unknown node");
    use_node(a);
    use_node(b);
    ceres::LossFunction* edge_loss = e.is_loop ? loss : nullptr;
    NodeBlocks &A = blocks_[a], &B = blocks_[b];
    ceres::CostFunction* cost = make_edge_cost(e, options, A.q_rp, B.q_rp);
    if (has_terms_ && !e.is_loop) {
      cost = with_terms(cost, graph, e, a, b);
      terms_edges = true;
      if (six_)
        edge_residuals_.push_back(
            problem_.AddResidualBlock(cost, nullptr, {A.t, A.q, B.t, B.q, terms_}));
      else
        edge_residuals_.push_back(problem_.AddResidualBlock(cost, nullptr, {A.p4, B.p4, terms_}));
      continue;
    }
    if (six_)
      edge_residuals_.push_back(problem_.AddResidualBlock(cost, edge_loss, A.t, A.q, B.t, B.q));
    else
      edge_residuals_.push_back(problem_.AddResidualBlock(cost, edge_loss, A.p4, B.p4));
    if (edge_loss) loss_owner.release();
  }
  has_terms_ = has_terms_ && terms_edges;
  if (has_terms_) add_terms_prior(options);
  bool any_fixed = false;
  for (const PoseGraphNode& n : graph.nodes) any_fixed |= n.fixed;
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
    if (!(graph.nodes[i].fixed || (!any_fixed && i == 0)) || !blocks_[i].used) continue;
    blocks_[i].constant = true;
    if (six_) {
      problem_.SetParameterBlockConstant(blocks_[i].t);
      problem_.SetParameterBlockConstant(blocks_[i].q);
    } else {
      problem_.SetParameterBlockConstant(blocks_[i].p4);
    }
  }
}

ceres::CostFunction* GraphProblem::with_terms(ceres::CostFunction* cost, const PoseGraph& graph,
                                              const PoseGraphEdge& e, int a, int b) {
  const double yaw_a = rpy_of(graph.nodes[a].T_world_node.linear())[2],
               yaw_b = rpy_of(graph.nodes[b].T_world_node.linear())[2];
  return new WithOdometryTerms(cost,
                               whitened_terms_derivative(e, e.information, yaw_a, yaw_b, six_));
}

// The prior on the estimated terms; a term whose prior is 0 is held at its value.
void GraphProblem::add_terms_prior(const PoseGraphOptions& options) {
  const Eigen::Vector3d sigma(options.scale_prior > 0 ? options.scale_prior : 1.0,
                              options.deviation_prior > 0 ? deg2rad(options.deviation_prior) : 1.0,
                              options.deviation_prior > 0 ? deg2rad(options.deviation_prior) : 1.0);
  problem_.AddResidualBlock(odometry_terms_prior(sigma), nullptr, terms_);
  std::vector<int> held;
  if (!(options.scale_prior > 0)) held.push_back(0);
  if (!(options.deviation_prior > 0)) held.insert(held.end(), {1, 2});
  if (!held.empty()) problem_.SetManifold(terms_, new ceres::SubsetManifold(3, held));
}

void GraphProblem::use_node(int i) {
  NodeBlocks& b = blocks_[i];
  if (b.used) return;
  b.used = true;
  if (six_) {
    problem_.AddParameterBlock(b.t, 3);
    problem_.AddParameterBlock(b.q, 4, quaternion_manifold_);
    manifold_owner_.release();
  } else {
    problem_.AddParameterBlock(b.p4, 4);
  }
}

}  // namespace slam::posegraph_detail
