#include "posegraph/chordal_init.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SVD>
#include <Eigen/Sparse>
#include <chrono>
#include <stdexcept>

#include "posegraph/sesync_objective.hpp"
#include "posegraph/solver_threads.hpp"

namespace slam {
namespace {

// CHOLMOD's supernodal Cholesky (BLAS on dense supernodes): on sphere2500 the rotation system
// (7 500 unknowns) took Eigen's simplicial LDLT 2.7e8 instructions.
using SparseSolver = Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>>;

struct IndexedEdge {
  int a, b;
  const PoseGraphEdge* edge;
  SeSyncWeights w;
};

// Nearest rotation in the Frobenius norm.
Eigen::Matrix3d project_to_so3(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

// Marks gauge nodes: fixed ones, else node 0, plus one per component lacking a fixed node.
std::vector<bool> choose_gauge(const PoseGraph& g, const std::vector<IndexedEdge>& edges,
                               const std::vector<bool>& used, int* num_components) {
  const int n = static_cast<int>(g.nodes.size());
  std::vector<std::vector<int>> adj(n);
  for (const IndexedEdge& e : edges) {
    adj[e.a].push_back(e.b);
    adj[e.b].push_back(e.a);
  }
  bool any_fixed = false;
  for (const PoseGraphNode& node : g.nodes) any_fixed |= node.fixed;
  std::vector<bool> gauge(n, false);
  for (int i = 0; i < n; ++i) gauge[i] = g.nodes[i].fixed || (!any_fixed && i == 0);
  std::vector<int> comp(n, -1);
  *num_components = 0;
  for (int s = 0; s < n; ++s) {
    if (comp[s] >= 0 || !used[s]) continue;
    std::vector<int> stack{s}, members;
    comp[s] = *num_components;
    bool has_gauge = false;
    while (!stack.empty()) {
      const int u = stack.back();
      stack.pop_back();
      members.push_back(u);
      has_gauge |= gauge[u];
      for (int v : adj[u])
        if (comp[v] < 0) {
          comp[v] = *num_components;
          stack.push_back(v);
        }
    }
    if (!has_gauge) gauge[s] = true;
    ++*num_components;
  }
  return gauge;
}

using Triplet = Eigen::Triplet<double>;

// Rotations. With X_i = R_i^T the edge residual is X_b - R_m^T X_a: the three columns of X
// are independent problems sharing one 3m x 3m normal matrix (triplets) and right-hand side.
void rotation_system(const PoseGraph& graph, const std::vector<IndexedEdge>& edges,
                     const std::vector<int>& var, int m, std::vector<Triplet>* trip_out,
                     Eigen::MatrixXd* rhs_out) {
  std::vector<Triplet>& trip = *trip_out;
  trip.reserve(edges.size() * 24);
  Eigen::MatrixXd& rhs = *rhs_out;
  rhs = Eigen::MatrixXd::Zero(3 * m, 3);
  for (const IndexedEdge& e : edges) {
    const Eigen::Matrix3d Rm = e.edge->T_from_to.linear();
    const double k = e.w.kappa;
    const int va = var[e.a], vb = var[e.b];
    for (int d = 0; d < 3; ++d) {
      if (va >= 0) trip.emplace_back(3 * va + d, 3 * va + d, k);
      if (vb >= 0) trip.emplace_back(3 * vb + d, 3 * vb + d, k);
    }
    if (va >= 0 && vb >= 0) {
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          trip.emplace_back(3 * va + r, 3 * vb + c, -k * Rm(r, c));
          trip.emplace_back(3 * vb + c, 3 * va + r, -k * Rm(r, c));
        }
    } else if (va < 0 && vb >= 0) {
      rhs.middleRows<3>(3 * vb) +=
          k * Rm.transpose() * graph.nodes[e.a].T_world_node.linear().transpose();
    } else if (va >= 0 && vb < 0) {
      rhs.middleRows<3>(3 * va) += k * Rm * graph.nodes[e.b].T_world_node.linear().transpose();
    }
  }
}

// Translations: residual t_b - t_a - R_a t_m, a weighted graph Laplacian with 3 columns.
void translation_system(const PoseGraph& graph, const std::vector<IndexedEdge>& edges,
                        const std::vector<int>& var, int m, const std::vector<Eigen::Matrix3d>& R,
                        std::vector<Triplet>* trip_out, Eigen::MatrixXd* rhs_out) {
  std::vector<Triplet>& trip = *trip_out;
  Eigen::MatrixXd& rhs_t = *rhs_out;
  rhs_t = Eigen::MatrixXd::Zero(m, 3);
  for (const IndexedEdge& e : edges) {
    const double tau = e.w.tau;
    const Eigen::RowVector3d c = (R[e.a] * e.edge->T_from_to.translation()).transpose();
    const int va = var[e.a], vb = var[e.b];
    if (va >= 0) {
      trip.emplace_back(va, va, tau);
      rhs_t.row(va) -= tau * c;
    }
    if (vb >= 0) {
      trip.emplace_back(vb, vb, tau);
      rhs_t.row(vb) += tau * c;
    }
    if (va >= 0 && vb >= 0) {
      trip.emplace_back(va, vb, -tau);
      trip.emplace_back(vb, va, -tau);
    } else if (va < 0 && vb >= 0) {
      rhs_t.row(vb) += tau * graph.nodes[e.a].T_world_node.translation().transpose();
    } else if (va >= 0 && vb < 0) {
      rhs_t.row(va) += tau * graph.nodes[e.b].T_world_node.translation().transpose();
    }
  }
}

}  // namespace

ChordalInitResult chordal_initialize(PoseGraph& graph) {
  const auto start = std::chrono::steady_clock::now();
  const ScopedSolverThreads cholmod_threads(1);
  ChordalInitResult out;
  const int n = static_cast<int>(graph.nodes.size());
  std::vector<IndexedEdge> edges;
  std::vector<bool> used(n, false);
  for (const PoseGraphEdge& e : graph.edges) {
    if (!e.enabled) continue;
    const int a = graph.index_of(e.from), b = graph.index_of(e.to);
    if (a < 0 || b < 0) throw std::invalid_argument("chordal_initialize: edge with unknown node");
    edges.push_back({a, b, &e, sesync_weights(e.information)});
    used[a] = used[b] = true;
  }
  const std::vector<bool> gauge = choose_gauge(graph, edges, used, &out.num_components);
  // Unknown index of each free node.
  std::vector<int> var(n, -1);
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (used[i] && !gauge[i]) var[i] = m++;
  if (m == 0) {
    out.ok = true;
    out.message = "nothing to initialise";
    return out;
  }

  std::vector<Triplet> trip;
  Eigen::MatrixXd rhs;
  rotation_system(graph, edges, var, m, &trip, &rhs);
  Eigen::SparseMatrix<double> H(3 * m, 3 * m);
  H.setFromTriplets(trip.begin(), trip.end());
  SparseSolver rot_solver(H);
  if (rot_solver.info() != Eigen::Success) {
    out.message = "rotation system factorisation failed";
    return out;
  }
  const Eigen::MatrixXd X = rot_solver.solve(rhs);
  std::vector<Eigen::Matrix3d> R(n);
  for (int i = 0; i < n; ++i)
    R[i] = var[i] >= 0 ? project_to_so3(X.middleRows<3>(3 * var[i]).transpose())
                       : Eigen::Matrix3d(graph.nodes[i].T_world_node.linear());

  trip.clear();
  Eigen::MatrixXd rhs_t;
  translation_system(graph, edges, var, m, R, &trip, &rhs_t);
  Eigen::SparseMatrix<double> Lt(m, m);
  Lt.setFromTriplets(trip.begin(), trip.end());
  SparseSolver tr_solver(Lt);
  if (tr_solver.info() != Eigen::Success) {
    out.message = "translation system factorisation failed";
    return out;
  }
  const Eigen::MatrixXd t = tr_solver.solve(rhs_t);

  for (int i = 0; i < n; ++i) {
    if (var[i] < 0) continue;
    graph.nodes[i].T_world_node.linear() = R[i];
    graph.nodes[i].T_world_node.translation() = t.row(var[i]).transpose();
  }
  out.ok = true;
  out.message = "ok";
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace slam
