#include "mapping/map_writers.hpp"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/text_format.hpp"
#include "mapping/raster_geotiff.hpp"

namespace slam {

void write_map_ply(const std::filesystem::path& file,
                   const std::vector<std::vector<Eigen::Vector3d>>& maps,
                   const std::vector<PlyFloatProperty>& extra) {
  write_map_ply(file, PlacedPoints(maps), extra);
}

void write_map_ply(const std::filesystem::path& file, const PlacedPoints& maps,
                   const std::vector<PlyFloatProperty>& extra) {
  const std::size_t n = maps.total();
  for (const PlyFloatProperty& p : extra) {
    bool same = p.values.size() == maps.submaps();
    for (std::size_t s = 0; same && s < maps.submaps(); ++s)
      same = p.values[s] && p.values[s]->size() == maps.size(s);
    if (!same)
      throw std::invalid_argument("write_map_ply: property " + p.name + " has the wrong shape");
  }
  AtomicFile out(file, true);
  auto& os = out.stream();
  os << "ply\nformat binary_little_endian 1.0\ncomment bathyslam corrected soundings, world frame "
        "(local east, north, up) [m]\nelement vertex "
     << n << "\nproperty double x\nproperty double y\nproperty double z\nproperty int submap\n";
  for (const PlyFloatProperty& p : extra) os << "property float " << p.name << "\n";
  os << "end_header\n";
  const std::size_t stride = 28 + 4 * extra.size();
  std::vector<char> buf;
  for (std::size_t s = 0; s < maps.submaps(); ++s) {
    buf.resize(maps.size(s) * stride);
    char* w = buf.data();
    const std::int32_t id = static_cast<std::int32_t>(s);
    for (std::size_t i = 0; i < maps.size(s); ++i) {
      const Eigen::Vector3d p = maps.at(s, i);
      std::memcpy(w, p.data(), 24);
      std::memcpy(w + 24, &id, 4);
      for (std::size_t e = 0; e < extra.size(); ++e)
        std::memcpy(w + 28 + 4 * e, &(*extra[e].values[s])[i], 4);
      w += stride;
    }
    os.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  }
  out.commit();
}

DemHeader read_dem_header(const std::filesystem::path& file) {
  register_gdal_drivers();
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen(file.c_str(), GA_ReadOnly));
  if (!ds) throw InputError::in_file(file.string(), "not a raster GDAL can read");
  DemHeader h;
  h.width = ds->GetRasterXSize();
  h.height = ds->GetRasterYSize();
  double gt[6] = {0, 1, 0, 0, 0, -1};
  ds->GetGeoTransform(gt);
  h.x_min = gt[0], h.y_max = gt[3], h.cell_size = gt[1];
  if (const OGRSpatialReference* srs = ds->GetSpatialRef()) {
    const char* code = srs->GetAuthorityCode(nullptr);
    if (code) h.epsg = std::atoi(code);
  }
  GDALClose(ds);
  return h;
}

DemInfo write_dem_geotiff(const std::filesystem::path& file,
                          const std::vector<std::vector<Eigen::Vector3d>>& maps, double cell,
                          const GeoReference& geo) {
  return write_dem_geotiff(file, PlacedPoints(maps), cell, geo);
}

DemInfo write_dem_geotiff(const std::filesystem::path& file, const PlacedPoints& maps, double cell,
                          const GeoReference& geo) {
  DemInfo info;
  info.cell_size = cell;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (std::size_t s = 0; s < maps.submaps(); ++s)
    for (std::size_t i = 0; i < maps.size(s); ++i) {
      const Eigen::Vector3d p = maps.at(s, i);
      xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
      ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
    }
  if (xmin > xmax) throw InputError::in_file(file.string(), "no soundings to grid");
  if (!(cell > 0) || !std::isfinite(xmin) || !std::isfinite(xmax) || !std::isfinite(ymin) ||
      !std::isfinite(ymax))
    throw InputError::in_file(file.string(), "soundings or cell size are not finite");
  info.x_min = std::floor(xmin / cell) * cell;
  info.y_max = std::ceil(ymax / cell) * cell;
  // Size checked in floating point before any cast or allocation.
  const double w = std::floor((xmax - info.x_min) / cell) + 1;
  const double h = std::floor((info.y_max - ymin) / cell) + 1;
  if (!(w * h <= kMaxDemCells))
    throw InputError::in_file(
        file.string(), "DEM of " + fixed(w, 0) + " x " + fixed(h, 0) + " cells at " +
                           fixed(cell, 3) + " m exceeds the limit of " + fixed(kMaxDemCells, 0) +
                           " cells: the soundings span " + fixed(xmax - xmin, 1) + " x " +
                           fixed(ymax - ymin, 1) +
                           " m (raise output.dem_cell_size, or remove outlying soundings)");
  info.width = static_cast<int>(w);
  info.height = static_cast<int>(h);
  const std::size_t N = static_cast<std::size_t>(info.width) * info.height;
  std::vector<double> sum(N, 0);
  std::vector<int> cnt(N, 0);
  for (std::size_t s = 0; s < maps.submaps(); ++s)
    for (std::size_t i = 0; i < maps.size(s); ++i) {
      const Eigen::Vector3d p = maps.at(s, i);
      const int c = std::min(info.width - 1, static_cast<int>((p.x() - info.x_min) / cell));
      const int r = std::min(info.height - 1, static_cast<int>((info.y_max - p.y()) / cell));
      const std::size_t k = static_cast<std::size_t>(r) * info.width + c;
      sum[k] += -p.z();
      ++cnt[k];
    }
  GridRaster grid;
  grid.width = info.width, grid.height = info.height, grid.cell_size = cell;
  grid.x_min = info.x_min, grid.y_max = info.y_max;
  grid.values.assign(N, grid.nodata);
  for (std::size_t k = 0; k < N; ++k)
    if (cnt[k] > 0) grid.values[k] = static_cast<float>(sum[k] / cnt[k]), ++info.filled_cells;

  write_raster_geotiff(file, grid, geo, "depth [m, positive down]");
  return info;
}

}  // namespace slam
