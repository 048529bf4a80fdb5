#include "mapping/raster_geotiff.hpp"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <mutex>
#include <stdexcept>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace slam {

void register_gdal_drivers() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

void write_raster_geotiff(const std::filesystem::path& file, const GridRaster& grid,
                          const GeoReference& geo, const std::string& description) {
  write_raster_bands_geotiff(file, {&grid}, geo, {description});
}

void write_raster_bands_geotiff(const std::filesystem::path& file,
                                const std::vector<const GridRaster*>& bands,
                                const GeoReference& geo,
                                const std::vector<std::string>& descriptions) {
  if (bands.empty() || descriptions.size() != bands.size())
    throw std::invalid_argument("write_raster_bands_geotiff: one description per band");
  const GridRaster& grid = *bands.front();
  for (const GridRaster* b : bands)
    if (b->width != grid.width || b->height != grid.height)
      throw std::invalid_argument("write_raster_bands_geotiff: bands of different sizes");
  register_gdal_drivers();
  GDALDriver* drv = GetGDALDriverManager()->GetDriverByName("GTiff");
  if (!drv) throw InputError("GDAL has no GTiff driver");
  const std::filesystem::path tmp = temp_sibling(file);
  char** opts = nullptr;
  opts = CSLSetNameValue(opts, "COMPRESS", "DEFLATE");
  GDALDataset* ds = drv->Create(tmp.c_str(), grid.width, grid.height,
                                static_cast<int>(bands.size()), GDT_Float32, opts);
  CSLDestroy(opts);
  if (!ds) throw InputError::in_file(file.string(), "cannot create GeoTIFF");
  // Geotransform in projected coordinates when georeferenced, else local metres.
  const double ox = grid.x_min + (geo.valid ? geo.origin_easting : 0.0);
  const double oy = grid.y_max + (geo.valid ? geo.origin_northing : 0.0);
  double gt[6] = {ox, grid.cell_size, 0, oy, 0, -grid.cell_size};
  ds->SetGeoTransform(gt);
  if (geo.valid) {
    OGRSpatialReference srs;
    srs.importFromEPSG(geo.epsg());
    ds->SetSpatialRef(&srs);
  }
  CPLErr err = CE_None;
  for (std::size_t k = 0; k < bands.size() && err == CE_None; ++k) {
    GDALRasterBand* band = ds->GetRasterBand(static_cast<int>(k) + 1);
    band->SetNoDataValue(bands[k]->nodata);
    band->SetDescription(descriptions[k].c_str());
    err = band->RasterIO(GF_Write, 0, 0, grid.width, grid.height,
                         const_cast<float*>(bands[k]->values.data()), grid.width, grid.height,
                         GDT_Float32, 0, 0);
  }
  CPLErrorReset();
  GDALClose(ds);  // writes the rest (GDAL 3.6 reports a failure only through CPLGetLastErrorType)
  if (err != CE_None || CPLGetLastErrorType() == CE_Failure) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw InputError::in_file(file.string(), "GeoTIFF write failed");
  }
  commit_rename(tmp, file);
}

GridRaster consistency_raster(const ConsistencyResult& c) {
  GridRaster g;
  if (c.per_cell.empty() || !(c.cell_size > 0)) return g;
  std::int32_t x0 = c.per_cell[0].ix, x1 = x0, y0 = c.per_cell[0].iy, y1 = y0;
  for (const ConsistencyCell& e : c.per_cell) {
    x0 = std::min(x0, e.ix), x1 = std::max(x1, e.ix);
    y0 = std::min(y0, e.iy), y1 = std::max(y1, e.iy);
  }
  g.cell_size = c.cell_size;
  g.width = x1 - x0 + 1;
  g.height = y1 - y0 + 1;
  g.x_min = x0 * c.cell_size;
  g.y_max = (y1 + 1) * c.cell_size;
  g.values.assign(static_cast<std::size_t>(g.width) * g.height, g.nodata);
  for (const ConsistencyCell& e : c.per_cell)
    g.values[static_cast<std::size_t>(y1 - e.iy) * g.width + (e.ix - x0)] = e.error;
  return g;
}

}  // namespace slam
