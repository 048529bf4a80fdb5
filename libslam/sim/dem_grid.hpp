#pragma once
// A real gridded seabed (GeoTIFF, BAG or any raster GDAL reads) as a continuous height
// field for the simulator: `bathyslam simulate --scene dem:FILE`.
//
// Heights are z-up [m]. A raster whose valid values are mostly positive holds depths and is
// negated. Cells without data (the band's nodata value, or non-finite) are filled from a
// pyramid of the valid cells' means, so the field is defined everywhere; height() is
// bilinear between cell centres and constant beyond the grid's edge. The local frame has
// its origin at the centroid of the valid cells, x east and y north (the raster's own
// projected CRS; a geographic raster is refused).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace slam {

class DemGrid {
 public:
  /// Throws InputError naming the file when GDAL cannot read it or it has no valid cell.
  static std::shared_ptr<const DemGrid> read(const std::filesystem::path& file);

  double height(double x, double y) const;  ///< [m] z-up, local frame

  std::string file;
  double cell_size = 0;                   ///< [m] (the larger of the two pixel sizes)
  double valid_fraction = 0;              ///< [-] cells with data
  double mean_height = 0;                 ///< [m] over the valid cells
  double min_height = 0, max_height = 0;  ///< [m] over the valid cells
  /// Bounding box of the valid cells in the local frame [m].
  double valid_x0 = 0, valid_y0 = 0, valid_x1 = 0, valid_y1 = 0;

 private:
  int nx_ = 0, ny_ = 0;
  double x0_ = 0, y0_ = 0;   ///< [m] local position of cell (0, 0)'s centre
  double dx_ = 1, dy_ = -1;  ///< [m] step per column / row (dy < 0 for north-up rasters)
  std::vector<float> z_;     ///< row-major, filled
};

}  // namespace slam
