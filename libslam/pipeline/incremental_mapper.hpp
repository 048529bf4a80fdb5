#pragma once
// The submap pose-graph mapper behind `bathyslam run`: it owns the submaps, the candidate
// pairs, their registrations and the pose graph, and advances them one stage per call.
// run_pipeline (pipeline/pipeline.hpp) calls the stages in order; each stage is one or a
// few calls into the modules that do the work (submap/, overlap/, registration/,
// posegraph/, mapping/, eval/).
#include <Eigen/Geometry>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "overlap/footprint.hpp"
#include "pipeline/pair_registration.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/submap_builder.hpp"
#include "posegraph/loop_consistency.hpp"
#include "posegraph/pose_graph.hpp"

namespace slam {

class Progress;

/// Where the mapper's pair registrations come from: `register_pair` in this process (the
/// default, `bathyslam run`), or results computed elsewhere (staged/: the rounds of
/// plan / register-pairs / solve). `fine_only`: the pose vote's restarts, without coarse
/// alignment. A source that does not have a result yet returns a placeholder and says so in
/// pending(); the mapper then stops at the end of the current batch (the registrations that
/// depend only on the graph solved so far).
class RegistrationSource {
 public:
  virtual ~RegistrationSource() = default;
  virtual PairReport register_pair(const SubmapSet& set, PreparedSubmaps& prepared,
                                   const SubmapPair& pair, const Eigen::Isometry3d& T_init,
                                   double source_overlap, bool fine_only) = 0;
  virtual bool pending() const { return false; }
};

class IncrementalMapper {
 public:
  /// `source`: where registrations come from; nullptr = registered here (register_pair).
  /// `scratch_parent`: where the truth clouds' on-disk store (submap/cloud_store) is made
  /// (empty: the system temporary directory); it is removed by evaluate() or with the mapper.
  IncrementalMapper(const Survey& survey, const PipelineConfig& config, Log log,
                    RegistrationSource* source = nullptr,
                    std::filesystem::path scratch_parent = {});
  ~IncrementalMapper();

  /// 1. Submaps cut from dead reckoning and cleaned by the filters (the truth copies' clouds
  ///    go to the on-disk store as they are built).
  /// `release`: the survey (the mapper's own, writable), whose beams are released as the
  /// submaps take them (build_submaps).
  void build_submaps(Survey* release = nullptr);
  /// 1 (staged): submaps built before (by build_submaps, read back from a store).
  void use_submaps(SubmapSet set);
  /// 2. Candidate pairs from the swath footprints (widened by the odometry chain's
  ///    uncertainty when configured) and the graph's nodes and odometry factors.
  void find_pairs();
  /// 3. Every submap in time order: its pairs registered from the graph solved so far,
  ///    the pose vote when they disagree, the accepted ones added as loop factors and the
  ///    graph solved and pruned. False if it stopped at a batch the RegistrationSource does
  ///    not have yet (always true when registering here).
  bool register_incrementally();
  /// 3b. config.refine_passes times: every pair registered again from the solved poses.
  ///     False as register_incrementally.
  bool refinement_passes();
  /// Testing aid (validation.inject_wrong_loops): deliberately wrong loop factors.
  void inject_wrong_loops();
  /// 4. Final solve and pruning; the truth-free solution check (dead reckoning if it fails).
  void solve_and_check();
  /// Corrected navigation from the solved submap poses (mapping/nav_correction.hpp).
  void correct_navigation();
  /// 4c. With refinement.enabled (and the solution check passed): the survey-wide trajectory
  /// refinement at ping resolution (refine/), from the corrected navigation; the navigation,
  /// the submap poses at their anchors and the evaluated map then come from it.
  void refine_trajectory();
  /// 5. Dead-reckoning, optimised and (simulated surveys) true maps scored side by side, one
  ///    map's world points in memory at a time; frees the truth submaps and the registration's
  ///    prepared clouds (unused after this).
  void evaluate(const std::function<double(double, double)>& seabed);
  /// 6. With uncertainty.enabled: pose marginals of the final graph and of dead reckoning,
  ///    THU/TVU per sounding, the grid with uncertainty, S-44 (uncertainty/survey_uncertainty).
  void estimate_uncertainty(const std::function<double(double, double)>& seabed);

  /// The result so far (moves the submaps out: call last).
  PipelineResult take_result();
  StageTimes& times() { return out_.times; }

 private:
  void say(const std::string& s) const;
  void prune(Progress* progress = nullptr);
  double source_overlap(std::size_t k) const;
  PairReport register_at(std::size_t k, const Eigen::Isometry3d& T_world_source,
                         const PipelineConfig& config) const;
  PairReport register_from_graph(std::size_t k) const;
  void vote(int j);
  void add_predicted_pairs(int j);
  /// Pairs of submap j registered (and voted on): the accepted ones become loop factors.
  /// Returns whether any was added.
  bool add_loop_factors(int j);

  void after_submaps();

  const Survey& survey_;
  const PipelineConfig cfg_;  ///< with_threads(config)
  PipelineConfig fine_only_;  ///< cfg_ without coarse alignment (pose vote restarts)
  Log log_;
  RegistrationSource* source_;  ///< never null (own_source_ when registering here)
  std::unique_ptr<RegistrationSource> own_source_;
  std::filesystem::path scratch_parent_;
  /// Simulated surveys: the truth submaps' clouds, on disk from build until evaluate().
  std::unique_ptr<CloudStore> truth_store_;
  PipelineResult out_;
  SubmapSet set_;
  /// The submaps' clouds prepared once for all their registrations (after build_submaps).
  std::unique_ptr<PreparedSubmaps> prepared_;
  int n_ = 0;
  std::vector<Eigen::Isometry3d> T_dr_;  ///< dead-reckoning submap poses
  /// The submap graph's result when the refinement ran (scored beside it: metrics_graph).
  std::vector<Eigen::Isometry3d> T_graph_;
  std::vector<NavSample> nav_graph_;
  std::vector<Footprint> footprints_;  ///< at dead reckoning
  std::vector<double> track_;          ///< [m] between consecutive anchors
  std::vector<SubmapPair> pairs_;
  std::vector<std::vector<std::size_t>> pairs_of_source_;
  std::vector<int> edge_of_pair_;  ///< graph edge of pair k, -1 none
  PoseGraph graph_;
  /// Pairwise loop consistency values kept between the solves of the growing graph (one per
  /// submap with new loops): each pair is computed once, not once per solve.
  LoopConsistencyCache consistency_;
  std::vector<Footprint> footprint_now_;  ///< at footprint_pose_ (predicted pairs)
  std::vector<Eigen::Isometry3d> footprint_pose_;
};

/// One line of the run's log for pair `pair` and its registration `report`.
std::string describe_pair(const SubmapPair& pair, const PairReport& report);

}  // namespace slam
