#include "posegraph/marginals.hpp"

#include <ceres/autodiff_cost_function.h>
#include <ceres/covariance.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <chrono>
#include <memory>
#include <stdexcept>
#include <utility>

#include "posegraph/edge_terms.hpp"
#include "posegraph/graph_problem.hpp"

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

}  // namespace

PoseMarginals pose_marginals(const PoseGraph& graph, const PoseGraphOptions& options,
                             double vertical_prior_sigma) {
  const auto start = std::chrono::steady_clock::now();
  PoseMarginals out;
  const std::size_t n = graph.nodes.size();
  out.covariance.assign(n, Matrix6d::Zero());
  out.estimated.assign(n, false);
  GraphProblem gp(graph, options, "pose_marginals");
  if (vertical_prior_sigma > 0) add_vertical_priors(gp, vertical_prior_sigma);
  const std::vector<std::pair<const double*, const double*>> wanted = wanted_blocks(gp);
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
  }
  if (out.valid)
    out.message = "marginal covariances of " + std::to_string(wanted.size() / (gp.six() ? 3 : 1)) +
                  " poses, relative to the fixed node";
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace slam
