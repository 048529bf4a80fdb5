#pragma once
// What became of a pair's registration, as a value: the code decides behaviour (the pose
// vote's far answers, tests, reports), the message is the human text pairs.csv and the log
// carry.
#include <string>

namespace slam {

enum class Verdict {
  kAccepted,              ///< a loop factor of the graph
  kNotRegistered,         ///< no registration yet
  kNoConvergence,         ///< registration failed (RegistrationResult::status says how)
  kNonFinite,             ///< non-finite pose or covariance
  kFewInliers,            ///< inlier ratio below validation.min_inlier_ratio x overlap
  kHighRms,               ///< RMS distance above validation.max_rms_distance
  kTranslationJump,       ///< moved further than validation.max_translation_jump
  kRotationJump,          ///< rotated further than validation.max_rotation_jump
  kBasinNoConvergence,    ///< basin test: a restart did not converge
  kBasinMismatch,         ///< basin test: a restart converged elsewhere
  kNoHorizontalBasin,     ///< basin test (basin_covariance): no horizontal direction returns
  kPoseVote,              ///< disagrees with the pose most of the submap's pairs confirm
  kPairwiseInconsistent,  ///< switched off: outside the largest mutually consistent loop set
  kGraphInconsistent,     ///< switched off: chi2 above the bound after the graph solve
};

/// Stable short name ("basin-mismatch"): the category reports colour and count by.
const char* verdict_name(Verdict v);

/// A check's outcome: kAccepted and an empty message when it passed.
struct Check {
  Verdict verdict = Verdict::kAccepted;
  std::string message;
  bool passed() const { return verdict == Verdict::kAccepted; }
};

/// The far answers the pose vote may weigh: rejected only by the jump bounds.
inline bool is_jump(Verdict v) {
  return v == Verdict::kTranslationJump || v == Verdict::kRotationJump;
}

}  // namespace slam
