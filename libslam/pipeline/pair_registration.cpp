#include "pipeline/pair_registration.hpp"

#include <algorithm>
#include <cmath>

#include "eval/nees.hpp"
#include "pipeline/factor_builder.hpp"
#include "registration/prepared_cloud.hpp"

namespace slam {

std::pair<double, double> truth_error(const SubmapSet& set, int a, int b,
                                      const Eigen::Isometry3d& T_target_source) {
  if (set.truth_submaps.empty()) return {-1.0, -1.0};
  const Eigen::Isometry3d T_true =
      set.truth_submaps[a].T_world_submap.inverse() * set.truth_submaps[b].T_world_submap;
  const Eigen::Isometry3d E = T_true.inverse() * T_target_source;
  return {E.translation().norm(), rad2deg(Eigen::AngleAxisd(E.linear()).angle())};
}

PreparedSubmaps::PreparedSubmaps(const SubmapSet& set, std::size_t capacity)
    : set_(set), capacity_(std::max<std::size_t>(2, capacity)), clouds_(set.submaps.size()) {}
PreparedSubmaps::~PreparedSubmaps() = default;

PreparedCloud& PreparedSubmaps::get(int submap, double voxel_size) {
  std::unique_ptr<PreparedCloud>& c = clouds_.at(submap);
  recent_.erase(std::remove(recent_.begin(), recent_.end(), submap), recent_.end());
  recent_.push_back(submap);
  if (!c || c->voxel_size() != voxel_size) {
    c = std::make_unique<PreparedCloud>(set_.submaps[submap].cloud, voxel_size);
    ++prepared_;
  }
  while (recent_.size() > capacity_) {
    clouds_[recent_.front()].reset();
    recent_.erase(recent_.begin());
  }
  return *c;
}

PairReport register_pair(const SubmapSet& set, PreparedSubmaps& prepared, const SubmapPair& pair,
                         const Eigen::Isometry3d& T_init, double source_overlap,
                         const PipelineConfig& cfg) {
  PairReport rep;
  rep.pair = pair;
  rep.T_target_source_init = T_init;
  const double voxel = cfg.registration.voxel_size;
  PreparedCloud& target = prepared.get(pair.target, voxel);
  PreparedCloud& source = prepared.get(pair.source, voxel);
  rep.coarse.method = CoarseMethod::kNone;
  rep.coarse.T_target_source = T_init;
  // Fine registration from the prediction, checked (jump and basin about its start).
  Check check;
  auto fine = [&](const Eigen::Isometry3d& T_start, double overlap) {
    rep.T_target_source_start = T_start;
    rep.registration = register_prepared(target, source, T_start, cfg.registration);
    check = check_registration(rep.registration, T_start, overlap, cfg.validation);
    rep.beyond_jump_only = false;
    if (check.passed()) {
      Matrix6d spread;
      check = check_basin(target, source, T_start, rep.registration, cfg.registration,
                          cfg.validation, &spread);
      if (check.passed()) rep.registration.covariance += spread;  // zero unless basin_covariance
    } else if (cfg.validation.pose_vote && is_jump(check.verdict)) {
      // Every other check passed (they run before the jump bounds): a far answer if it
      // also has a basin.
      rep.beyond_jump_only =
          check_basin(target, source, T_start, rep.registration, cfg.registration, cfg.validation)
              .passed();
    }
  };
  fine(T_init, source_overlap);
  // Only if that fails, coarse alignment (if configured) searches the window around the
  // prediction and the fine registration starts again from its answer, checked about that
  // start: the coarse stage is bounded by its own window (>= 3 sigma of the prediction's
  // error), the fine stage by max_translation_jump. A coarse answer is coarser than a
  // prediction the fine registration already accepts (docs/results.md, coarse alignment).
  if (!check.passed() && cfg.coarse.method != CoarseMethod::kNone) {
    rep.coarse = coarse_align(set.submaps[pair.target].cloud, set.submaps[pair.source].cloud,
                              T_init, cfg.coarse);
    // After a move of up to search_radius the footprint overlap of the prediction says
    // nothing; the pair must show the full min_inlier_ratio (docs/results.md: wrong coarse
    // answers keep fewer inliers than right ones).
    if (rep.coarse.success) fine(rep.coarse.T_target_source, 1.0);
  }
  rep.outcome = check.verdict;
  rep.accepted = check.passed();
  rep.verdict = rep.accepted ? "accepted" : check.message;
  std::tie(rep.truth_translation_error, rep.truth_rotation_error) =
      truth_error(set, pair.target, pair.source, rep.registration.T_target_source);
  if (!set.truth_submaps.empty()) {
    const Eigen::Isometry3d T_true = set.truth_submaps[pair.target].T_world_submap.inverse() *
                                     set.truth_submaps[pair.source].T_world_submap;
    rep.truth_nees = relative_pose_nees(T_true, rep.registration.T_target_source,
                                        factor_covariance(rep.registration, cfg.validation),
                                        cfg.graph.dof == PoseGraphOptions::Dof::kFour);
  }
  return rep;
}

}  // namespace slam
