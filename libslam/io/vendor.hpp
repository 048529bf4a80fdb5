#pragma once
// Entry point for the echosounders' own files: Kongsberg .all / .kmall, GSF and XTF.
// Files are recognised by magic (and by extension), read with the per-format readers,
// georeferenced in one UTM zone and merged in time order into one Survey.
// What each reader applies and assumes: docs/formats_vendor.md.
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "core/survey.hpp"
#include "io/vendor_file.hpp"

namespace slam {

enum class VendorFormat { kUnknown, kKongsbergAll, kKmall, kGsf, kXtf };

/// Format by magic bytes, else by extension (.all, .kmall, .gsf, .xtf; any case).
VendorFormat vendor_format(const std::filesystem::path& file);
/// True if the file is a Kongsberg .all/.kmall, GSF or XTF file (by extension or magic).
bool is_vendor_file(const std::filesystem::path& file);

/// Per-file tally of one read.
struct VendorFileReport {
  std::string path, format, sonar;
  std::uint64_t bytes = 0;
  long records_read = 0;  ///< records parsed and used or counted
  long pings = 0, fixes = 0, attitude_samples = 0;
  std::map<std::string, long> records;  ///< by record type name
  GateReport gates;                     ///< implausible values dropped (never kept)
};

/// Pings dropped when several files are merged because another file already holds the same
/// ping (a file given twice, or two files overlapping in time): a time within 1 ms, a position
/// within 1 m and the same beams with soundings within 5 cm. Dual-head pings (other soundings)
/// and other vessels (elsewhere) are kept.
struct DuplicatePingReport {
  long dropped = 0;
  std::vector<std::string> first;  ///< "b.all: byte 1234 (ping 17) repeats a.all: byte 1000"
  /// "N duplicate ping(s) across files dropped; first: ..." or "" if none.
  std::string summary() const;
};

struct VendorReadReport {
  std::vector<VendorFileReport> files;
  std::vector<SkippedRecord> skipped;  ///< damaged records: file, byte offset, why
  DuplicatePingReport duplicates;      ///< pings another file already holds (dropped)
  long records_skipped() const { return static_cast<long>(skipped.size()); }
};

struct VendorReadOptions {
  int utm_zone = 0;  ///< 1..60 to force a zone; 0: the zone of the first position
};

/// Reads and parses one file (no georeferencing) and applies the plausibility gates
/// (io/vendor_gates.hpp; what they dropped is in the result's `gates`). Throws InputError naming
/// the file if it cannot be read or is not one of the formats at all.
VendorFile read_vendor_file(const std::filesystem::path& file);

/// Reads the files, projects every position to one UTM zone and merges pings and
/// navigation in time order, dropping pings repeated across files (report->duplicates). Navigation
/// has one sample per ping (the ping's own position, or the position fixes interpolated at ping
/// time) carrying the ping's heading. Throws InputError if a file is unreadable, not a vendor file,
/// or has pings but no position at all.
Survey read_vendor_files(const std::vector<std::filesystem::path>& files,
                         VendorReadReport* report = nullptr);
Survey read_vendor_files(const std::vector<std::filesystem::path>& files,
                         const VendorReadOptions& options, VendorReadReport* report = nullptr);

/// The vendor files directly inside `dir`, sorted by name (empty if none).
std::vector<std::filesystem::path> vendor_files_in(const std::filesystem::path& dir);

/// `bathyslam run --survey` entry: a vendor file, or a directory of vendor files, read with
/// read_vendor_files(). Each skipped record, each file's gate summary and the pings repeated
/// across files are written to `log` (if given) as warning lines.
/// Throws InputError if `path` is neither.
Survey load_vendor_survey(const std::filesystem::path& path, const VendorReadOptions& options = {},
                          std::ostream* log = nullptr);

/// Projects already-parsed files (the part of read_vendor_files after parsing); pings another
/// file already holds are dropped and, if `duplicates` is given, counted there.
Survey georeference_vendor_files(std::vector<VendorFile> files,
                                 const VendorReadOptions& options = {},
                                 DuplicatePingReport* duplicates = nullptr);

}  // namespace slam
