#include "posegraph/loop_consistency.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "core/parallel.hpp"

namespace slam {
namespace {

// A relative pose with the covariance of its right perturbation X = X_mean * (Exp(w), t),
// perturbation ordered (t, w) like the edge error e.
struct Uncertain {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Matrix6d cov = Matrix6d::Zero();
};

// Ad(T) in the (t, w) order: moves a right perturbation of A * T to one of A.
Matrix6d adjoint(const Eigen::Isometry3d& T) {
  Matrix6d A = Matrix6d::Zero();
  const Eigen::Matrix3d R = T.linear();
  A.topLeftCorner<3, 3>() = R;
  A.topRightCorner<3, 3>() = skew(T.translation()) * R;
  A.bottomRightCorner<3, 3>() = R;
  return A;
}

// (A * d_A) * (B * d_B) = A B * (Ad(B^-1) d_A + d_B) to first order; A, B independent.
Uncertain compose(const Uncertain& a, const Uncertain& b) {
  const Matrix6d J = adjoint(b.T.inverse());
  return {a.T * b.T, J * a.cov * J.transpose() + b.cov};
}

// (A * d)^-1 = A^-1 * (-Ad(A) d).
Uncertain inverse(const Uncertain& a) {
  const Matrix6d J = adjoint(a.T);
  return {a.T.inverse(), J * a.cov * J.transpose()};
}

Uncertain measurement(const PoseGraphEdge& e) {
  return {e.T_from_to, e.information.ldlt().solve(Matrix6d::Identity())};
}

// Spanning forest of the enabled odometry (non-loop) edges: parent pointers with the edge
// from parent to child, so that the odometry between any two nodes is a tree path.
struct OdometryTree {
  std::vector<int> parent, depth, root;
  std::vector<Uncertain> from_parent;  ///< T_parent_node

  explicit OdometryTree(const PoseGraph& g) {
    const int n = static_cast<int>(g.nodes.size());
    parent.assign(n, -1), depth.assign(n, 0), root.assign(n, -1), from_parent.resize(n);
    std::vector<std::vector<std::pair<int, int>>> adj(n);  // (neighbour, edge)
    for (std::size_t k = 0; k < g.edges.size(); ++k) {
      const PoseGraphEdge& e = g.edges[k];
      if (!e.enabled || e.is_loop) continue;
      const int a = g.index_of(e.from), b = g.index_of(e.to);
      if (a < 0 || b < 0 || a == b) continue;
      adj[a].push_back({b, static_cast<int>(k)});
      adj[b].push_back({a, static_cast<int>(k)});
    }
    for (int s = 0; s < n; ++s) {
      if (root[s] >= 0) continue;
      root[s] = s;
      std::vector<int> queue{s};
      for (std::size_t q = 0; q < queue.size(); ++q) {
        const int u = queue[q];
        for (const auto& [v, k] : adj[u]) {
          if (root[v] >= 0) continue;
          root[v] = s, parent[v] = u, depth[v] = depth[u] + 1;
          const Uncertain m = measurement(g.edges[k]);
          from_parent[v] = g.index_of(g.edges[k].from) == u ? m : inverse(m);
          queue.push_back(v);
        }
      }
    }
  }

  // Odometry T_i_j with its covariance; false if i and j are in different trees.
  bool path(int i, int j, Uncertain* out) const {
    if (root[i] != root[j]) return false;
    // up: T_lca_i pieces walking from i; down: T_lca_j pieces walking from j.
    std::vector<int> up, down;
    int u = i, v = j;
    while (depth[u] > depth[v]) up.push_back(u), u = parent[u];
    while (depth[v] > depth[u]) down.push_back(v), v = parent[v];
    while (u != v) up.push_back(u), u = parent[u], down.push_back(v), v = parent[v];
    Uncertain T;                                               // T_i_i
    for (int w : up) T = compose(T, inverse(from_parent[w]));  // i -> ... -> lca
    for (auto it = down.rbegin(); it != down.rend(); ++it) T = compose(T, from_parent[*it]);
    *out = T;
    return true;
  }
};

double cycle_chi2(const Uncertain& C, PoseGraphOptions::Dof dof) {
  Vector6d c;
  c.head<3>() = C.T.translation();
  c.tail<3>() = so3_log(C.T.linear());
  if (dof == PoseGraphOptions::Dof::kSix) return c.dot(C.cov.ldlt().solve(c));
  const int idx[4] = {0, 1, 2, 5};
  Eigen::Vector4d c4;
  Eigen::Matrix4d S;
  for (int r = 0; r < 4; ++r) {
    c4[r] = c[idx[r]];
    for (int s = 0; s < 4; ++s) S(r, s) = C.cov(idx[r], idx[s]);
  }
  return c4.dot(S.ldlt().solve(c4));
}

double pair_chi2(const PoseGraph& g, const OdometryTree& tree, const PoseGraphEdge& k,
                 const PoseGraphEdge& l, PoseGraphOptions::Dof dof) {
  const int a1 = g.index_of(k.from), b1 = g.index_of(k.to);
  const int a2 = g.index_of(l.from), b2 = g.index_of(l.to);
  Uncertain p_b1_b2, p_a2_a1;
  if (!tree.path(b1, b2, &p_b1_b2) || !tree.path(a2, a1, &p_a2_a1)) return -1;
  const Uncertain C =
      compose(compose(compose(measurement(k), p_b1_b2), inverse(measurement(l))), p_a2_a1);
  return cycle_chi2(C, dof);
}

// Maximum clique by branch and bound over vertices sorted by degree; among cliques of the
// same size the one with the smaller sum of pairwise chi2 wins (deterministic).
class CliqueSearch {
 public:
  CliqueSearch(const std::vector<std::vector<char>>& adj, const std::vector<std::vector<double>>& w,
               long budget)
      : adj_(adj), w_(w), budget_(budget) {}

