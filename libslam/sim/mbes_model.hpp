#pragma once
// Multibeam model: a fan of equiangular beams across track, ray-cast onto the
// terrain from the true sonar position, with range- and angle-dependent noise and
// a small fraction of spikes (some flagged by the "sonar", most not).
#include <random>

#include "core/survey.hpp"
#include "sim/terrain.hpp"

namespace slam {

struct MbesConfig {
  int beams = 256;
  double swath_half_angle = 60;    ///< [deg]
  double range_noise = 0.02;       ///< [m] constant part of the range noise (1 sigma)
  double range_noise_rel = 0.001;  ///< [-] part proportional to range
  double angle_noise = 0.04;       ///< [deg] beam pointing noise (1 sigma)
  double spike_fraction = 0.003;   ///< [-] fraction of beams that are spikes
  double spike_flagged = 0.3;      ///< [-] fraction of spikes the sonar itself flags
  double max_range = 250;          ///< [m] beams beyond are dropped
  double clutter_fraction = 0;     ///< [-] beams returning from the water column instead
};

/// Soundings of one ping from the true pose `truth` (level, heading-aligned frame).
/// Spikes get beam.flag = 0 (unflagged) or 2 (flagged); clutter (a return from the
/// water column at 15-85 % of the true range) is never flagged. `spike_truth` (optional)
/// receives one entry per beam: 1 for an injected spike, 2 for clutter, 0 otherwise.
Ping simulate_ping(const Terrain& terrain, const NavSample& truth, const MbesConfig& config,
                   long id, std::mt19937_64& rng, std::vector<char>* spike_truth = nullptr);

}  // namespace slam
