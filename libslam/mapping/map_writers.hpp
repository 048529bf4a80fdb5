#pragma once
// Map products: the corrected point cloud (PLY, double coordinates) and a gridded
// depth model (GeoTIFF via GDAL, georeferenced when the survey is). Both are
// written to a temporary name and renamed.
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "core/survey.hpp"
#include "submap/placed_points.hpp"

namespace slam {

/// An extra float vertex property of the PLY: one value per point of every submap.
struct PlyFloatProperty {
  std::string name;  ///< e.g. "thu"
  /// One vector per map (submap), each as long as its points; not copied (the caller's).
  std::vector<const std::vector<float>*> values;
};

/// Binary little-endian PLY with double x, y, z, an int submap id and the `extra` float
/// properties (in order) per vertex.
void write_map_ply(const std::filesystem::path& file,
                   const std::vector<std::vector<Eigen::Vector3d>>& maps,
                   const std::vector<PlyFloatProperty>& extra = {});
/// The same from points computed as they are written (a map's points never all in memory).
void write_map_ply(const std::filesystem::path& file, const PlacedPoints& maps,
                   const std::vector<PlyFloatProperty>& extra = {});

struct DemInfo {
  int width = 0, height = 0;
  double cell_size = 0;
  double x_min = 0, y_max = 0;  ///< [m] local frame of the upper-left corner
  int filled_cells = 0;
};

/// Size, cell, corner and CRS (EPSG code, 0 if none) of an existing GeoTIFF DEM.
/// Throws InputError naming the file if GDAL cannot open it.
struct DemHeader {
  int width = 0, height = 0;
  double cell_size = 0, x_min = 0, y_max = 0;  ///< in the file's CRS units
  int epsg = 0;
};
DemHeader read_dem_header(const std::filesystem::path& file);

/// Largest DEM written (cells); a larger grid is an InputError naming its size and span,
/// raised before anything is allocated.
constexpr double kMaxDemCells = 100e6;

/// Mean depth (positive down, metres) per cell; nodata = -9999.
DemInfo write_dem_geotiff(const std::filesystem::path& file,
                          const std::vector<std::vector<Eigen::Vector3d>>& maps, double cell_size,
                          const GeoReference& geo);
/// The same from points computed as they are read (a map's points never all in memory).
DemInfo write_dem_geotiff(const std::filesystem::path& file, const PlacedPoints& maps,
                          double cell_size, const GeoReference& geo);

}  // namespace slam
