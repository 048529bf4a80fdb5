#pragma once
// Robustness-test aid: adds deliberately wrong loop edges to a pose graph, so that the
// outlier rejection (posegraph/loop_consistency.hpp, robust losses, chi2 switch-off) can be
// measured against known outliers. Never part of a real survey's processing.
//
// Each injected edge joins a random pair of distinct nodes (overlapping or not) with the
// relative pose of the current estimate, T_a_b = T_world_a^-1 T_world_b, corrupted by a gross
// error: a horizontal shift of uniform length in [min_shift, max_shift] in a uniform direction
// and a yaw of uniform size in [min_yaw, max_yaw] with a random sign. Its information is copied
// from a randomly chosen existing loop edge, i.e. as confident as a real registration.
#include <cstdint>
#include <string>
#include <vector>

#include "posegraph/pose_graph.hpp"

namespace slam {

struct LoopInjectionOptions {
  double fraction = 0;     ///< [-] injected edges per enabled loop edge (rounded)
  std::uint64_t seed = 1;  ///< of the random pairs and errors
  double min_shift = 3.0;  ///< [m]
  double max_shift = 8.0;  ///< [m]
  double min_yaw = 3.0;    ///< [deg]
  double max_yaw = 8.0;    ///< [deg]
};

struct InjectedLoop {
  int edge = -1;          ///< index into PoseGraph::edges
  int from = 0, to = 0;   ///< node ids
  double shift = 0;       ///< [m] horizontal error put in
  double yaw = 0;         ///< [deg] signed yaw error put in
  bool rejected = false;  ///< filled in by the caller's outlier rejection
  std::string verdict;    ///< ... and why
};

/// Appends round(fraction * number of enabled loop edges) wrong loop edges (is_loop, label
/// "injected a-b"). Needs at least two nodes; deterministic for a given seed.
std::vector<InjectedLoop> inject_wrong_loops(PoseGraph& graph, const LoopInjectionOptions& options);

}  // namespace slam
