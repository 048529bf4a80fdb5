#pragma once
// Simulated USBL fixes of an AUV from a support ship: the ship keeps near the vehicle (a
// horizontal offset that wanders), each fix's horizontal error has a standard deviation
// proportional to the slant range, a few fixes are outliers (multipath, wrong reply), and
// the fixes stop in a few gaps (ship manoeuvring, acoustic shadow). Horizontal only: the
// vehicle's pressure depth is better than the USBL's.
#include <cstdint>
#include <vector>

#include "core/survey.hpp"

namespace slam {

struct UsblConfig {
  double interval = 5.0;                         ///< [s] between fixes
  double range_sigma_rel = 0.01;                 ///< [-] horizontal sigma per axis / slant range
  double min_sigma = 0.1;                        ///< [m]
  double ship_offset = 40.0;                     ///< [m] typical horizontal ship-vehicle distance
  double outlier_fraction = 0.05;                ///< [-]
  double outlier_min = 5.0, outlier_max = 25.0;  ///< [m] size of an outlier's error
  int gaps = 3;                                  ///< [-] stretches without fixes
  double gap_min = 60, gap_max = 180;            ///< [s]
};

struct UsblFixes {
  std::vector<PositionFix> fixes;  ///< sigma_h is the model's sigma (outliers included)
  std::size_t outliers = 0;
};

/// Fixes of the true navigation `truth` (seeded, deterministic).
UsblFixes simulate_usbl_fixes(const std::vector<NavSample>& truth, const UsblConfig& config,
                              std::uint64_t seed);

}  // namespace slam
