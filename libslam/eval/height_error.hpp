#pragma once
// Height error of a map against a known seabed: RMS of z - h(x, y) over all points.
#include <Eigen/Core>
#include <functional>
#include <vector>

namespace slam {

struct HeightError {
  double rms = 0, mean = 0;  ///< [m]
  std::size_t count = 0;
};

/// Sums of a height error taken one submap at a time (evaluation streams its world points).
struct HeightSums {
  double ss = 0, s1 = 0;
  std::size_t count = 0;
  void add(const std::vector<Eigen::Vector3d>& points,
           const std::function<double(double, double)>& seabed);
  HeightError result() const;
};

HeightError height_error(const std::vector<std::vector<Eigen::Vector3d>>& maps,
                         const std::function<double(double, double)>& seabed);

}  // namespace slam
