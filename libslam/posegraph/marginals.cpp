#include "posegraph/marginals.hpp"

#include <ceres/autodiff_cost_function.h>
#include <ceres/covariance.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <utility>

#include "posegraph/edge_terms.hpp"
#include "posegraph/graph_problem.hpp"
#include "posegraph/information.hpp"
#include "posegraph/odometry_terms.hpp"

namespace slam {
namespace {

// Absolute prior on one coordinate: r = (x - x0) / sigma.
struct CoordinatePrior {
  CoordinatePrior(double x0, double sigma) : x0(x0), sigma(sigma) {}
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = (x[2] - T(x0)) / T(sigma);
    return true;
  }
  double x0, sigma;
};

using posegraph_detail::GraphProblem;
using posegraph_detail::NodeBlocks;
using posegraph_detail::odometry_terms_prior;
using posegraph_detail::whitened_terms_derivative;
using posegraph_detail::WithOdometryTerms;

// An absolute prior on the z of every used node (see pose_marginals).
void add_vertical_priors(GraphProblem& gp, double sigma) {
  for (std::size_t i = 0; i < gp.blocks().size(); ++i) {
    if (!gp.blocks()[i].used) continue;
    double* x = gp.position(i);
    auto* prior = new CoordinatePrior(x[2], sigma);
    ceres::CostFunction* cost =
        gp.six() ? static_cast<ceres::CostFunction*>(
                       new ceres::AutoDiffCostFunction<CoordinatePrior, 1, 3>(prior))
                 : new ceres::AutoDiffCostFunction<CoordinatePrior, 1, 4>(prior);
    gp.problem().AddResidualBlock(cost, nullptr, x);
  }
}

// The covariance blocks of every estimated (used, not constant) node.
std::vector<std::pair<const double*, const double*>> wanted_blocks(GraphProblem& gp) {
  std::vector<std::pair<const double*, const double*>> wanted;
  for (const NodeBlocks& b : gp.blocks()) {
    if (!b.used || b.constant) continue;
    if (gp.six()) {
      wanted.emplace_back(b.t, b.t);
      wanted.emplace_back(b.t, b.q);
      wanted.emplace_back(b.q, b.q);
    } else {
      wanted.emplace_back(b.p4, b.p4);
    }
  }
  return wanted;
}

// Node b's covariance in the left-perturbation order (x, y, z, rx, ry, rz).
Matrix6d node_covariance(const ceres::Covariance& covariance, const NodeBlocks& b, bool six) {
  Matrix6d C = Matrix6d::Zero();
  if (six) {
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> tt, tq, qq;
    covariance.GetCovarianceBlockInTangentSpace(b.t, b.t, tt.data());
    covariance.GetCovarianceBlockInTangentSpace(b.t, b.q, tq.data());
    covariance.GetCovarianceBlockInTangentSpace(b.q, b.q, qq.data());
    // The manifold's tangent is half the rotation vector (q = [cos|d|, sin|d| d/|d|] q_hat
    // turns by 2|d|): the rotation rows and columns are twice the tangent's.
    C.block<3, 3>(0, 0) = tt;
    C.block<3, 3>(0, 3) = 2 * tq;
    C.block<3, 3>(3, 0) = 2 * tq.transpose();
    C.block<3, 3>(3, 3) = 4 * qq;
  } else {
    Eigen::Matrix<double, 4, 4, Eigen::RowMajor> P;
    covariance.GetCovarianceBlock(b.p4, b.p4, P.data());
    const int idx[4] = {0, 1, 2, 5};
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) C(idx[r], idx[c]) = P(r, c);
  }
  return C;
}

// Replaces the odometry residuals of `gp` (the k-th residual block is the graph's k-th
// enabled edge) by the error model's: its own information plus the survey-wide terms.
void use_odometry_model(GraphProblem& gp, const PoseGraph& graph, const PoseGraphOptions& options,
                        const OdometryErrorModel& odometry, double* survey_terms) {
  const std::vector<ceres::ResidualBlockId>& ids = gp.edge_residuals();
  const Eigen::Vector3d sigma(std::max(1e-9, odometry.scale_sigma),
                              std::max(1e-9, odometry.deviation_sigma),
                              std::max(1e-9, odometry.deviation_sigma));
  gp.problem().AddResidualBlock(odometry_terms_prior(sigma), nullptr, survey_terms);
  std::size_t k = 0;
  for (const PoseGraphEdge& e : graph.edges) {
    if (!e.enabled) continue;
    const ceres::ResidualBlockId id = ids[k++];
    if (e.is_loop) continue;
    const int a = graph.index_of(e.from), b = graph.index_of(e.to);
    NodeBlocks &A = gp.blocks()[a], &B = gp.blocks()[b];
    PoseGraphEdge m = e;
    m.information =
        odometry_model_covariance(e, odometry_model_track(e, a, b, odometry), odometry).inverse();
    const Eigen::MatrixXd UB =
        whitened_terms_derivative(e, m.information, rpy_of(graph.nodes[a].T_world_node.linear())[2],
                                  rpy_of(graph.nodes[b].T_world_node.linear())[2], gp.six());
    ceres::CostFunction* cost =
        new WithOdometryTerms(posegraph_detail::make_edge_cost(m, options, A.q_rp, B.q_rp), UB);
    gp.problem().RemoveResidualBlock(id);
    if (gp.six())
      gp.problem().AddResidualBlock(cost, nullptr, {A.t, A.q, B.t, B.q, survey_terms});
    else
      gp.problem().AddResidualBlock(cost, nullptr, {A.p4, B.p4, survey_terms});
  }
}

}  // namespace

