#pragma once
// True vehicle trajectory of a simulated survey: survey lines joined by transits,
// flown at constant speed and depth (AUV) or at the surface (ship).
#include <cstdint>
#include <vector>

#include "core/survey.hpp"

namespace slam {

struct SurveyLine {
  double x0, y0, x1, y1;
};  ///< [m] start and end of a line

struct TrajectoryConfig {
  std::vector<SurveyLine> lines;
  double speed = 1.5;              ///< [m/s]
  double vehicle_depth = 40;       ///< [m] below the surface (0 for a ship)
  double nav_rate = 5;             ///< [Hz] navigation samples
  double start_time = 1767225600;  ///< [s] POSIX (2026-01-01T00:00:00Z)
  double turn_rate = 6;            ///< [deg/s] heading change in transits
};

struct TrueTrajectory {
  std::vector<NavSample> nav;  ///< true navigation at nav_rate
  std::vector<int> line_of;    ///< per sample: index of the survey line, -1 in transit
};

TrueTrajectory make_trajectory(const TrajectoryConfig& config);

}  // namespace slam