  std::vector<int> run(const std::vector<int>& order) {
    std::vector<int> current;
    expand(current, 0.0, order);
    return best_;
  }
  bool exact() const { return nodes_ <= budget_; }
  long nodes() const { return nodes_; }

 private:
  void expand(std::vector<int>& current, double cost, const std::vector<int>& candidates) {
    if (++nodes_ > budget_) return;
    if (candidates.empty()) {
      const bool better = current.size() > best_.size() ||
                          (current.size() == best_.size() && cost < best_cost_ - 1e-12);
      if (better) best_ = current, best_cost_ = cost;
      return;
    }
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (current.size() + (candidates.size() - i) < best_.size()) return;  // cannot win
      const int v = candidates[i];
      std::vector<int> next;
      double added = 0;
      for (int u : current) added += w_[v][u];
      for (std::size_t j = i + 1; j < candidates.size(); ++j)
        if (adj_[v][candidates[j]]) next.push_back(candidates[j]);
      current.push_back(v);
      expand(current, cost + added, next);
      current.pop_back();
      if (nodes_ > budget_) return;
    }
  }

  const std::vector<std::vector<char>>& adj_;
  const std::vector<std::vector<double>>& w_;
  long budget_;
  long nodes_ = 0;
  std::vector<int> best_;
  double best_cost_ = 1e300;
};

// What a cached value was computed from: an edge's content.
struct EdgeKey {
  int from = 0, to = 0;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  Matrix6d information = Matrix6d::Zero();
  bool operator==(const EdgeKey& o) const {
    return from == o.from && to == o.to && T == o.T && information == o.information;
  }
  bool operator!=(const EdgeKey& o) const { return !(*this == o); }
};
EdgeKey key_of(const PoseGraphEdge& e) {
  return {e.from, e.to, e.T_from_to.matrix(), e.information};
}

constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

}  // namespace

struct LoopConsistencyCache::State {
  PoseGraphOptions::Dof dof = PoseGraphOptions::Dof::kFour;
  std::vector<int> node_ids;
  std::vector<EdgeKey> odometry;             ///< the enabled odometry edges, in edge order
  std::vector<std::optional<EdgeKey>> loop;  ///< by edge index: the loop its row was computed for
  /// By edge index k: chi2 with the loop edges l < k (kUnknown: not computed).
  std::vector<std::vector<double>> chi2;
  std::size_t computed = 0;

  // Drops everything that `graph` (checked in `dof`) no longer matches.
  void sync(const PoseGraph& graph, PoseGraphOptions::Dof d) {
    std::vector<int> ids;
    for (const PoseGraphNode& n : graph.nodes) ids.push_back(n.id);
    std::vector<EdgeKey> odo;
    for (const PoseGraphEdge& e : graph.edges)
      if (e.enabled && !e.is_loop) odo.push_back(key_of(e));
    if (d != dof || ids != node_ids || odo != odometry) {
      dof = d, node_ids = std::move(ids), odometry = std::move(odo);
      loop.clear(), chi2.clear();
    }
    const std::size_t n = graph.edges.size();
    loop.resize(n), chi2.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const PoseGraphEdge& e = graph.edges[k];
      if (!e.enabled || !e.is_loop) continue;
      const EdgeKey key = key_of(e);
      if (loop[k] && *loop[k] == key) continue;
      loop[k] = key;  // new or replaced: its row and column are stale
      chi2[k].assign(k, kUnknown);
      for (std::size_t l = k + 1; l < n; ++l)
        if (!chi2[l].empty()) chi2[l][k] = kUnknown;
    }
  }
};

LoopConsistencyCache::LoopConsistencyCache() : state_(std::make_unique<State>()) {}
LoopConsistencyCache::~LoopConsistencyCache() = default;
LoopConsistencyCache::LoopConsistencyCache(LoopConsistencyCache&&) noexcept = default;
LoopConsistencyCache& LoopConsistencyCache::operator=(LoopConsistencyCache&&) noexcept = default;
std::size_t LoopConsistencyCache::computed() const { return state_->computed; }

