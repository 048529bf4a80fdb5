#pragma once
// Point-cloud files for `bathyslam register`: PLY (ascii, binary little/big endian), PCD
// (ascii, binary) and CSV/text with x, y, z columns (header optional). Only x, y, z are
// read, and from CSV with a header optionally a per-point covariance [m^2] in columns
// cxx, cxy, cxz, cyy, cyz, czz (PointCloud::sensor_covariances, used by picp/semi-picp). Bad input
// throws InputError naming the file and line or byte offset.
#include <filesystem>

#include "core/point_cloud.hpp"

namespace slam {

/// Reads by extension (.ply, .pcd, .csv/.txt/.xyz).
PointCloud read_point_cloud(const std::filesystem::path& file);

/// Writes x, y, z as CSV with a header (temporary file, then rename).
void write_point_cloud_csv(const std::filesystem::path& file, const PointCloud& cloud);

}  // namespace slam
