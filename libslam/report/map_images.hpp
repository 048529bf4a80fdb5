#pragma once
// The report's map pictures, drawn by GDAL: rasters warped onto one common view
// (gdalwarp), depth maps hillshaded (gdaldem hillshade) under a colour relief (gdaldem
// color-relief), written as PNG (GDAL's PNG driver) in memory. GDAL stays in the .cpp.
#include <filesystem>
#include <string>
#include <vector>

#include "report/colour_ramp.hpp"

namespace slam {

/// A north-up pixel grid in the rasters' coordinates (CRS units, or local metres).
struct MapView {
  double x_min = 0, y_max = 0;  ///< upper-left corner
  double pixel = 1;             ///< pixel size (CRS units)
  int width = 0, height = 0;    ///< [px]
};

/// The union of the rasters' extents, at their finest cell or coarser so that the longer
/// side has at most `max_pixels`. Throws InputError naming a raster GDAL cannot open.
MapView union_view(const std::vector<std::filesystem::path>& rasters, int max_pixels);

/// Valid (non-nodata) values of `raster` at quantiles `q` (each 0..1); empty if none.
/// With `view`, of the raster resampled onto that view only.
std::vector<double> raster_quantiles(const std::filesystem::path& raster,
                                     const std::vector<double>& q, const MapView* view = nullptr);

/// The square of side `side` (CRS units) inside `view`, at least half covered by both
/// rasters, with the most pixels where a - b > threshold: for the consistency errors of the
/// dead-reckoning (a) and optimised (b) maps, where the optimisation undid most doubling.
/// As a view of `pixels` x `pixels`; width 0 if no square has such a pixel.
MapView most_improved_window(const std::filesystem::path& a, const std::filesystem::path& b,
                             const MapView& view, double side, int pixels, double threshold);

/// PNG of a depth raster (positive down) on `view`: colour relief over [lo, hi] metres
/// with depth_ramp(), multiplied by a hillshade (vertical exaggeration `z_factor`); nodata
/// transparent. Holes up to `fill_pixels` wide (cells between pings without a sounding)
/// are filled for the picture (gdal_fillnodata); the raster itself is not changed.
std::string hillshaded_depth_png(const std::filesystem::path& dem, const MapView& view, double lo,
                                 double hi, double z_factor, double fill_pixels);

/// PNG of any raster on `view`: colour relief over [lo, hi] with `ramp`, nodata transparent,
/// holes up to `fill_pixels` wide filled for the picture.
std::string colour_relief_png(const std::filesystem::path& raster, const MapView& view, double lo,
                              double hi, const std::vector<ColourStop>& ramp, double fill_pixels);

/// "data:image/png;base64,..." of PNG bytes, for an <img> inside a self-contained page.
std::string png_data_uri(const std::string& png);

}  // namespace slam
