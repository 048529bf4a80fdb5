#pragma once
// Everything `bathyslam run` leaves in --out. Each file is written to a temporary
// name and renamed; the directory is checked for writability before any work.
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/pipeline.hpp"

namespace slam {

/// Creates `dir` if needed and proves it writable; throws InputError otherwise.
void prepare_output_dir(const std::filesystem::path& dir);

/// nav_corrected.csv, submaps.csv, pairs.csv, map.ply, dem.tif, metrics.json,
/// config.yaml (the resolved configuration); with uncertainty.enabled also soundings.csv,
/// dem_uncertainty.tif and dem.bag (pipeline/uncertainty_outputs.hpp). Returns warnings (a metric
/// that is not finite, written to metrics.json as null).
std::vector<std::string> write_run_outputs(const std::filesystem::path& dir, const Survey& survey,
                                           const PipelineConfig& config,
                                           const PipelineResult& result,
                                           const std::string& config_comment = {});

/// The before/after table printed at the end of a run (markdown); `label` names the
/// row of result.metrics_optimized.
std::string summary_table(const PipelineResult& result, const std::string& label = "optimized");

/// How the optimisation moved one submap from its dead-reckoning pose (world frame, z up).
/// dz is the vertical offset the graph estimated for the submap: positive means its
/// soundings were too deep by dz (tide, draft, heave bias, sound speed) and were raised.
struct SubmapShift {
  int id = 0;
  double dx = 0, dy = 0, dz = 0;  ///< [m] T_opt translation - T_dr translation
  double dyaw_deg = 0;            ///< [deg]
};
std::vector<SubmapShift> submap_shifts(const PipelineResult& result);

/// The per-submap vertical offsets as printed after the summary table (all submaps up to
/// 12, else their range and the largest ones; metrics.json has every one).
std::string vertical_offsets_text(const PipelineResult& result);

/// metrics.json: always valid JSON; a non-finite number is written as null and its key
/// listed in null_keys ("maps.optimized.submap_ate_rms").
struct MetricsJson {
  std::string text;
  std::vector<std::string> null_keys;
};
MetricsJson metrics_json_document(const PipelineResult& result);
std::string metrics_json(const PipelineResult& result);  ///< metrics_json_document().text

}  // namespace slam
