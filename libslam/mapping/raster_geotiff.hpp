#pragma once
// One float grid written as a single-band GeoTIFF (GDAL), georeferenced when the
// survey is: the DEMs and the consistency maps. Written to a temporary name and renamed.
#include <filesystem>
#include <string>
#include <vector>

#include "core/survey.hpp"
#include "eval/consistency.hpp"

namespace slam {

/// Row-major grid, row 0 at the top (north); cells without a value hold `nodata`.
struct GridRaster {
  int width = 0, height = 0;
  double cell_size = 0;         ///< [m]
  double x_min = 0, y_max = 0;  ///< [m] local frame of the upper-left corner
  float nodata = -9999.0f;
  std::vector<float> values;
};

/// Writes `grid` (local metres; projected to UTM when `geo` is valid). Throws InputError
/// naming the file on failure, leaving nothing behind.
void write_raster_geotiff(const std::filesystem::path& file, const GridRaster& grid,
                          const GeoReference& geo, const std::string& description);

/// Several grids of the same size and corner as the bands of one GeoTIFF (band k + 1 is
/// bands[k], described by descriptions[k]); same errors as above.
void write_raster_bands_geotiff(const std::filesystem::path& file,
                                const std::vector<const GridRaster*>& bands,
                                const GeoReference& geo,
                                const std::vector<std::string>& descriptions);

/// The consistency map: every scored cell's error, the rest nodata; empty (0 x 0) if no
/// cell was scored.
GridRaster consistency_raster(const ConsistencyResult& consistency);

/// GDALAllRegister() once per process.
void register_gdal_drivers();

}  // namespace slam
