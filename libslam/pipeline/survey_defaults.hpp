#pragma once
// The default configuration of `bathyslam run` without --config: measured from the survey
// itself (swath width, sounding spacing along and across track, range to the seabed, depth
// noise), so that one configuration serves an AUV over pockmarks and a ship over a harbour
// strip alike. Each choice carries its reason; config.yaml records both.
#include <string>
#include <vector>

#include "core/survey.hpp"

namespace slam {

/// What the survey looks like, measured without any truth (medians over pings).
struct SurveyGeometry {
  std::size_t pings = 0, soundings = 0;
  double swath_width = 0;     ///< [m] across-track extent of a ping's valid soundings
  double across_spacing = 0;  ///< [m] between neighbouring soundings of a ping
  double along_spacing = 0;   ///< [m] between consecutive pings (track distance)
  double range = 0;           ///< [m] nadir depth below the sonar (altitude for an AUV)
  double water_depth = 0;     ///< [m] range plus the vehicle's depth
  double depth_noise = 0;   ///< [m] robust 1-sigma of the across-track second difference / sqrt(6)
  double line_length = 0;   ///< [m] median length of the straight runs between turns
  double track_length = 0;  ///< [m] whole survey, pings only
  double ping_along_spread = 0;  ///< [m] along-track extent of one ping's valid soundings
  double footprint_along = 0;  ///< [m] line_length + ping_along_spread: a line's seabed along track
  double vehicle_depth = 0;    ///< [m] median navigation depth (0 for a surface vessel)
  double time_span = 0;        ///< [s] first to last ping
};

/// A footprint is a narrow strip when a line covers less seabed along track than a quarter
/// of the swath width across it (a moored or drifting vessel, a patch test line): overlap,
/// registration and validation then follow the strip rules (docs/configuration.md).
bool is_narrow_strip(const SurveyGeometry& geometry);

SurveyGeometry measure_survey(const Survey& survey);

/// One derived configuration value: a `--set` style key, its value and why.
struct DerivedSetting {
  std::string key, value, reason;
};

/// The settings `run` applies over the library defaults when --config is omitted (user
/// --set overrides come after them and win).
std::vector<DerivedSetting> derive_settings(const SurveyGeometry& geometry);

/// The settings as `key=value` overrides, and as YAML comment lines for config.yaml.
std::vector<std::string> as_overrides(const std::vector<DerivedSetting>& settings);
std::string as_comment(const SurveyGeometry& geometry, const std::vector<DerivedSetting>& settings);

}  // namespace slam
