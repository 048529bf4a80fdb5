#pragma once
// What the QC report shows, read back from a run's output directory (the files
// `bathyslam run` leaves there), so that `bathyslam report --run DIR` draws the same
// report as the run itself. Every missing or malformed file is an InputError naming it.
#include <filesystem>
#include <string>
#include <vector>

namespace slam {

/// run.json: the survey summary and how the run was started.
struct RunInfo {
  std::string command_line;  ///< as typed (re-quoted)
  std::string survey_path;
  std::string survey_name;
  std::string source_format;  ///< interchange directory, Kongsberg .all, ...
  long pings = 0, soundings = 0, nav_samples = 0;
  double first_time = 0, last_time = 0;            ///< [s] POSIX UTC of the first / last ping
  int epsg = 0;                                    ///< 0: local frame only
  double origin_easting = 0, origin_northing = 0;  ///< [m] local frame origin in the CRS
  bool has_truth = false;                          ///< simulated survey (nav_truth.csv)
};

struct MapRow {      ///< one map of metrics.json
  std::string name;  ///< dead_reckoning | optimized | ground_truth
  double consistency_rms = 0, consistency_mean = 0, consistency_max = 0;
  long consistency_cells = 0;
  bool has_truth = false;
  double submap_ate_rms = 0, submap_ate_max = 0, nav_ate_rms = 0, nav_ate_max = 0;  ///< [m]
  bool has_height = false;
  double height_rms = 0, height_mean = 0;  ///< [m]
};

struct SubmapRow {  ///< submaps.csv
  int id = 0;
  long points = 0;
  double x_dr = 0, y_dr = 0, yaw_dr_deg = 0, x_opt = 0, y_opt = 0, yaw_opt_deg = 0;
};

struct PairRow {  ///< pairs.csv
  int target = 0, source = 0;
  double overlap = 0;
  bool accepted = false;
  std::string verdict;
  long iterations = 0;
  double inlier_ratio = 0, rms_distance = 0, time_s = 0;
  double dx = 0, dy = 0, dz = 0, dyaw_deg = 0, chi2_after = 0;
  double truth_translation_error = -1, truth_rotation_error_deg = -1;  ///< -1: unknown
};

struct TrackSample {  ///< tracks.csv, local metres
  double time = 0, x_dr = 0, y_dr = 0, x_opt = 0, y_opt = 0, x_truth = 0, y_truth = 0;
};

struct RunRecord {
  std::filesystem::path dir;
  RunInfo info;
  std::string config_yaml;
  std::vector<MapRow> maps;
  double time_total = 0;                                    ///< [s] of the pipeline (metrics.json)
  std::vector<std::pair<std::string, double>> stage_times;  ///< [s]
  std::vector<SubmapRow> submaps;
  std::vector<PairRow> pairs;
  std::vector<TrackSample> track;
};

/// The run.json text for `info`.
std::string run_info_json(const RunInfo& info);

/// Reads run.json, config.yaml, metrics.json, submaps.csv, pairs.csv and tracks.csv.
RunRecord read_run_record(const std::filesystem::path& dir);

}  // namespace slam
