#pragma once
// The uncertainty products of a run (uncertainty.enabled): soundings.csv, the bands of
// dem_uncertainty.tif, dem.bag, the "uncertainty" object of metrics.json and the S-44 table
// of the printed summary. Every file is written to a temporary name and renamed.
#include <filesystem>
#include <string>
#include <vector>

#include "core/json_writer.hpp"
#include "pipeline/pipeline.hpp"

namespace slam {

/// Writes the files into `dir`; returns warnings (dem.bag skipped without a georeference).
std::vector<std::string> write_uncertainty_outputs(const std::filesystem::path& dir,
                                                   const Survey& survey,
                                                   const PipelineConfig& config,
                                                   const PipelineResult& result);

/// The "uncertainty" object of metrics.json (nothing if it was not computed).
void uncertainty_json(JsonWriter& json, const UncertaintyResult& uncertainty);

/// Share of grid cells meeting each IHO S-44 order, dead reckoning and optimised side by
/// side (markdown), with the calibration against the truth when known; "" if not computed.
std::string s44_table(const UncertaintyResult& uncertainty, const std::string& label = "optimized");

}  // namespace slam
