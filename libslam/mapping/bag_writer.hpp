#pragma once
// A gridded surface with uncertainty as BAG 2 (Bathymetry Attributed Grid, HDF5) through
// GDAL's BAG driver: band 1 elevation (metres, positive up: minus depth), band 2 its
// uncertainty (metres, 95 %), the survey's projected CRS. Written to a temporary name and
// renamed. BAG requires a CRS, so only georeferenced surveys get one.
#include <filesystem>
#include <string>

#include "core/survey.hpp"
#include "mapping/raster_geotiff.hpp"

namespace slam {

constexpr float kBagNoData = 1000000.0f;  ///< the BAG specification's no-data value

/// `depth` (positive down, its nodata where empty) and `uncertainty` share size and corner.
/// Throws InputError naming the file if `geo` is not valid or GDAL cannot write it (nothing
/// is left behind).
/// `vertical_epsg` is the EPSG code of the elevation's vertical CRS (e.g. 5829, Instantaneous
/// Water Level height), written as the BAG's vertical reference system; 0: "unknown".
void write_bag(const std::filesystem::path& file, const GridRaster& depth,
               const GridRaster& uncertainty, const GeoReference& geo, const std::string& abstract,
               int vertical_epsg = 0);

}  // namespace slam
