#pragma once
// Everything `bathyslam run` leaves in --out. Each file is written to a temporary
// name and renamed; the directory is checked for writability before any work.
#include <filesystem>
#include <string>

#include "pipeline/pipeline.hpp"

namespace slam {

/// Creates `dir` if needed and proves it writable; throws InputError otherwise.
void prepare_output_dir(const std::filesystem::path& dir);

/// nav_corrected.csv, submaps.csv, pairs.csv, map.ply, dem.tif, metrics.json,
/// config.yaml (the resolved configuration).
void write_run_outputs(const std::filesystem::path& dir, const Survey& survey,
                       const PipelineConfig& config, const PipelineResult& result,
                       const std::string& config_comment = {});

/// The before/after table printed at the end of a run (markdown); `label` names the
/// row of result.metrics_optimized.
std::string summary_table(const PipelineResult& result, const std::string& label = "optimized");

/// metrics.json text.
std::string metrics_json(const PipelineResult& result);

}  // namespace slam
