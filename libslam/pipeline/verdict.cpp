#include "pipeline/verdict.hpp"

namespace slam {

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::kAccepted:
      return "accepted";
    case Verdict::kNotRegistered:
      return "not-registered";
    case Verdict::kNoConvergence:
      return "no-convergence";
    case Verdict::kNonFinite:
      return "non-finite";
    case Verdict::kFewInliers:
      return "few-inliers";
    case Verdict::kHighRms:
      return "high-rms";
    case Verdict::kTranslationJump:
      return "translation-jump";
    case Verdict::kRotationJump:
      return "rotation-jump";
    case Verdict::kBasinNoConvergence:
      return "basin-no-convergence";
    case Verdict::kBasinMismatch:
      return "basin-mismatch";
    case Verdict::kNoHorizontalBasin:
      return "no-horizontal-basin";
    case Verdict::kPoseVote:
      return "pose-vote";
    case Verdict::kPairwiseInconsistent:
      return "pairwise-inconsistent";
    case Verdict::kGraphInconsistent:
      return "graph-inconsistent";
  }
  return "unknown";
}

}  // namespace slam
