#include "sim/trajectory.hpp"

#include <cmath>

#include "core/pose.hpp"

namespace slam {
namespace {

double heading_of(double dx, double dy) {
  double h = rad2deg(std::atan2(dx, dy));
  return h < 0 ? h + 360 : h;
}

}  // namespace

TrueTrajectory make_trajectory(const TrajectoryConfig& c) {
  // Waypoint legs: line 0, transit, line 1, ... Each leg is straight; at the start of a
  // leg the heading swings toward the leg's direction at turn_rate while moving on it
  // (a transit leg absorbs the turn before the next line begins).
  struct Leg {
    double x0, y0, x1, y1;
    int line;
  };
  std::vector<Leg> legs;
  for (std::size_t i = 0; i < c.lines.size(); ++i) {
    const SurveyLine& l = c.lines[i];
    if (i > 0) {
      const SurveyLine& p = c.lines[i - 1];
      legs.push_back({p.x1, p.y1, l.x0, l.y0, -1});
    }
    legs.push_back({l.x0, l.y0, l.x1, l.y1, static_cast<int>(i)});
  }
  TrueTrajectory out;
  const double dt = 1.0 / c.nav_rate;
  double t = c.start_time;
  double heading = legs.empty() ? 0 : heading_of(legs[0].x1 - legs[0].x0, legs[0].y1 - legs[0].y0);
  for (const Leg& leg : legs) {
    const double len = std::hypot(leg.x1 - leg.x0, leg.y1 - leg.y0);
    if (len < 1e-9) continue;
    const double target = heading_of(leg.x1 - leg.x0, leg.y1 - leg.y0);
    const int steps = static_cast<int>(std::ceil(len / (c.speed * dt)));
    for (int k = 0; k < steps; ++k) {
      const double u = static_cast<double>(k) / steps;
      double d = std::fmod(target - heading + 540.0, 360.0) - 180.0;
      const double max_step = c.turn_rate * dt;
      heading += std::clamp(d, -max_step, max_step);
      heading = std::fmod(heading + 360.0, 360.0);
      NavSample s;
      s.time = t;
      s.x = leg.x0 + u * (leg.x1 - leg.x0);
      s.y = leg.y0 + u * (leg.y1 - leg.y0);
      s.depth = c.vehicle_depth;
      s.heading_deg = leg.line >= 0 ? target : heading;
      if (leg.line >= 0) heading = target;
      out.nav.push_back(s);
      out.line_of.push_back(leg.line);
      t += len / steps / c.speed;
    }
  }
  return out;
}

}  // namespace slam
