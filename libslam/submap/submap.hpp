#pragma once
// Submaps: consecutive pings cut from the survey; each is a pose-graph node whose
// frame is the (level) vehicle frame at its anchor ping.
#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/point_cloud.hpp"
#include "core/survey.hpp"

namespace slam {

/// How the survey is cut: at turns (and long straights in equal pieces), every max_pings
/// pings, or every max_length metres.
enum class SubmapSplit { kTurns, kPings, kLength };
template <>
struct EnumNames<SubmapSplit> {
  static const std::vector<std::pair<SubmapSplit, const char*>>& list() {
    static const std::vector<std::pair<SubmapSplit, const char*>> l = {
        {SubmapSplit::kTurns, "turns"},
        {SubmapSplit::kPings, "pings"},
        {SubmapSplit::kLength, "length"}};
    return l;
  }
};

struct SubmapConfig {
  SubmapSplit split = SubmapSplit::kTurns;  ///< turns | pings | length
  int max_pings = 600;         ///< pings: pings per submap; turns/length: upper bound too
  double max_length = 260;     ///< [m] longest track of one submap (turns, length)
  double turn_threshold = 25;  ///< [deg] heading change from the submap start that ends it
  double max_time_gap = 10;    ///< [s] a gap between pings longer than this ends a submap
  double min_length = 20;      ///< [m] shorter pieces are merged into the previous submap
  int min_points = 500;        ///< submaps with fewer valid points are dropped
};

/// A contiguous range of pings [first_ping, last_ping] (indices into Survey::pings).
struct SubmapSpan {
  int id = 0;
  std::size_t first_ping = 0, last_ping = 0;
  std::size_t anchor_ping = 0;  ///< middle ping; its pose is the submap frame
  double track_length = 0;      ///< [m] along the navigation used for splitting
};

struct Submap {
  SubmapSpan span;
  double anchor_time = 0;                                            ///< [s]
  Eigen::Isometry3d T_world_submap = Eigen::Isometry3d::Identity();  ///< from the nav used
  PointCloud cloud;                          ///< valid soundings in the submap frame [m]
  std::vector<std::uint32_t> ping_of_point;  ///< ping index of every point
};

/// Cuts the survey into spans using `nav` for track length and heading.
std::vector<SubmapSpan> split_into_submaps(const Survey& survey, const std::vector<NavSample>& nav,
                                           const SubmapConfig& config);

/// Builds a submap's point cloud by georeferencing its soundings with `nav` and
/// expressing them in the frame of the anchor ping (also from `nav`). A beam becomes a
/// point if `use_beam` says so (default: beams with flag 0).
Submap make_submap(const Survey& survey, const SubmapSpan& span, const std::vector<NavSample>& nav,
                   const std::function<bool(const Beam&)>& use_beam = nullptr);

/// World-frame points of a submap placed at T_world_submap.
std::vector<Eigen::Vector3d> world_points(const Submap& submap,
                                          const Eigen::Isometry3d& T_world_submap);

}  // namespace slam
