#pragma once
// A 2.5-D height field on a horizontal grid: mean height per cell of a point set,
// empty cells marked. The common input of both coarse-alignment methods.
#include <Eigen/Geometry>
#include <vector>

namespace slam {

struct HeightGrid {
  double cell = 1;        ///< [m]
  double x0 = 0, y0 = 0;  ///< [m] corner of cell (0, 0)
  int nx = 0, ny = 0;
  std::vector<double> h;  ///< [m] mean height per cell, NaN = empty (row-major, ix fastest)

  bool valid(int ix, int iy) const {
    return ix >= 0 && iy >= 0 && ix < nx && iy < ny && h[iy * nx + ix] == h[iy * nx + ix];
  }
  double at(int ix, int iy) const { return h[iy * nx + ix]; }
  int count_valid() const;
  /// Centre of cell (ix, iy) [m].
  Eigen::Vector2d centre(int ix, int iy) const {
    return {x0 + (ix + 0.5) * cell, y0 + (iy + 0.5) * cell};
  }
};

/// Grid of the finite points (x, y, z) [m]; non-finite points are skipped. Empty when
/// no point is finite.
HeightGrid make_height_grid(const std::vector<Eigen::Vector3d>& points, double cell);

/// Least-squares plane z = a + b x + c y through the valid cells, subtracted in place.
/// Returns the RMS of what is left [m] (0 for fewer than 3 cells).
double remove_plane(HeightGrid& grid);

/// Local ground: median of the valid cells within +-window/2 (evaluated on blocks of
/// window/4 and interpolated bilinearly), NaN where a cell is empty.
std::vector<double> local_ground(const HeightGrid& grid, double window);

/// The valid cells as points (cell centre x, y, height) [m].
std::vector<Eigen::Vector3d> grid_points(const HeightGrid& grid);

/// Median of target height - moved source height over the source cells that land on
/// valid target cells after the horizontal motion D (its z part ignored) [m]; 0 if none.
double median_height_offset(const HeightGrid& target, const HeightGrid& source,
                            const Eigen::Isometry3d& D);

}  // namespace slam
