#pragma once
// What `run` and the staged commands (plan, solve) share: the configuration resolved as run
// resolves it, and the export of a finished pipeline (files, QC report, printed summary).
#include <string>
#include <vector>

#include "config/pipeline_config.hpp"
#include "core/output_dir.hpp"
#include "core/survey.hpp"
#include "pipeline/pipeline.hpp"
#include "report/run_record.hpp"

namespace bathyslam_app {

/// Shell-quoted if needed, so a command line in the report can be pasted back.
std::string shell_quoted(const std::string& s);

/// Checks --config and --set before the (slow) survey read; returns the configuration when a
/// file is given (else defaults, replaced by resolve_config).
slam::PipelineConfig check_config(const std::string& config, const std::vector<std::string>& set);

struct ResolvedConfig {
  slam::PipelineConfig config;
  std::string comment;  ///< survey-derived settings and their reasons (config.yaml header)
};
/// `checked` when --config was given; else the settings derived from the survey plus --set
/// (printed unless quiet).
ResolvedConfig resolve_config(const std::string& config, const std::vector<std::string>& set,
                              const slam::PipelineConfig& checked, const slam::Survey& survey,
                              bool quiet);

/// Reads the survey and prints its one-line summary.
slam::Survey load_and_describe(const std::string& path);

/// The pipeline's log: progress messages unless quiet.
slam::Log pipeline_log(bool quiet);

/// Everything `run` leaves in --out (outputs, report.html), committed, and the summary on
/// stdout. Returns the exit code.
int export_run(slam::OutputDir& out, const std::string& survey_path, const slam::Survey& survey,
               const slam::PipelineConfig& config, const std::string& config_comment,
               slam::PipelineResult& result, const slam::RunInfo& info);

}  // namespace bathyslam_app
