#include "report/report.hpp"

#include <chrono>

namespace slam {

ReportSummary write_run_report(const std::filesystem::path& dir, const Survey& survey,
                               const PipelineConfig& config, const PipelineResult& result,
                               const RunInfo& info) {
  const auto t0 = std::chrono::steady_clock::now();
  write_report_inputs(dir, survey, config, result, info);
  ReportSummary s = render_report(dir);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace slam
