#include "posegraph/pose_graph.hpp"

#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <chrono>
#include <memory>
#include <stdexcept>

#include "posegraph/edge_terms.hpp"
#include "posegraph/information.hpp"
#include "posegraph/solver_threads.hpp"

namespace slam {
namespace {

// Parameter blocks of one node. kSix: t and q (Eigen order x, y, z, w) on the quaternion
// manifold. kFour: p = (x, y, z, yaw); roll and pitch live in the constant q_rp, so that
// R = Rz(yaw) * q_rp reproduces the initial rotation exactly before the first step.
struct NodeBlocks {
  double t[3];
  double q[4];
  double p4[4];
  Eigen::Quaterniond q_rp;
  bool used = false;
  bool constant = false;  ///< gauge: pose left untouched, bit for bit
};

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

}  // namespace

namespace posegraph_detail {
ceres::LossFunction* make_loss(const PoseGraphOptions& o) {
  switch (o.loss) {
    case PoseGraphOptions::Loss::kNone:
      return nullptr;
    case PoseGraphOptions::Loss::kHuber:
      return new ceres::HuberLoss(o.loss_scale);
    case PoseGraphOptions::Loss::kCauchy:
      return new ceres::CauchyLoss(o.loss_scale);
  }
  return nullptr;
}
}  // namespace posegraph_detail

int PoseGraph::index_of(int id) const {
  // Ids are usually positions; fall back to a scan otherwise.
  if (id >= 0 && id < static_cast<int>(nodes.size()) && nodes[id].id == id) return id;
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].id == id) return static_cast<int>(i);
  return -1;
}

namespace {
Vector6d edge_error(const PoseGraph& graph, const PoseGraphEdge& edge) {
  const int a = graph.index_of(edge.from), b = graph.index_of(edge.to);
  if (a < 0 || b < 0) throw std::invalid_argument("edge_chi2: edge refers to an unknown node");
  const Eigen::Isometry3d T_err = edge.T_from_to.inverse() * graph.nodes[a].T_world_node.inverse() *
                                  graph.nodes[b].T_world_node;
  Vector6d e;
  e.head<3>() = T_err.translation();
  e.tail<3>() = so3_log(T_err.linear());
  return e;
}
}  // namespace

double edge_chi2(const PoseGraph& graph, const PoseGraphEdge& edge) {
  const Vector6d e = edge_error(graph, edge);
  return e.dot(edge.information * e);
}

double edge_chi2(const PoseGraph& graph, const PoseGraphEdge& edge, PoseGraphOptions::Dof dof) {
  if (dof == PoseGraphOptions::Dof::kSix) return edge_chi2(graph, edge);
  const Vector6d e = edge_error(graph, edge);
  const Eigen::Vector4d e4(e[0], e[1], e[2], e[5]);
  return e4.dot(four_dof_information(edge.information) * e4);
}

PoseGraphSummary optimize_pose_graph(PoseGraph& graph, const PoseGraphOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  PoseGraphSummary out;
  const bool six = options.dof == PoseGraphOptions::Dof::kSix;
  using Objective = PoseGraphOptions::Objective;
  if (options.objective == Objective::kChordal && !six)
    throw std::invalid_argument("pose graph: the chordal objective needs Dof::kSix");

  std::vector<NodeBlocks> blocks;
  blocks.reserve(graph.nodes.size());
  for (const PoseGraphNode& n : graph.nodes) blocks.push_back(blocks_of(n.T_world_node));

  ceres::Problem problem;
  // Owned here until the problem takes them (Ceres deletes each shared object once).
  std::unique_ptr<ceres::Manifold> manifold_owner(six ? new ceres::EigenQuaternionManifold
                                                      : nullptr);
  ceres::Manifold* quaternion_manifold = manifold_owner.get();
  auto use_node = [&](int i) {
    NodeBlocks& b = blocks[i];
    if (b.used) return;
    b.used = true;
    if (six) {
      problem.AddParameterBlock(b.t, 3);
      problem.AddParameterBlock(b.q, 4, quaternion_manifold);
      manifold_owner.release();
    } else {
      problem.AddParameterBlock(b.p4, 4);
    }
  };
  std::unique_ptr<ceres::LossFunction> loss_owner(posegraph_detail::make_loss(options));
  ceres::LossFunction* loss = loss_owner.get();
  for (const PoseGraphEdge& e : graph.edges) {
    if (!e.enabled) continue;
    const int a = graph.index_of(e.from), b = graph.index_of(e.to);
    if (a < 0 || b < 0)
      throw std::invalid_argument("pose graph: edge " + std::to_string(e.from) + "-" +
                                  std::to_string(e.to) + " refers to an unknown node");
    use_node(a);
    use_node(b);
    ceres::LossFunction* edge_loss = e.is_loop ? loss : nullptr;
    NodeBlocks &A = blocks[a], &B = blocks[b];
    ceres::CostFunction* cost = posegraph_detail::make_edge_cost(e, options, A.q_rp, B.q_rp);
    if (six)
      problem.AddResidualBlock(cost, edge_loss, A.t, A.q, B.t, B.q);
    else
      problem.AddResidualBlock(cost, edge_loss, A.p4, B.p4);
    if (edge_loss) loss_owner.release();
  }

  // Gauge: the fixed nodes, or the first node if none is fixed. Without it the problem is
  // invariant to a global transform and the normal equations are singular.
  bool any_fixed = false;
  for (const PoseGraphNode& n : graph.nodes) any_fixed |= n.fixed;
  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    if (!(graph.nodes[i].fixed || (!any_fixed && i == 0)) || !blocks[i].used) continue;
    blocks[i].constant = true;
    if (six) {
      problem.SetParameterBlockConstant(blocks[i].t);
      problem.SetParameterBlockConstant(blocks[i].q);
    } else {
      problem.SetParameterBlockConstant(blocks[i].p4);
    }
  }

  if (problem.NumResidualBlocks() == 0) {
    out.converged = true;
    out.message = "no enabled edges";
    out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
  }

  ceres::Solver::Options so;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = options.function_tolerance;
  so.gradient_tolerance = options.gradient_tolerance;
  so.parameter_tolerance = options.parameter_tolerance;
  so.initial_trust_region_radius = options.initial_trust_region_radius;
  so.use_nonmonotonic_steps = options.nonmonotonic_steps;
  // Ceres sums costs and gradients over threads in a run-dependent order, which changes the
  // last bits and can change the iterate count; single-threaded evaluation keeps results
  // identical for any num_threads (the sparse Cholesky dominates the time anyway).
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  {
    const ScopedSolverThreads cholmod_threads(options.num_threads);
    ceres::Solve(so, &problem, &summary);
  }

  for (size_t i = 0; i < graph.nodes.size(); ++i)
    if (blocks[i].used && !blocks[i].constant)
      graph.nodes[i].T_world_node = pose_of(blocks[i], options.dof);

  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.message = summary.message;
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace slam
