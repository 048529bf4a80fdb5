#pragma once
// report.html: the QC report of one run, drawn from the files in its output directory
// (report/run_record.hpp) and self-contained (maps embedded as PNG, plots as inline SVG,
// no network), so it opens offline from the file system.
#include <filesystem>
#include <string>

namespace slam {

struct ReportSummary {
  std::filesystem::path file;  ///< the report written
  std::size_t bytes = 0;
  int images = 0;      ///< embedded map images
  double seconds = 0;  ///< [s] to read the run and draw the report
};

/// Reads the run in `run_dir` and writes `run_dir`/report.html (temporary name, renamed).
/// Throws InputError naming a missing or malformed run file; nothing is written then.
ReportSummary render_report(const std::filesystem::path& run_dir);

}  // namespace slam
