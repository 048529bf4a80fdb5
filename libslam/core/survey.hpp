#pragma once
// In-memory survey: navigation + pings. Every reader (interchange CSV, Kongsberg,
// GSF) and the simulator produce this; the pipeline consumes it.
// Semantics follow docs/formats.md.
#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace slam {

/// One navigation sample of the vehicle reference point.
struct NavSample {
  double time = 0;         ///< [s] POSIX UTC, strictly increasing
  double x = 0;            ///< [m] local east
  double y = 0;            ///< [m] local north
  double depth = 0;        ///< [m] below sea surface (0 for a ship)
  double heading_deg = 0;  ///< [deg] clockwise from north
  double roll_deg = 0;     ///< [deg]
  double pitch_deg = 0;    ///< [deg]
};

/// One beam of one ping, in the level, heading-aligned vehicle frame
/// (Kongsberg XYZ88 semantics: attitude already compensated).
struct Beam {
  int beam = 0;      ///< beam number
  float along = 0;   ///< [m] forward
  float across = 0;  ///< [m] to starboard
  float depth = 0;   ///< [m] below the vehicle reference point
  int flag = 0;      ///< 0 valid, anything else rejected by the sonar / an earlier stage
  /// [m] the sonar's own 1-sigma detection uncertainty, vertical and horizontal (.kmall
  /// #MRZ detectionUncertaintyVer_m / Hor_m); 0 when the format does not carry it.
  float sigma_vertical = 0, sigma_horizontal = 0;
};

struct Ping {
  long id = 0;      ///< ping number, non-decreasing
  double time = 0;  ///< [s]
  std::vector<Beam> beams;
};

/// An absolute position fix of the vehicle reference point (USBL, LBL, GNSS): fixes.csv.
struct PositionFix {
  double time = 0;                  ///< [s]
  double x = 0, y = 0;              ///< [m] local east, north
  double depth = std::nan("");      ///< [m] below the surface; NaN: horizontal only
  double sigma_h = 1, sigma_v = 1;  ///< [m] per horizontal axis; vertical
};

/// Georeference of the local x, y frame. Local x, y are UTM easting/northing minus
/// the UTM coordinates of (origin_lat, origin_lon) in the given zone.
struct GeoReference {
  bool valid = false;
  double origin_lat = 0, origin_lon = 0;           ///< [deg] WGS84
  int utm_zone = 0;                                ///< 1..60
  bool north = true;                               ///< northern hemisphere
  double origin_easting = 0, origin_northing = 0;  ///< [m] UTM of the origin
  int epsg() const { return valid ? (north ? 32600 : 32700) + utm_zone : 0; }  ///< UTM EPSG code
};

struct Survey {
  std::string name;            ///< for messages (directory or file name)
  std::vector<NavSample> nav;  ///< dead-reckoning / measured navigation
  std::vector<Ping> pings;
  GeoReference geo;
  bool nav_latlon = false;  ///< nav.csv was given in lat/lon (export it so too)
  std::optional<std::vector<NavSample>> nav_truth;  ///< simulated surveys only
  std::vector<PositionFix> fixes;                   ///< absolute fixes (fixes.csv), often none

  /// Soundings of the pings (beams with flag 0 when valid_only), released ones included.
  std::size_t sounding_count(bool valid_only = true) const;
  /// Frees the beams no stage reads once the submaps are built (bounded memory, issue 18):
  /// every beam without the sonar's own detection uncertainty (sigma_vertical 0; those with
  /// one stay, in order, for the uncertainty stage). Pings keep their id and time, and
  /// sounding_count() still counts the released beams.
  void release_beams();
  /// The same for pings [first, end) only, without returning the pages to the system.
  void release_beams(std::size_t first, std::size_t end);

 private:
  std::size_t released_all_ = 0, released_valid_ = 0;
};

/// Navigation interpolated at time t (linear; heading on the circle).
/// Precondition: nav non-empty and nav.front().time <= t <= nav.back().time.
NavSample interpolate_nav(const std::vector<NavSample>& nav, double t);

/// T_world_vehicle of a nav sample (see core/pose.hpp for frames).
Eigen::Isometry3d vehicle_pose(const NavSample& n);

/// Vehicle-frame point of a beam.
inline Eigen::Vector3d beam_point(const Beam& b) {
  return Eigen::Vector3d(b.along, -static_cast<double>(b.across), -static_cast<double>(b.depth));
}

}  // namespace slam
