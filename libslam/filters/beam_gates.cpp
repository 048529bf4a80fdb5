#include "filters/beam_gates.hpp"

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "core/pose.hpp"

namespace slam {

bool beam_passes_gates(const Beam& b, const BeamGateConfig& c) {
  if (!beam_has_value(b)) return false;
  if (c.sonar_flags && b.flag != 0) return false;
  const double along = b.along, across = b.across, depth = b.depth;
  if (c.min_range > 0 || c.max_range > 0) {
    const double r = std::sqrt(along * along + across * across + depth * depth);
    if (c.min_range > 0 && r < c.min_range) return false;
    if (c.max_range > 0 && r > c.max_range) return false;
  }
  if (c.max_beam_angle > 0 && std::atan2(std::abs(across), depth) > deg2rad(c.max_beam_angle))
    return false;
  if (c.min_depth > 0 && depth < c.min_depth) return false;
  if (c.max_depth > 0 && depth > c.max_depth) return false;
  return true;
}

void validate(const BeamGateConfig& c, const char* prefix) {
  const std::string p(prefix);
  auto non_negative = [&](const char* key, double v) {
    if (!(v >= 0)) throw ConfigError(p + key, "must be >= 0 (0 = off)");
  };
  non_negative("min_range", c.min_range), non_negative("max_range", c.max_range);
  non_negative("max_beam_angle", c.max_beam_angle);
  non_negative("min_depth", c.min_depth), non_negative("max_depth", c.max_depth);
  if (c.max_beam_angle >= 90) throw ConfigError(p + "max_beam_angle", "must be below 90 deg");
  if (c.max_range > 0 && c.max_range <= c.min_range)
    throw ConfigError(p + "max_range", "must exceed min_range");
  if (c.max_depth > 0 && c.max_depth <= c.min_depth)
    throw ConfigError(p + "max_depth", "must exceed min_depth");
}

}  // namespace slam
