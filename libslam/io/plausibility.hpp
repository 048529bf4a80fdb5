#pragma once
// Plausibility gates applied by every reader (vendor files and the interchange CSV): a value
// no echosounder or vehicle can produce is dropped and counted, never kept and never fatal
// for the rest of the file. Limits and reasons: docs/formats.md, docs/formats_vendor.md.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/survey.hpp"

namespace slam {

struct PlausibilityLimits {
  static constexpr double kMinTime = 315532800;   ///< [s] 1980-01-01T00:00Z (vendor files)
  static constexpr double kMaxTime = 4102444800;  ///< [s] 2100-01-01T00:00Z (vendor files)
  static constexpr double kMinDepth = -100;       ///< [m] beam / vehicle / transducer depth
  static constexpr double kMaxDepth = 12000;      ///< [m] deeper than any ocean
  static constexpr double kMaxSwathAngle = 85;    ///< [deg] |across| <= tan(85°) * depth + margin
  static constexpr double kMaxAlongAngle = 60;    ///< [deg] |along| <= tan(60°) * depth + margin
  static constexpr double kDistanceMargin = 50;   ///< [m] added to the across / along limits
  static constexpr double kMaxLocalXY = 2e7;      ///< [m] |x|, |y| of a local nav position
  static constexpr double kSpanMargin = 600;      ///< [s] ping times beyond the file's fixes
  /// [m/s] sound speed at the transducer: fresh water at 0 °C gives 1402, sea water stays
  /// below 1600 down to about 9,000 m (docs/formats_vendor.md, "Plausibility gates").
  static constexpr double kMinSoundSpeed = 1400;
  static constexpr double kMaxSoundSpeed = 1600;  ///< [m/s]
};

/// What the gates dropped from one file: counts by reason and where the first few were.
struct GateReport {
  std::string file;
  std::map<std::string, long> rejected;  ///< by reason
  std::vector<std::string> first;        ///< "byte 1234: reason" / "line 17: reason"
  long total() const;
  void add(const std::string& reason, const std::string& where);
  /// "FILE: N values rejected (reason: n, ...); first at byte 1234: reason, ..." or "".
  std::string summary() const;
};

/// Why a beam is implausible (non-finite, depth out of range, across / along distance not
/// possible at its depth), or nullptr.
const char* beam_problem(const Beam& b);
/// Why a navigation sample is implausible (position, depth, attitude), or nullptr.
const char* nav_problem(const NavSample& n);

}  // namespace slam
