#pragma once
// The report's plots of one run as inline SVG (report/svg_plot.hpp): the tracks, the size
// of the correction along track, the pose graph by verdict.
#include <cstddef>
#include <string>
#include <vector>

#include "report/run_record.hpp"

namespace slam {

struct TrackPlots {
  std::string track;       ///< dead-reckoning, optimised (and true) track, east x north
  std::string correction;  ///< |optimised - DR| (and both errors vs truth) along track
};
/// Both empty without navigation.
TrackPlots trajectory_plots(const RunRecord& run);

/// Submaps at their optimised anchors, odometry, pairs as arcs coloured by verdict kind;
/// empty without submaps.
std::string pose_graph_plot(const RunRecord& run);

/// "accepted", or the head of a rejection reason without its numbers ("basin test", ...).
std::string verdict_kind(const PairRow& pair);

/// Indices of every k-th of n samples (the last included), at most about `max_points`.
std::vector<std::size_t> thin(std::size_t n, std::size_t max_points);

}  // namespace slam
