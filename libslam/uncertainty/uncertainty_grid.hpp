#pragma once
// A depth grid with uncertainty from soundings with uncertainty (docs/uncertainty.md):
// per cell, soundings farther from the cell median than `gate` times their own sigma
// (widened by the cell's robust spread) are outliers; the rest give an inverse-variance
// weighted mean depth. Its variance keeps apart what soundings share: soundings of one
// submap carry one pose error (their weights add before squaring), their own sonar errors
// average out, and the horizontal uncertainty of each submap enters through the cell's
// slope (the depth at the cell centre moves by slope * horizontal error).
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "submap/placed_points.hpp"
#include "uncertainty/s44.hpp"
#include "uncertainty/sounding_uncertainty.hpp"

namespace slam {

struct UncertaintyGrid {
  int width = 0, height = 0;
  double cell_size = 0;         ///< [m]
  double x_min = 0, y_max = 0;  ///< [m] local frame of the upper-left corner (as dem.tif)
  static constexpr float kNoData = -9999.0f;
  std::vector<float> depth;            ///< [m, positive down] at the cell centre
  std::vector<float> uncertainty;      ///< [m] 95 % vertical uncertainty of depth
  std::vector<float> thu;              ///< [m] 95 % horizontal: weighted mean of the soundings'
  std::vector<float> stddev;           ///< [m] of the kept soundings about depth
  std::vector<float> slope;            ///< [m/m] magnitude of the depth gradient (neighbour cells)
  std::vector<std::int32_t> count;     ///< kept soundings
  std::vector<std::int32_t> outliers;  ///< soundings rejected by the gate
  std::vector<S44Order> order;         ///< best IHO S-44 order met (kNone where empty)
  std::string refused;                 ///< why there is no grid (0 x 0), e.g. too many cells
  std::size_t filled() const;          ///< cells with a depth
  /// Cell of a world point, or -1 outside the grid.
  long cell_of(double x, double y) const;
};

/// Grid of `cell_size` over the soundings of every submap (world frame, z up) with their
/// uncertainties (same order). The grid's corner and size are those of dem.tif.
UncertaintyGrid grid_with_uncertainty(const std::vector<std::vector<Eigen::Vector3d>>& soundings,
                                      const std::vector<SoundingUncertainty>& uncertainty,
                                      double cell_size, double gate);
/// The same from points computed as they are read (a map's points never all in memory).
UncertaintyGrid grid_with_uncertainty(const PlacedPoints& soundings,
                                      const std::vector<SoundingUncertainty>& uncertainty,
                                      double cell_size, double gate);

/// The soundings' uncertainties of submap s, computed when the grid needs them.
struct SoundingSource {
  std::function<SoundingUncertainty(std::size_t submap)> compute;
  int num_threads = 1;  ///< submaps computed in parallel; answers do not depend on it
};
/// Soundings per band of grid rows estimated at once (bounded memory, issue 18).
constexpr std::size_t kGridBandSoundings = std::size_t{1} << 21;

/// The same with the uncertainties computed per submap (`source`) when a band of grid rows
/// first reaches the submap and dropped after its last band, so that only the submaps around
/// the band are held (bounded memory, issue 18). Same grid, bit for bit, for any band size.
UncertaintyGrid grid_with_uncertainty(const PlacedPoints& soundings, const SoundingSource& source,
                                      double cell_size, double gate,
                                      std::size_t band_soundings = kGridBandSoundings);

}  // namespace slam
