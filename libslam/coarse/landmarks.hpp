#pragma once
// Landmark segmentation for coarse alignment: cells of the height grid that stand out
// of the local ground (median over a window) by more than a threshold, grouped into
// 4-connected regions of one sign — mounds, boulders, pipelines (+), pockmarks (−).
// Regions touching the grid's edge or a hole are truncated by the swath; their
// centroids would move with the cut and they are flagged.
#include <Eigen/Core>
#include <vector>

#include "coarse/height_grid.hpp"

namespace slam {

struct Landmark {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();  ///< [m] in the grid's frame
  double area = 0;                                     ///< [m^2]
  double peak = 0;                                     ///< [m] largest |height - ground|
  int sign = 1;                                        ///< +1 protruding, -1 depression
  double elongation = 1;   ///< [-] sqrt of the ratio of the principal variances (>= 1)
  double axis_yaw = 0;     ///< [rad] direction of the major principal axis
  bool truncated = false;  ///< touches the grid edge or an empty cell
};

/// Landmarks of a height grid (heights as measured, not detrended).
std::vector<Landmark> segment_landmarks(const HeightGrid& grid, double ground_window,
                                        double min_height, double min_area);

}  // namespace slam
