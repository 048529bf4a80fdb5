#pragma once
// Landmark-based coarse alignment (after Koshikawa et al.: align segmented objects by
// their centroids, then let point-to-point / plane registration finish). Landmarks of
// both submaps (landmarks.hpp, untruncated ones only) are paired when their sign, area
// and peak height agree; every two pairs whose centroid distances agree give a 2-D
// rigid hypothesis (x, y, yaw) inside the search window; the hypothesis with the most
// landmark inliers (centroids within landmark_match_distance) is refined by a 2-D
// least-squares fit on its inliers. Ambiguity: the best hypothesis at least
// exclusion_radius away, in inliers, over the best.
#include "coarse/coarse_alignment.hpp"

namespace slam {

CoarseResult landmark_align(const PointCloud& target, const PointCloud& source,
                            const Eigen::Isometry3d& T_target_source_init,
                            const CoarseConfig& config);

}  // namespace slam