double chi2_bound_999(PoseGraphOptions::Dof dof) {
  return dof == PoseGraphOptions::Dof::kFour ? 18.47 : 22.46;  // chi2 99.9 %, 4 / 6 dof
}

double loop_pair_chi2(const PoseGraph& graph, int edge_k, int edge_l, PoseGraphOptions::Dof dof) {
  const OdometryTree tree(graph);
  return pair_chi2(graph, tree, graph.edges[edge_k], graph.edges[edge_l], dof);
}

// The pair values of `loops` that `st` does not have yet, computed in parallel (each is
// independent, so the thread count does not change them).
static void fill_pair_values(const PoseGraph& graph, const std::vector<int>& loops,
                             const LoopConsistencyOptions& options,
                             LoopConsistencyCache::State& st) {
  const int m = static_cast<int>(loops.size());
  std::vector<std::pair<int, int>> missing;  // (i, j), i < j: loops[j]'s row
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < j; ++i)
      if (std::isnan(st.chi2[loops[j]][loops[i]])) missing.emplace_back(i, j);
  if (missing.empty()) return;
  const OdometryTree tree(graph);
  constexpr std::size_t kPairsPerChunk = 16;
  parallel_chunks((missing.size() + kPairsPerChunk - 1) / kPairsPerChunk, options.num_threads,
                  [&](std::size_t c) {
                    const std::size_t end = std::min(missing.size(), (c + 1) * kPairsPerChunk);
                    for (std::size_t p = c * kPairsPerChunk; p < end; ++p) {
                      const auto [i, j] = missing[p];
                      st.chi2[loops[j]][loops[i]] = pair_chi2(graph, tree, graph.edges[loops[i]],
                                                              graph.edges[loops[j]], options.dof);
                    }
                  });
  st.computed += missing.size();
}

LoopConsistencyResult check_loop_consistency(const PoseGraph& graph,
                                             const LoopConsistencyOptions& options,
                                             LoopConsistencyCache* cache) {
  LoopConsistencyResult out;
  std::vector<int> loops;
  for (std::size_t k = 0; k < graph.edges.size(); ++k)
    if (graph.edges[k].enabled && graph.edges[k].is_loop) loops.push_back(static_cast<int>(k));
  const int m = static_cast<int>(loops.size());
  out.loops.resize(m);
  for (int i = 0; i < m; ++i) out.loops[i].edge = loops[i];
  if (!options.enabled || m == 0) {
    out.clique_size = m;
    return out;
  }
  const double bound =
      options.max_cycle_chi2 > 0 ? options.max_cycle_chi2 : chi2_bound_999(options.dof);

  // Pair values: from the cache where it has them, the others computed.
  LoopConsistencyCache local;
  LoopConsistencyCache::State& st = *(cache ? cache : &local)->state_;
  st.sync(graph, options.dof);
  fill_pair_values(graph, loops, options, st);

  // Consistency graph; pairs without an odometry path count as consistent (unknown).
  std::vector<std::vector<double>> chi2(m, std::vector<double>(m, 0.0));
  std::vector<std::vector<char>> adj(m, std::vector<char>(m, 0));
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j) {
      const double d = st.chi2[loops[j]][loops[i]];
      chi2[i][j] = chi2[j][i] = std::max(0.0, d);
      adj[i][j] = adj[j][i] = d < bound;
      if (d >= 0) {
        ++out.loops[i].checked, ++out.loops[j].checked;
        if (d < bound) ++out.loops[i].consistent, ++out.loops[j].consistent;
      }
    }

  std::vector<int> order(m);
  for (int i = 0; i < m; ++i) order[i] = i;
  std::vector<int> degree(m, 0);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) degree[i] += adj[i][j];
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return degree[a] > degree[b]; });
  CliqueSearch search(adj, chi2, options.max_search_nodes);
  const std::vector<int> clique = search.run(order);
  out.exact = search.exact();
  out.search_nodes = search.nodes();
  out.clique_size = static_cast<int>(clique.size());

  std::vector<char> in_clique(m, 0);
  for (int v : clique) in_clique[v] = 1;
  for (int i = 0; i < m; ++i) {
    LoopVerdict& verdict = out.loops[i];
    verdict.kept = in_clique[i];
    for (int v : clique) {
      if (v == i || adj[i][v]) continue;
      ++verdict.conflicts_in_clique;
      if (chi2[i][v] > verdict.worst_chi2)
        verdict.worst_chi2 = chi2[i][v], verdict.worst_with = loops[v];
    }
    if (verdict.kept) continue;
    out.rejected.push_back(loops[i]);
    std::ostringstream s;
    s.precision(3);
    s << "pairwise inconsistent: contradicts " << verdict.conflicts_in_clique << " of the "
      << out.clique_size << " mutually consistent loops (worst cycle chi2 " << verdict.worst_chi2;
    if (verdict.worst_with >= 0 && !graph.edges[verdict.worst_with].label.empty())
      s << " with " << graph.edges[verdict.worst_with].label;
    s << ", bound " << bound << ")";
    verdict.reason = s.str();
  }
  return out;
}

}  // namespace slam
