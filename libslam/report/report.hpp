#pragma once
// The QC report of a run: what `bathyslam run` calls after writing its outputs.
#include <filesystem>

#include "report/html_report.hpp"
#include "report/report_inputs.hpp"

namespace slam {

/// write_report_inputs, then render_report: report.html (and consistency.tif) in `dir`.
ReportSummary write_run_report(const std::filesystem::path& dir, const Survey& survey,
                               const PipelineConfig& config, const PipelineResult& result,
                               const RunInfo& info);

}  // namespace slam
