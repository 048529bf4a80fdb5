#pragma once
// Coarse alignment before fine registration: when the predicted relative pose of two
// submaps is tens of metres / degrees off (large drift), ICP-family methods start
// outside their basin. These methods search x, y, yaw globally within a window around
// the prediction and hand the fine registration a start inside its basin.
//   landmark:    protruding / depressed objects segmented against a local ground,
//                matched between the submaps, aligned by their centroids.
//   heightfield: correspondence-free search over yaw steps x (x, y) shifts maximising
//                the normalised cross-correlation of the two detrended 2.5-D height grids.
//   auto:        heightfield, then landmark if the height field is not conclusive.
#include <Eigen/Geometry>
#include <chrono>
#include <string>

#include "core/enum_names.hpp"
#include "core/point_cloud.hpp"

namespace slam {

/// Coarse alignment before registration: off, landmark centroids, height-field search, or
/// the height field with the landmarks as fallback.
enum class CoarseMethod { kNone, kLandmark, kHeightfield, kAuto };
template <>
struct EnumNames<CoarseMethod> {
  static const std::vector<std::pair<CoarseMethod, const char*>>& list() {
    static const std::vector<std::pair<CoarseMethod, const char*>> l = {
        {CoarseMethod::kNone, "none"},
        {CoarseMethod::kLandmark, "landmark"},
        {CoarseMethod::kHeightfield, "heightfield"},
        {CoarseMethod::kAuto, "auto"}};
    return l;
  }
};

struct CoarseConfig {
  CoarseMethod method = CoarseMethod::kNone;  ///< none | landmark | heightfield | auto
  double search_radius =
      40;                 ///< [m] horizontal search around the prediction (>= 3 sigma of its error)
  double yaw_range = 20;  ///< [deg] +- around the predicted yaw
  // --- heightfield ---
  double cell_size = 1.0;  ///< [m] finest height-grid cell
  int levels = 3;          ///< coarse-to-fine levels; the coarsest cell is cell_size * 2^(levels-1)
  double min_score = 0.5;  ///< [-] NCC of the best alignment below this: failure
  double max_ambiguity =
      0.9;  ///< [-] second-best / best NCC (both refined) above this: ambiguous, failure
  double exclusion_radius = 8;  ///< [m] distinct peaks are at least this far apart
  double min_overlap = 0.1;  ///< [-] overlapping cells / cells of the smaller grid, per candidate
  double min_relief =
      0.08;            ///< [m] RMS of the detrended heights; flatter seabed: featureless, failure
  int hypotheses = 4;  ///< [-] best distinct peaks of the coarsest level refined to the finest
  bool reject_window_edge =
      true;  ///< an answer within one coarsest cell of the window's edge: failure
  // --- landmark ---
  double ground_window = 40;             ///< [m] local ground = median height over this window
  double landmark_min_height = 0.4;      ///< [m] |height - ground| of an object cell
  double landmark_min_area = 8;          ///< [m^2] smaller objects are noise
  double landmark_match_distance = 2.0;  ///< [m] centroid distance of an inlier landmark match
  int min_landmark_matches = 4;          ///< inlier matches needed for a landmark alignment
  double landmark_max_ambiguity = 0.7;   ///< [-] matches of the best other hypothesis / best
  int num_threads = 2;                   ///< answers do not depend on it
};

/// What a coarse alignment found. Never thrown: failure is `success = false` + `failure`.
struct CoarseResult {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();  ///< the prediction if failed
  bool success = false;
  CoarseMethod method = CoarseMethod::kNone;  ///< that produced the answer (or was tried last)
  std::string failure;                        ///< empty on success, else why not
  double score = 0;         ///< heightfield: NCC of the best peak; landmark: inlier matches
  double second_score = 0;  ///< best alternative at least exclusion_radius away (same units;
                            ///< heightfield: see heightfield_alignment.hpp)
  double ambiguity = 1;     ///< second_score / score (1 = no preference)
  double overlap = 0;       ///< [-] overlapping cells / source cells at the answer
  int landmarks_target = 0, landmarks_source = 0;  ///< segmented objects (landmark method)
  double shift = 0;   ///< [m] horizontal correction applied to the prediction
  double yaw = 0;     ///< [deg] yaw correction applied to the prediction
  double time_s = 0;  ///< wall time
};

/// Coarse alignment of `source` onto `target` within the configured window around
/// T_target_source_init (roll and pitch of the prediction are kept).
CoarseResult coarse_align(const PointCloud& target, const PointCloud& source,
                          const Eigen::Isometry3d& T_target_source_init,
                          const CoarseConfig& config);

/// How every coarse method ends: `why` empty = success; on failure the answer falls back
/// to the prediction T_init. Sets failure, success and time_s (since t0); returns r.
CoarseResult finish_coarse(CoarseResult r, const std::string& why, const Eigen::Isometry3d& T_init,
                           std::chrono::steady_clock::time_point t0);

}  // namespace slam