Matrix6d odometry_model_covariance(const PoseGraphEdge& e, double d, const OdometryErrorModel& m) {
  const Matrix6d cov = e.information.ldlt().solve(Matrix6d::Identity());
  const double var_xy = std::max(1e-6, m.xy_per_sqrt_m * m.xy_per_sqrt_m * d +
                                           m.yaw_per_sqrt_m * m.yaw_per_sqrt_m * d * d * d / 3.0);
  const double var_yaw =
      std::max(1e-12, m.yaw_per_sqrt_m * m.yaw_per_sqrt_m * d + 2 * m.yaw_sigma * m.yaw_sigma);
  Vector6d var;
  var << var_xy, var_xy, cov(2, 2), cov(3, 3), cov(4, 4), var_yaw;
  return var.asDiagonal();
}

Eigen::Matrix<double, 6, 3> odometry_model_derivative(const PoseGraphEdge& e, double yaw_from,
                                                      double yaw_to) {
  return posegraph_detail::odometry_terms_derivative(e, yaw_from, yaw_to);
}

double odometry_model_track(const PoseGraphEdge& e, int a, int b, const OdometryErrorModel& m) {
  const bool next = b == a + 1 && a >= 0 && static_cast<std::size_t>(a) < m.track.size();
  return next ? m.track[a] : e.T_from_to.translation().head<2>().norm();
}

PoseMarginals pose_marginals(const PoseGraph& graph, const PoseGraphOptions& options,
                             double vertical_prior_sigma, const OdometryErrorModel* odometry) {
  const auto start = std::chrono::steady_clock::now();
  PoseMarginals out;
  const std::size_t n = graph.nodes.size();
  out.covariance.assign(n, Matrix6d::Zero());
  out.estimated.assign(n, false);
  // With the odometry model its own survey terms replace any the solver estimated.
  PoseGraphOptions problem_options = options;
  if (odometry) problem_options.deviation_prior = problem_options.scale_prior = 0;
  GraphProblem gp(graph, problem_options, "pose_marginals");
  double survey_terms[3] = {0, 0, 0};  // DVL scale, compass deviation a, b (odometry model)
  if (odometry) use_odometry_model(gp, graph, options, *odometry, survey_terms);
  if (vertical_prior_sigma > 0) add_vertical_priors(gp, vertical_prior_sigma);
  std::vector<std::pair<const double*, const double*>> wanted = wanted_blocks(gp);
  const std::size_t node_blocks = wanted.size();
  const double* terms = gp.odometry_terms();
  if (terms) wanted.emplace_back(terms, terms);
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::SPARSE_QR;
  co.num_threads = 1;  // the same answer on any machine
  ceres::Covariance covariance(co);
  out.valid = wanted.empty() || covariance.Compute(wanted, &gp.problem());
  if (!out.valid)
    out.message = "pose-graph information is rank deficient: some poses are unconstrained";
  if (out.valid && !wanted.empty()) {
    for (std::size_t i = 0; i < n; ++i) {
      const NodeBlocks& b = gp.blocks()[i];
      if (!b.used || b.constant) continue;
      out.covariance[i] = node_covariance(covariance, b, gp.six());
      out.estimated[i] = true;
    }
    if (terms) {
      Eigen::Matrix<double, 3, 3, Eigen::RowMajor> C;
      covariance.GetCovarianceBlock(terms, terms, C.data());
      out.odometry_terms = true;
      out.odometry_terms_covariance = C;
    }
  }
  if (out.valid)
    out.message = "marginal covariances of " + std::to_string(node_blocks / (gp.six() ? 3 : 1)) +
                  " poses, relative to the fixed node";
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace slam
