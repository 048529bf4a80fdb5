#pragma once
// What one vendor file holds before georeferencing: navigation in WGS84, pings with
// beams already in the level, heading-aligned vehicle frame, and a per-record tally.
// The readers (kongsberg_all, kmall, gsf, xtf) fill this; vendor.cpp projects and merges.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/survey.hpp"
#include "io/plausibility.hpp"

namespace slam {

/// A record the reader could not use: where it starts and why.
struct SkippedRecord {
  std::string file;
  std::uint64_t offset = 0;  ///< [byte] start of the record in the file
  std::string why;
};

/// One position fix of the vessel (or vehicle) reference point.
struct GeoFix {
  double time = 0;           ///< [s] POSIX UTC
  double lat = 0;            ///< [deg] WGS84
  double lon = 0;            ///< [deg] WGS84
  bool active = true;        ///< from the active positioning system (.all: descriptor bit 7)
  std::uint64_t offset = 0;  ///< [byte] start of its record in the file
};

struct AttitudeSample {
  double time = 0;           ///< [s]
  double roll_deg = 0;       ///< [deg] positive starboard down
  double pitch_deg = 0;      ///< [deg] positive bow up
  double heave_m = 0;        ///< [m] positive up
  double heading_deg = 0;    ///< [deg] clockwise from north
  std::uint64_t offset = 0;  ///< [byte] start of its record in the file
};

/// One ping: beams in the Survey beam frame (along forward, across starboard, depth
/// below the water line at the vehicle reference point).
struct VendorPing {
  long id = 0;
  std::uint64_t offset = 0;  ///< [byte] start of its record (first partition) in the file
  double time = 0;           ///< [s]
  bool has_position = false;
  double lat = 0, lon = 0;             ///< [deg] reference point at ping time, if has_position
  double heading_deg = 0;              ///< [deg]
  double roll_deg = 0, pitch_deg = 0;  ///< [deg] vessel attitude at ping time (informative)
  double tx_depth_m = 0;               ///< [m] transducer depth below the water line (informative)
  double depth_offset_m = 0;           ///< [m] added to the depth as stored to get beam depth
                              ///< below the water line (.all: tx depth; .kmall: -water level)
  bool has_sound_speed = false;  ///< the record stores the sound speed at the transducer
  double sound_speed = 0;        ///< [m/s] sound speed at the transducer, if has_sound_speed
  std::vector<Beam> beams;
};

struct VendorFile {
  std::string path;
  std::string format;         ///< "kongsberg-all", "kmall", "gsf" or "xtf"
  std::string sonar;          ///< e.g. "EM710"; empty if unknown
  std::string version;        ///< format version text (GSF "GSF-v03.07"), if any
  std::uint64_t bytes = 0;    ///< file size
  std::vector<GeoFix> fixes;  ///< every position record in file order (GSF: the pings)
  std::vector<AttitudeSample> attitude;
  std::vector<VendorPing> pings;
  std::map<std::string, std::string> installation;  ///< installation / processing parameters
  std::map<std::string, long> records;              ///< records read, by type name
  std::vector<SkippedRecord> skipped;
  GateReport gates;  ///< implausible values dropped after parsing (io/vendor_gates.hpp)
  long svp_profiles = 0;
};

}  // namespace slam
