#pragma once
// The survey interchange directory (docs/formats.md): nav.csv, pings.csv,
// optional survey.yaml and, for simulated surveys, nav_truth.csv.
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/survey.hpp"
#include "io/plausibility.hpp"

namespace slam {

/// How a survey directory stores its pings: pings.csv (text) or pings.bin (io/pings_bin.hpp).
enum class PingsFormat { kCsv, kBinary };
template <>
struct EnumNames<PingsFormat> {
  static const std::vector<std::pair<PingsFormat, const char*>>& list() {
    static const std::vector<std::pair<PingsFormat, const char*>> l = {
        {PingsFormat::kCsv, "csv"}, {PingsFormat::kBinary, "bin"}};
    return l;
  }
};

/// Reads and validates an interchange directory (pings from pings.csv or pings.bin; a
/// directory holding both is refused). Throws InputError naming the
/// file and line of the first problem, or naming nav_truth.csv if it does not cover the
/// nav.csv time span. Rows and beams the plausibility gates drop (io/plausibility.hpp) are
/// summarised on `log` as warnings.
Survey read_survey_dir(const std::filesystem::path& dir, std::ostream* log = nullptr);

/// Every file bathyslam writes in a survey directory (import and simulate own them):
/// survey.yaml, nav.csv, pings.csv, pings.bin, nav_truth.csv, sim.yaml, spikes.csv, fixes.csv.
const std::vector<std::string>& survey_dir_files();

/// Writes an interchange directory (created if needed); each file is written to a
/// temporary name and renamed.
void write_survey_dir(const Survey& survey, const std::filesystem::path& dir,
                      PingsFormat format = PingsFormat::kCsv);

/// Everything of write_survey_dir but the pings: survey.yaml, nav.csv, nav_truth.csv,
/// fixes.csv (creates the directory).
void write_survey_nav(const Survey& survey, const std::filesystem::path& dir);

/// Streams pings into a survey directory's pings.csv or pings.bin, one ping at a time
/// (a survey need not be held in memory to be written); renamed into place on commit().
class PingFileWriter {
 public:
  PingFileWriter(const std::filesystem::path& dir, PingsFormat format, bool with_sigmas = false);
  ~PingFileWriter();
  void add(const Ping& ping);
  void commit();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reads one navigation file (nav.csv / nav_truth.csv). If it is in lat/lon and
/// `geo` is not yet valid, `geo` is set with its origin at the first fix.
/// Rows the plausibility gates drop are counted in `gates` (if given).
std::vector<NavSample> read_nav_csv(const std::filesystem::path& file, GeoReference& geo,
                                    bool* latlon = nullptr, GateReport* gates = nullptr);

/// Writes a navigation file in x, y or (latlon) lat, lon columns.
void write_nav_csv(const std::filesystem::path& file, const std::vector<NavSample>& nav,
                   bool latlon, const GeoReference& geo);

}  // namespace slam
