#include "posegraph/loop_injection.hpp"

#include <cmath>
#include <random>

namespace slam {

std::vector<InjectedLoop> inject_wrong_loops(PoseGraph& graph,
                                             const LoopInjectionOptions& options) {
  std::vector<InjectedLoop> out;
  std::vector<int> loops;
  for (std::size_t k = 0; k < graph.edges.size(); ++k)
    if (graph.edges[k].enabled && graph.edges[k].is_loop) loops.push_back(static_cast<int>(k));
  const int n = static_cast<int>(graph.nodes.size());
  const int count = static_cast<int>(std::lround(options.fraction * loops.size()));
  if (count <= 0 || n < 2) return out;

  std::mt19937_64 rng(options.seed);
  auto uniform = [&](double lo, double hi) {
    return lo + (hi - lo) * std::generate_canonical<double, 53>(rng);
  };
  auto pick = [&](int size) {
    return std::min(size - 1, static_cast<int>(std::generate_canonical<double, 53>(rng) * size));
  };
  for (int i = 0; i < count; ++i) {
    int a = pick(n), b = pick(n - 1);
    if (b >= a) ++b;  // distinct
    if (a > b) std::swap(a, b);
    const double shift = uniform(options.min_shift, options.max_shift);
    const double dir = uniform(0.0, 2.0 * M_PI);
    const double yaw = uniform(options.min_yaw, options.max_yaw) * (pick(2) ? 1.0 : -1.0);
    Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
    error.linear() =
        Eigen::AngleAxisd(yaw * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    error.translation() = Eigen::Vector3d(shift * std::cos(dir), shift * std::sin(dir), 0.0);

    PoseGraphEdge e;
    e.from = graph.nodes[a].id, e.to = graph.nodes[b].id;
    e.T_from_to = graph.nodes[a].T_world_node.inverse() * graph.nodes[b].T_world_node * error;
    e.information = loops.empty()
                        ? Matrix6d::Identity() * 25.0  // 0.2 m / 0.2 rad
                        : graph.edges[loops[pick(static_cast<int>(loops.size()))]].information;
    e.is_loop = true;
    e.label = "injected " + std::to_string(e.from) + "-" + std::to_string(e.to);
    InjectedLoop injected;
    injected.edge = static_cast<int>(graph.edges.size());
    injected.from = e.from, injected.to = e.to, injected.shift = shift, injected.yaw = yaw;
    out.push_back(injected);
    graph.edges.push_back(e);
  }
  return out;
}

}  // namespace slam
