#pragma once
// The files a run leaves for its QC report, beside the ones of pipeline/run_outputs:
// dem_dr.tif (the dead-reckoning DEM, the "before" of dem.tif), consistency.tif and
// consistency_dr.tif (the per-cell consistency error of the optimised and the
// dead-reckoning maps), tracks.csv (dead-reckoning, optimised and true track in local
// metres) and run.json (survey summary, command line). The report is drawn from these
// alone, so `bathyslam report --run DIR` needs nothing else.
#include <filesystem>

#include "pipeline/pipeline.hpp"
#include "report/run_record.hpp"

namespace slam {

/// `info` brings command_line and survey_path; the survey summary is filled in here.
void write_report_inputs(const std::filesystem::path& dir, const Survey& survey,
                         const PipelineConfig& config, const PipelineResult& result, RunInfo info);

}  // namespace slam
