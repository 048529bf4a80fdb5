#include "coarse/coarse_alignment.hpp"

#include "coarse/heightfield_alignment.hpp"
#include "coarse/landmark_alignment.hpp"

namespace slam {

CoarseResult finish_coarse(CoarseResult r, const std::string& why, const Eigen::Isometry3d& T_init,
                           std::chrono::steady_clock::time_point t0) {
  r.failure = why;
  r.success = why.empty();
  if (!r.success) r.T_target_source = T_init;
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

CoarseResult coarse_align(const PointCloud& target, const PointCloud& source,
                          const Eigen::Isometry3d& T_init, const CoarseConfig& cfg) {
  if (cfg.method == CoarseMethod::kHeightfield)
    return heightfield_align(target, source, T_init, cfg);
  if (cfg.method == CoarseMethod::kLandmark) return landmark_align(target, source, T_init, cfg);
  if (cfg.method == CoarseMethod::kAuto) {
    // The height-field search is the more reliable on our data (docs/results.md); the
    // landmarks are the fallback when it is ambiguous or featureless.
    const CoarseResult hf = heightfield_align(target, source, T_init, cfg);
    if (hf.success) return hf;
    CoarseResult lm = landmark_align(target, source, T_init, cfg);
    lm.time_s += hf.time_s;
    if (!lm.success) lm.failure = "heightfield: " + hf.failure + "; landmark: " + lm.failure;
    return lm;
  }
  CoarseResult r;
  r.method = cfg.method;
  r.T_target_source = T_init;
  r.failure = "coarse alignment off";
  return r;
}

}  // namespace slam
