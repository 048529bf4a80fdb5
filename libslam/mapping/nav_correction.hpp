#pragma once
// Corrected navigation from optimised submap poses. Each submap's rigid correction
// C = T_world_submap_opt * T_world_submap_dr^-1 holds at its anchor time; inside a line of
// consecutive submaps the corrected poses of the two submaps around a sample are blended
// linearly in time between their anchors (a continuous track, where the map's soundings keep
// their submap's rigid correction), and from a line's last anchor to its end C is applied as
// it is. Between submaps (transits, turns) the track is dead-reckoned again from the
// corrected end of one submap: each DR increment is turned by a yaw correction that follows
// the estimated compass deviation at its own heading (plus a heading offset blended linearly
// in time between the two submaps' corrections) and divided by the DVL scale, and what is
// left at the start of the next submap (the misclosure) is spread linearly in time.
#include <Eigen/Geometry>
#include <vector>

#include "core/survey.hpp"

namespace slam {

struct SubmapCorrection {
  double t_begin = 0, t_end = 0;  ///< [s] time span of the submap's pings
  double t_anchor = 0;            ///< [s] time of T_world_submap_dr (the anchor ping)
  /// The submap's first ping follows the previous submap's last one: no transit between them,
  /// so the corrections are blended across the boundary.
  bool continues_previous = false;
  Eigen::Isometry3d T_world_submap_dr = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_world_submap_opt = Eigen::Isometry3d::Identity();
};

/// The dead reckoning's survey-wide error terms, as the pose graph estimates them
/// (PoseGraph::odometry_terms): DR horizontal increments are (1 + scale_error) x the true
/// ones, and the DR yaw is the true yaw plus eps(yaw) = deviation_cos cos(yaw) +
/// deviation_sin sin(yaw). Zero: the transits follow the DR increments as they are.
struct DeadReckoningTerms {
  double scale_error = 0;    ///< [-]
  double deviation_cos = 0;  ///< [rad]
  double deviation_sin = 0;  ///< [rad]
};

/// One corrected sample per input sample. `corrections` sorted by time, `nav` by time.
std::vector<NavSample> correct_navigation(const std::vector<NavSample>& nav,
                                          const std::vector<SubmapCorrection>& corrections,
                                          const DeadReckoningTerms& terms = {});

}  // namespace slam
