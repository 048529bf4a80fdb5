#pragma once
// Gates on single beams, applied per ping stream before a submap's cloud is built:
// the sonar's own rejection flags, slant range, beam angle from nadir and depth below
// the sonar. A gate with its limit at 0 (or infinity) is off.
#include <cstddef>

#include "core/survey.hpp"

namespace slam {

struct BeamGateConfig {
  bool sonar_flags = true;    ///< drop beams the sonar (or an earlier stage) flagged
  double min_range = 0;       ///< [m] slant range from the sonar; 0 = off
  double max_range = 0;       ///< [m] 0 = off
  double max_beam_angle = 0;  ///< [deg] from nadir, |atan2(across, depth)|; 0 = off
  double min_depth = 0;       ///< [m] below the vehicle reference point; 0 = off
  double max_depth = 0;       ///< [m] 0 = off
};

/// True if the beam carries a measurement at all (readers zero beams without a
/// detection; those are never used, whatever the gates say).
inline bool beam_has_value(const Beam& b) {
  return b.depth != 0.0f || b.across != 0.0f || b.along != 0.0f;
}

/// True if the beam passes every enabled gate (and has a value).
bool beam_passes_gates(const Beam& beam, const BeamGateConfig& config);

/// Throws ConfigError naming `prefix`.key for a negative or inconsistent limit.
void validate(const BeamGateConfig& config, const char* prefix);

}  // namespace slam
