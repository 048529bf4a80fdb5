#pragma once
// The numbers reported for one map (dead reckoning, optimised or ground truth).
#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "core/survey.hpp"
#include "eval/consistency.hpp"
#include "eval/height_error.hpp"
#include "eval/trajectory_error.hpp"

namespace slam {

struct MapMetrics {
  bool valid = false;
  ConsistencyResult consistency;
  bool has_truth = false;
  TrajectoryError submap_ate;  ///< submap anchor poses vs truth
  TrajectoryError nav_ate;     ///< every nav sample vs truth
  bool has_height = false;
  HeightError height;  ///< vs the true seabed
};

/// Everything a map can be scored on. Truth-based fields are filled when
/// `truth_anchors` / `nav_truth` / `seabed` are given (non-empty).
MapMetrics evaluate_map(const std::vector<std::vector<Eigen::Vector3d>>& maps,
                        const ConsistencyConfig& config,
                        const std::vector<Eigen::Vector3d>& anchors,
                        const std::vector<Eigen::Vector3d>& truth_anchors,
                        const std::vector<NavSample>& nav, const std::vector<NavSample>* nav_truth,
                        const std::function<double(double, double)>& seabed);
/// The same with the world points of each of `count` submaps built on demand, one submap at
/// a time (consistency and height error in one pass).
MapMetrics evaluate_map(std::size_t count, const SubmapPoints& points,
                        const ConsistencyConfig& config,
                        const std::vector<Eigen::Vector3d>& anchors,
                        const std::vector<Eigen::Vector3d>& truth_anchors,
                        const std::vector<NavSample>& nav, const std::vector<NavSample>* nav_truth,
                        const std::function<double(double, double)>& seabed);

/// One map as evaluate_survey_maps sees it: the soundings of every submap in the world
/// frame, the submaps' anchor positions and the navigation that placed them.
struct MapPlacement {
  std::vector<std::vector<Eigen::Vector3d>> points;
  /// Optional: the world points of submap s (s < anchors.size()), built when this map is
  /// scored (used instead of `points` when set) and dropped once bucketed, so one submap's
  /// world points are in memory at a time, not a map's (24 B a sounding).
  SubmapPoints make_points;
  std::vector<Eigen::Vector3d> anchors;
  const std::vector<NavSample>* nav = nullptr;
};

/// evaluate_map on one placement, its points built for the call when `make_points` is set.
MapMetrics evaluate_placement(const MapPlacement& m, const ConsistencyConfig& config,
                              const std::vector<Eigen::Vector3d>& truth_anchors,
                              const std::vector<NavSample>* nav_truth,
                              const std::function<double(double, double)>& seabed);

/// The maps every report puts side by side: dead reckoning, the evaluated (optimised) one
/// and the truth (simulated surveys; `truth` null otherwise). Truth-based fields of dr and
/// evaluated are filled when truth is given; `seabed` (optional) gives the height error.
struct SurveyMapMetrics {
  MapMetrics dr, evaluated, truth;
};
SurveyMapMetrics evaluate_survey_maps(const MapPlacement& dr, const MapPlacement& evaluated,
                                      const MapPlacement* truth, const ConsistencyConfig& config,
                                      const std::function<double(double, double)>& seabed);

}  // namespace slam
