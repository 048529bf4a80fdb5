#pragma once
// The survey pipeline: load -> submaps -> pairs -> registration -> pose graph ->
// optimise -> corrected navigation and map -> evaluation. run_pipeline calls the stages of
// IncrementalMapper (pipeline/incremental_mapper.hpp) in order and times them; each stage
// is one or a few calls into the module that does the work.
#include <Eigen/Geometry>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "config/pipeline_config.hpp"
#include "core/survey.hpp"
#include "eval/map_metrics.hpp"
#include "pipeline/pair_registration.hpp"
#include "pipeline/solution_check.hpp"
#include "posegraph/loop_injection.hpp"
#include "refine/trajectory_refinement.hpp"
#include "uncertainty/survey_uncertainty.hpp"

namespace slam {

struct StageTimes {
  double submaps = 0, pairs = 0, registration = 0, graph = 0, evaluation = 0, total = 0;  ///< [s]
  double uncertainty = 0;                                                                 ///< [s]
};

struct PipelineResult {
  std::vector<Submap> submaps;  ///< clouds built with DR navigation
  std::vector<Eigen::Isometry3d> T_world_submap_opt;
  std::vector<PairReport> pairs;
  std::vector<InjectedLoop> injected_loops;  ///< validation.inject_wrong_loops (tests)
  int pose_votes = 0;                        ///< submaps whose registrations disagreed (pose vote)
  PoseGraphSummary graph;
  SolutionCheck solution_check;          ///< truth-free: better than dead reckoning?
  std::vector<NavSample> nav_corrected;  ///< one per survey nav sample
  std::size_t spikes_removed = 0;
  FilterReport filters;  ///< what each filter stage removed
  /// refinement.enabled: the trajectory refined at ping resolution; nav_corrected,
  /// T_world_submap_opt, the map and metrics_optimized then come from it.
  RefinementResult refinement;
  /// Simulated surveys: the true dead-reckoning error parameters (name, value), reported in
  /// metrics.json beside the refinement's estimates. Filled by the caller (it knows the survey
  /// directory); empty otherwise.
  std::vector<std::pair<std::string, double>> dead_reckoning_truth;
  MapMetrics metrics_dr, metrics_optimized, metrics_truth;  ///< truth: simulated surveys only
  /// The submap graph's map when the refinement ran (kept or not), scored the same way, so
  /// one run compares the two (metrics.json maps.submap_graph); invalid otherwise.
  MapMetrics metrics_graph;
  UncertaintyResult uncertainty;  ///< uncertainty.enabled: THU/TVU, grid, S-44
  StageTimes times;
  std::vector<std::string> warnings;  ///< e.g. "no overlapping pairs found"
};

using Log = std::function<void(const std::string&)>;

/// Runs everything in memory. `seabed` (optional) is the true seabed for height error.
PipelineResult run_pipeline(const Survey& survey, const PipelineConfig& config, const Log& log,
                            const std::function<double(double, double)>& seabed = nullptr);

/// run_pipeline in less memory (`bathyslam run`; issue 18), same answers: the truth clouds
/// wait on disk in a scratch directory under `scratch_parent` (empty: the system temporary
/// directory), removed on success and failure, and once the submaps are built the survey's
/// beams that no later stage reads are released (Survey::release_beams: the pings keep their
/// times and ids).
PipelineResult run_pipeline_releasing(Survey& survey, const PipelineConfig& config, const Log& log,
                                      const std::function<double(double, double)>& seabed,
                                      const std::filesystem::path& scratch_parent);

class RegistrationSource;  // pipeline/incremental_mapper.hpp

/// The same stages on submaps built before (staged/: read back from the work directory's
/// store) with the registrations from `source`. Returns false, leaving `result` alone, when
/// the source does not have a batch yet (staged: the next round's registrations).
bool run_pipeline_on(const Survey& survey, const PipelineConfig& config, const Log& log,
                     SubmapSet submaps, RegistrationSource& source, PipelineResult& result,
                     const std::function<double(double, double)>& seabed = nullptr);

}  // namespace slam
