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

namespace slam {
namespace {

// Parameter blocks as optimize_pose_graph builds them (pose_graph.cpp): kSix t(3), q(4) on
// the Eigen quaternion manifold, whose plus is Exp(delta) * q (a world-frame rotation);
// kFour p = (x, y, z, yaw) with roll and pitch held in q_rp, R = Rz(yaw) * q_rp, so a yaw
// step is a rotation about world z.
struct Blocks {
  double t[3];
  double q[4];
  double p4[4];
  Eigen::Quaterniond q_rp;
  bool used = false, constant = false;
};

Blocks blocks_of(const Eigen::Isometry3d& T) {
  Blocks b;
  const Eigen::Quaterniond q(T.linear());
  for (int i = 0; i < 3; ++i) b.t[i] = b.p4[i] = T.translation()[i];
  for (int i = 0; i < 4; ++i) b.q[i] = q.coeffs()[i];
  const double yaw = rpy_of(T.linear())[2];
  b.p4[3] = yaw;
  b.q_rp = (Eigen::Quaterniond(Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ())) * q).normalized();
  return b;
}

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

}  // namespace

PoseMarginals pose_marginals(const PoseGraph& graph, const PoseGraphOptions& options,
                             double vertical_prior_sigma) {
  const auto start = std::chrono::steady_clock::now();
  PoseMarginals out;
  const std::size_t n = graph.nodes.size();
  out.covariance.assign(n, Matrix6d::Zero());
  out.estimated.assign(n, false);
  const bool six = options.dof == PoseGraphOptions::Dof::kSix;

  std::vector<Blocks> blocks;
  blocks.reserve(n);
  for (const PoseGraphNode& node : graph.nodes) blocks.push_back(blocks_of(node.T_world_node));
  ceres::Problem::Options po;
  ceres::Problem problem(po);
  // Owned here until the problem takes them (Ceres deletes each shared object once).
  std::unique_ptr<ceres::Manifold> manifold_owner(six ? new ceres::EigenQuaternionManifold
                                                      : nullptr);
  ceres::Manifold* quaternion_manifold = manifold_owner.get();
  auto use_node = [&](int i) {
    Blocks& b = blocks[i];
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
  ceres::LossFunction* robust = loss_owner.get();
  for (const PoseGraphEdge& e : graph.edges) {
    if (!e.enabled) continue;
    const int a = graph.index_of(e.from), b = graph.index_of(e.to);
    if (a < 0 || b < 0)
      throw std::invalid_argument("pose_marginals: edge refers to an unknown node");
    use_node(a);
    use_node(b);
    ceres::LossFunction* loss = e.is_loop ? robust : nullptr;
    Blocks &A = blocks[a], &B = blocks[b];
    ceres::CostFunction* cost = posegraph_detail::make_edge_cost(e, options, A.q_rp, B.q_rp);
    if (six)
      problem.AddResidualBlock(cost, loss, A.t, A.q, B.t, B.q);
    else
      problem.AddResidualBlock(cost, loss, A.p4, B.p4);
    if (loss) loss_owner.release();
  }
  if (vertical_prior_sigma > 0)
    for (std::size_t i = 0; i < n; ++i) {
      if (!blocks[i].used) continue;
      double* x = six ? blocks[i].t : blocks[i].p4;  // z is element 2 of both
      auto* prior = new CoordinatePrior(x[2], vertical_prior_sigma);
      ceres::CostFunction* cost =
          six ? static_cast<ceres::CostFunction*>(
                    new ceres::AutoDiffCostFunction<CoordinatePrior, 1, 3>(prior))
              : new ceres::AutoDiffCostFunction<CoordinatePrior, 1, 4>(prior);
      problem.AddResidualBlock(cost, nullptr, x);
    }
  bool any_fixed = false;
  for (const PoseGraphNode& node : graph.nodes) any_fixed |= node.fixed;
  for (std::size_t i = 0; i < n; ++i) {
    if (!blocks[i].used || !(graph.nodes[i].fixed || (!any_fixed && i == 0))) continue;
    blocks[i].constant = true;
    if (six) {
      problem.SetParameterBlockConstant(blocks[i].t);
      problem.SetParameterBlockConstant(blocks[i].q);
    } else {
      problem.SetParameterBlockConstant(blocks[i].p4);
    }
  }

  std::vector<std::pair<const double*, const double*>> wanted;
  for (std::size_t i = 0; i < n; ++i) {
    if (!blocks[i].used || blocks[i].constant) continue;
    if (six) {
      wanted.emplace_back(blocks[i].t, blocks[i].t);
      wanted.emplace_back(blocks[i].t, blocks[i].q);
      wanted.emplace_back(blocks[i].q, blocks[i].q);
    } else {
      wanted.emplace_back(blocks[i].p4, blocks[i].p4);
    }
  }
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::SPARSE_QR;
  co.num_threads = 1;  // the same answer on any machine
  ceres::Covariance covariance(co);
  out.valid = wanted.empty() || covariance.Compute(wanted, &problem);
  if (!out.valid)
    out.message = "pose-graph information is rank deficient: some poses are unconstrained";
  if (out.valid && !wanted.empty()) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!blocks[i].used || blocks[i].constant) continue;
      Matrix6d& C = out.covariance[i];
      if (six) {
        Eigen::Matrix<double, 3, 3, Eigen::RowMajor> tt, tq, qq;
        covariance.GetCovarianceBlockInTangentSpace(blocks[i].t, blocks[i].t, tt.data());
        covariance.GetCovarianceBlockInTangentSpace(blocks[i].t, blocks[i].q, tq.data());
        covariance.GetCovarianceBlockInTangentSpace(blocks[i].q, blocks[i].q, qq.data());
        // The manifold's tangent is half the rotation vector (q = [cos|d|, sin|d| d/|d|] q_hat
        // turns by 2|d|): the rotation rows and columns are twice the tangent's.
        C.block<3, 3>(0, 0) = tt;
        C.block<3, 3>(0, 3) = 2 * tq;
        C.block<3, 3>(3, 0) = 2 * tq.transpose();
        C.block<3, 3>(3, 3) = 4 * qq;
      } else {
        Eigen::Matrix<double, 4, 4, Eigen::RowMajor> P;
        covariance.GetCovarianceBlock(blocks[i].p4, blocks[i].p4, P.data());
        const int idx[4] = {0, 1, 2, 5};
        for (int r = 0; r < 4; ++r)
          for (int c = 0; c < 4; ++c) C(idx[r], idx[c]) = P(r, c);
      }
      out.estimated[i] = true;
    }
  }
  if (out.valid)
    out.message = "marginal covariances of " + std::to_string(wanted.size() / (six ? 3 : 1)) +
                  " poses, relative to the fixed node";
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace slam
