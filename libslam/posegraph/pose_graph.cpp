#include "posegraph/pose_graph.hpp"

#include <ceres/loss_function.h>
#include <ceres/solver.h>

#include <chrono>
#include <memory>
#include <stdexcept>

#include "posegraph/edge_terms.hpp"
#include "posegraph/graph_problem.hpp"
#include "posegraph/information.hpp"
#include "posegraph/solver_threads.hpp"

namespace slam {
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

namespace {

ceres::Solver::Options solver_options(const PoseGraphOptions& options) {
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
  return so;
}

}  // namespace

PoseGraphSummary optimize_pose_graph(PoseGraph& graph, const PoseGraphOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  PoseGraphSummary out;
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  if (options.objective == PoseGraphOptions::Objective::kChordal &&
      options.dof != PoseGraphOptions::Dof::kSix)
    throw std::invalid_argument("pose graph: the chordal objective needs Dof::kSix");
  posegraph_detail::GraphProblem gp(graph, options, "pose graph");
  if (gp.problem().NumResidualBlocks() == 0) {
    out.converged = true;
    out.message = "no enabled edges";
    out.time_s = elapsed();
    return out;
  }
  ceres::Solver::Summary summary;
  {
    const ScopedSolverThreads cholmod_threads(options.num_threads);
    ceres::Solve(solver_options(options), &gp.problem(), &summary);
  }
  const std::vector<posegraph_detail::NodeBlocks>& blocks = gp.blocks();
  for (size_t i = 0; i < graph.nodes.size(); ++i)
    if (blocks[i].used && !blocks[i].constant)
      graph.nodes[i].T_world_node = posegraph_detail::pose_of(blocks[i], options.dof);
  if (const double* g = gp.odometry_terms()) {
    graph.odometry_terms = Eigen::Vector3d(g[0], g[1], g[2]);
    out.odometry_terms_estimated = true;
    out.odometry_terms = graph.odometry_terms;
  }
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.message = summary.message;
  out.time_s = elapsed();
  return out;
}

}  // namespace slam
