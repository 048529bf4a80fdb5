#include "pipeline/solution_check.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "eval/consistency.hpp"

namespace slam {
namespace {

// At most this many points per submap: the check compares like with like, a thinned cloud
// scores DR and the solutions alike (and keeps the check to a few percent of the run).
constexpr std::size_t kMaxPoints = 20000;

std::vector<Eigen::Vector3d> thinned(const Submap& s, const Eigen::Isometry3d& T_world_submap) {
  const std::size_t n = s.cloud.points.size();
  const std::size_t stride = std::max<std::size_t>(1, (n + kMaxPoints - 1) / kMaxPoints);
  std::vector<Eigen::Vector3d> out;
  out.reserve(n / stride + 1);
  for (std::size_t i = 0; i < n; i += stride) out.push_back(T_world_submap * s.cloud.points[i]);
  return out;
}

double pair_fit(const std::vector<Submap>& submaps, int a, int b, const Eigen::Isometry3d& Ta,
                const Eigen::Isometry3d& Tb, const ConsistencyConfig& config) {
  return consistency_error({thinned(submaps[a], Ta), thinned(submaps[b], Tb)}, config).rms;
}

std::string fixed(double v) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(4);
  s << v;
  return s.str();
}

// The verdict on the consistencies gathered in `c`: passed and the reason.
void judge(SolutionCheck& c, const ValidationConfig& v) {
  const std::string min_gain =
      std::to_string(static_cast<int>(std::round(100 * v.check_min_gain))) + " % better needed";
  if (v.check_in_sample && c.folds >= 2 && c.consistency_solved > c.consistency_dr) {
    c.passed = false;
    c.reason = "the solved loop pairs fit the seabed worse than at dead reckoning (" +
               fixed(c.consistency_solved) + " vs " + fixed(c.consistency_dr) + " m)";
  } else if (c.folds < 2 && c.consistency_solved > c.consistency_dr * (1 - v.check_min_gain)) {
    // One loop cannot be held out of its own solve, so the in-sample fit is all there is:
    // it must show the correction, not merely not contradict it. (It flatters a horizontal
    // correction, which is why the pipeline keeps only the vertical one:
    // hold_single_loop_horizontal.)
    c.passed = false;
    c.reason = "a single loop pair, and it fits the seabed no better than at dead reckoning (" +
               fixed(c.consistency_solved) + " vs " + fixed(c.consistency_dr) + " m; at least " +
               min_gain + " when there is nothing to hold out)";
  } else if (c.folds >= 2 && c.consistency_held_out > c.consistency_dr * (1 - v.check_min_gain)) {
    c.passed = false;
    c.reason =
        "loop pairs held out of the solve fit the seabed no better than at dead reckoning (" +
        fixed(c.consistency_held_out) + " vs " + fixed(c.consistency_dr) + " m over " +
        std::to_string(c.folds) + " folds; at least " + min_gain + ")";
  } else if (c.folds < 2) {
    c.reason = "a single loop pair, in-sample (nothing to hold out): it fits " +
               fixed(c.consistency_solved) + " m vs " + fixed(c.consistency_dr) +
               " m at dead reckoning";
  } else {
    c.reason = "held-out loop pairs fit " + fixed(c.consistency_held_out) + " m vs " +
               fixed(c.consistency_dr) + " m at dead reckoning (" +
               std::to_string(c.improved_pairs) + " of " + std::to_string(c.loops) +
               " better; in-sample " + fixed(c.consistency_solved) + " m)";
  }
}

}  // namespace

bool hold_single_loop_horizontal(PoseGraph& graph, const std::vector<Eigen::Isometry3d>& T_dr,
                                 const PoseGraphOptions& options) {
  PoseGraphEdge* loop = nullptr;
  for (PoseGraphEdge& e : graph.edges) {
    if (!e.enabled || !e.is_loop) continue;
    if (loop) return false;  // more than one
    loop = &e;
  }
  if (!loop) return false;
  Eigen::Isometry3d T_from_to = T_dr[loop->from].inverse() * T_dr[loop->to];
  T_from_to.translation().z() = loop->T_from_to.translation().z();
  loop->T_from_to = T_from_to;
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) graph.nodes[i].T_world_node = T_dr[i];
  graph.odometry_terms.setZero();
  optimize_pose_graph(graph, options);
  return true;
}

SolutionCheck check_solution(const PoseGraph& graph, const std::vector<Eigen::Isometry3d>& T_dr,
                             const std::vector<Submap>& submaps, const PipelineConfig& cfg) {
  SolutionCheck c;
  if (!cfg.validation.solution_check) return c;
  std::vector<int> loops;
  for (std::size_t e = 0; e < graph.edges.size(); ++e)
    if (graph.edges[e].enabled && graph.edges[e].is_loop) loops.push_back(static_cast<int>(e));
  c.loops = static_cast<int>(loops.size());
  if (loops.empty()) return c;
  c.ran = true;
  c.folds = std::min<int>(cfg.validation.check_folds, c.loops);
  // The surface metric (distance to the other submap's local plane): the point metric's
  // floor is the sounding spacing, which hides decimetre misalignments on a good survey.
  ConsistencyConfig metric = cfg.evaluation;
  metric.mode = ConsistencyConfig::Mode::kSurface;
  auto node_pose = [&](const PoseGraph& g, int id) -> const Eigen::Isometry3d& {
    return g.nodes[static_cast<std::size_t>(id)].T_world_node;
  };
  std::vector<double> fit_dr(loops.size()), fit_cv(loops.size()), fit_solved(loops.size());
  for (std::size_t k = 0; k < loops.size(); ++k) {
    const PoseGraphEdge& e = graph.edges[static_cast<std::size_t>(loops[k])];
    fit_dr[k] = pair_fit(submaps, e.from, e.to, T_dr[e.from], T_dr[e.to], metric);
    fit_solved[k] =
        pair_fit(submaps, e.from, e.to, node_pose(graph, e.from), node_pose(graph, e.to), metric);
  }
  // Fold f holds loops f, f + folds, f + 2 folds, ... (time order: each fold spans the survey).
  for (int f = 0; f < c.folds; ++f) {
    PoseGraph g = graph;
    for (std::size_t i = 0; i < g.nodes.size(); ++i) g.nodes[i].T_world_node = T_dr[i];
    g.odometry_terms.setZero();  // from dead reckoning: nothing learnt from the held-out loops
    for (std::size_t k = static_cast<std::size_t>(f); k < loops.size();
         k += static_cast<std::size_t>(c.folds))
      g.edges[static_cast<std::size_t>(loops[k])].enabled = false;
    optimize_pose_graph(g, cfg.graph);
    for (std::size_t k = static_cast<std::size_t>(f); k < loops.size();
         k += static_cast<std::size_t>(c.folds)) {
      const PoseGraphEdge& e = graph.edges[static_cast<std::size_t>(loops[k])];
      fit_cv[k] = pair_fit(submaps, e.from, e.to, node_pose(g, e.from), node_pose(g, e.to), metric);
    }
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  };
  for (std::size_t k = 0; k < loops.size(); ++k) c.improved_pairs += fit_cv[k] < fit_dr[k];
  c.consistency_dr = mean(fit_dr);
  c.consistency_held_out = mean(fit_cv);
  c.consistency_solved = mean(fit_solved);
  judge(c, cfg.validation);
  if (!c.passed) c.decision = "dead reckoning";
  return c;
}

}  // namespace slam
