#pragma once
// The survey interchange directory (docs/formats.md): nav.csv, pings.csv,
// optional survey.yaml and, for simulated surveys, nav_truth.csv.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/survey.hpp"
#include "io/plausibility.hpp"

namespace slam {

/// Reads and validates an interchange directory. Throws InputError naming the
/// file and line of the first problem, or naming nav_truth.csv if it does not cover the
/// nav.csv time span. Rows and beams the plausibility gates drop (io/plausibility.hpp) are
/// summarised on `log` as warnings.
Survey read_survey_dir(const std::filesystem::path& dir, std::ostream* log = nullptr);

/// Every file bathyslam writes in a survey directory (import and simulate own them):
/// survey.yaml, nav.csv, pings.csv, nav_truth.csv, sim.yaml, spikes.csv.
const std::vector<std::string>& survey_dir_files();

/// Writes an interchange directory (created if needed); each file is written to a
/// temporary name and renamed.
void write_survey_dir(const Survey& survey, const std::filesystem::path& dir);

/// Reads one navigation file (nav.csv / nav_truth.csv). If it is in lat/lon and
/// `geo` is not yet valid, `geo` is set with its origin at the first fix.
/// Rows the plausibility gates drop are counted in `gates` (if given).
std::vector<NavSample> read_nav_csv(const std::filesystem::path& file, GeoReference& geo,
                                    bool* latlon = nullptr, GateReport* gates = nullptr);

/// Writes a navigation file in x, y or (latlon) lat, lon columns.
void write_nav_csv(const std::filesystem::path& file, const std::vector<NavSample>& nav,
                   bool latlon, const GeoReference& geo);

}  // namespace slam
