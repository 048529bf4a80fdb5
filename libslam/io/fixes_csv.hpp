#pragma once
// fixes.csv of a survey directory (docs/formats.md): absolute position fixes of the vehicle
// (USBL/LBL for an AUV, GNSS for a ship), used by the trajectory refinement (refine/).
#include <filesystem>
#include <vector>

#include "core/survey.hpp"

namespace slam {

/// Columns time, x, y, sigma_h, optional depth and sigma_v (both or neither). Throws
/// InputError naming the file and line on a bad row (non-positive sigma, time going back,
/// depth without sigma_v).
std::vector<PositionFix> read_fixes_csv(const std::filesystem::path& file);

/// Writes fixes.csv (depth and sigma_v columns only if some fix has a depth).
void write_fixes_csv(const std::filesystem::path& file, const std::vector<PositionFix>& fixes);

}  // namespace slam
