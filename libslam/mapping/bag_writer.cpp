#include "mapping/bag_writer.hpp"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace slam {

void write_bag(const std::filesystem::path& file, const GridRaster& depth,
               const GridRaster& uncertainty, const GeoReference& geo, const std::string& abstract,
               int vertical_epsg) {
  if (!geo.valid)
    throw InputError::in_file(file.string(),
                              "BAG needs a coordinate reference system: the survey "
                              "has no georeference");
  if (depth.width != uncertainty.width || depth.height != uncertainty.height || depth.width <= 0 ||
      depth.height <= 0)
    throw InputError::in_file(file.string(), "elevation and uncertainty grids differ in size");
  register_gdal_drivers();
  GDALDriver* mem = GetGDALDriverManager()->GetDriverByName("MEM");
  GDALDriver* bag = GetGDALDriverManager()->GetDriverByName("BAG");
  if (!mem || !bag) throw InputError::in_file(file.string(), "GDAL has no BAG driver");
  GDALDataset* src = mem->Create("", depth.width, depth.height, 2, GDT_Float32, nullptr);
  if (!src) throw InputError::in_file(file.string(), "cannot create the BAG in memory");
  double gt[6] = {depth.x_min + geo.origin_easting,
                  depth.cell_size,
                  0,
                  depth.y_max + geo.origin_northing,
                  0,
                  -depth.cell_size};
  src->SetGeoTransform(gt);
  OGRSpatialReference srs;
  srs.importFromEPSG(geo.epsg());
  src->SetSpatialRef(&srs);
  std::vector<float> elevation(depth.values.size()), unc(depth.values.size());
  for (std::size_t k = 0; k < depth.values.size(); ++k) {
    const bool empty =
        depth.values[k] == depth.nodata || uncertainty.values[k] == uncertainty.nodata;
    elevation[k] = empty ? kBagNoData : -depth.values[k];
    unc[k] = empty ? kBagNoData : uncertainty.values[k];
  }
  CPLErr err = CE_None;
  float* data[2] = {elevation.data(), unc.data()};
  for (int b = 0; b < 2 && err == CE_None; ++b) {
    GDALRasterBand* band = src->GetRasterBand(b + 1);
    band->SetNoDataValue(kBagNoData);
    err = band->RasterIO(GF_Write, 0, 0, depth.width, depth.height, data[b], depth.width,
                         depth.height, GDT_Float32, 0, 0);
  }
  // The BAG driver refuses names that do not end in .bag.
  std::filesystem::path tmp = temp_sibling(file);
  tmp += ".bag";
  char** opts = nullptr;
  opts = CSLSetNameValue(opts, "VAR_ABSTRACT", abstract.c_str());
  opts = CSLSetNameValue(opts, "COMPRESS", "DEFLATE");
  if (vertical_epsg > 0) {
    OGRSpatialReference vertical;
    char* wkt = nullptr;
    if (vertical.importFromEPSG(vertical_epsg) != OGRERR_NONE || !vertical.IsVertical() ||
        vertical.exportToWkt(&wkt) != OGRERR_NONE) {
      CPLFree(wkt);
      CSLDestroy(opts);
      GDALClose(src);
      throw InputError::in_file(file.string(), "EPSG:" + std::to_string(vertical_epsg) +
                                                   " is not a vertical coordinate system");
    }
    opts = CSLSetNameValue(opts, "VAR_VERT_WKT", wkt);
    CPLFree(wkt);
  }
  CPLErrorReset();
  GDALDataset* out =
      err == CE_None ? bag->CreateCopy(tmp.c_str(), src, FALSE, opts, nullptr, nullptr) : nullptr;
  CSLDestroy(opts);
  GDALClose(src);
  const bool failed = !out || CPLGetLastErrorType() == CE_Failure;
  const std::string why = CPLGetLastErrorMsg();
  if (out) GDALClose(out);
  if (failed || CPLGetLastErrorType() == CE_Failure) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw InputError::in_file(file.string(), "BAG write failed" + (why.empty() ? "" : ": " + why));
  }
  commit_rename(tmp, file);
}

}  // namespace slam
