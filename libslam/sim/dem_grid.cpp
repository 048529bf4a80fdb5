#include "sim/dem_grid.hpp"

#include <gdal_priv.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/error.hpp"

namespace slam {
namespace {

// Fills the cells where valid == 0 from a pyramid of 2x2 means of valid cells: a hole takes
// the mean of the valid cells of the smallest enclosing block that has any. O(cells).
void fill_holes(std::vector<float>& z, std::vector<char> valid, int nx, int ny) {
  if (nx <= 1 && ny <= 1) return;
  const int mx = (nx + 1) / 2, my = (ny + 1) / 2;
  std::vector<float> zc(static_cast<std::size_t>(mx) * my, 0.0f);
  std::vector<char> vc(zc.size(), 0);
  for (int j = 0; j < my; ++j)
    for (int i = 0; i < mx; ++i) {
      double s = 0;
      int n = 0;
      for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a) {
          const int x = 2 * i + a, y = 2 * j + b;
          if (x >= nx || y >= ny) continue;
          const std::size_t k = static_cast<std::size_t>(y) * nx + x;
          if (valid[k]) s += z[k], ++n;
        }
      const std::size_t c = static_cast<std::size_t>(j) * mx + i;
      if (n > 0) zc[c] = static_cast<float>(s / n), vc[c] = 1;
    }
  bool any_hole = false;
  for (char v : vc) any_hole |= !v;
  if (any_hole) fill_holes(zc, vc, mx, my);
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * nx + x;
      if (!valid[k]) z[k] = zc[static_cast<std::size_t>(y / 2) * mx + x / 2];
    }
}

}  // namespace

std::shared_ptr<const DemGrid> DemGrid::read(const std::filesystem::path& file) {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
  const std::string name = file.string();
  if (!std::filesystem::is_regular_file(file))
    throw InputError(name + ": no such seabed grid file");
  std::unique_ptr<GDALDataset> ds(static_cast<GDALDataset*>(GDALOpen(name.c_str(), GA_ReadOnly)));
  if (!ds || ds->GetRasterCount() < 1) throw InputError(name + ": GDAL cannot read it as a raster");
  const OGRSpatialReference* srs = ds->GetSpatialRef();
  if (srs && srs->IsGeographic())
    throw InputError(name +
                     ": the grid is in geographic coordinates; a projected CRS (metres) is needed");
  double gt[6];
  if (ds->GetGeoTransform(gt) != CE_None || gt[2] != 0 || gt[4] != 0 || gt[1] == 0 || gt[5] == 0)
    throw InputError(name + ": no north-up geotransform");
  auto g = std::make_shared<DemGrid>();
  g->file = name;
  g->nx_ = ds->GetRasterXSize();
  g->ny_ = ds->GetRasterYSize();
  GDALRasterBand* band = ds->GetRasterBand(1);
  g->z_.assign(static_cast<std::size_t>(g->nx_) * g->ny_, 0.0f);
  if (band->RasterIO(GF_Read, 0, 0, g->nx_, g->ny_, g->z_.data(), g->nx_, g->ny_, GDT_Float32, 0,
                     0) != CE_None)
    throw InputError(name + ": cannot read band 1");
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  std::vector<char> valid(g->z_.size(), 0);
  std::size_t n_valid = 0, n_positive = 0;
  double sx = 0, sy = 0;
  for (int y = 0; y < g->ny_; ++y)
    for (int x = 0; x < g->nx_; ++x) {
      const std::size_t k = static_cast<std::size_t>(y) * g->nx_ + x;
      const float v = g->z_[k];
      if (!std::isfinite(v) ||
          (has_nodata && std::abs(v - nodata) <= 1e-6 * std::max(1.0, std::abs(nodata))) ||
          std::abs(v) > 12000)
        continue;
      valid[k] = 1, ++n_valid, n_positive += v > 0;
      sx += x, sy += y;
    }
  if (n_valid == 0) throw InputError(name + ": the grid has no valid cell");
  const bool depths = 2 * n_positive > n_valid;
  double sum = 0, zmin = 1e300, zmax = -1e300;
  for (std::size_t k = 0; k < g->z_.size(); ++k) {
    if (!valid[k]) continue;
    if (depths) g->z_[k] = -g->z_[k];
    sum += g->z_[k], zmin = std::min<double>(zmin, g->z_[k]),
                     zmax = std::max<double>(zmax, g->z_[k]);
  }
  g->valid_fraction = static_cast<double>(n_valid) / static_cast<double>(g->z_.size());
  g->mean_height = sum / static_cast<double>(n_valid);
  g->min_height = zmin, g->max_height = zmax;
  fill_holes(g->z_, valid, g->nx_, g->ny_);
  // Local frame: origin at the centroid of the valid cells.
  g->dx_ = gt[1], g->dy_ = gt[5];
  const double cx = sx / static_cast<double>(n_valid), cy = sy / static_cast<double>(n_valid);
  g->x0_ = -cx * g->dx_, g->y0_ = -cy * g->dy_;
  g->cell_size = std::max(std::abs(gt[1]), std::abs(gt[5]));
  double bx0 = 1e300, bx1 = -1e300, by0 = 1e300, by1 = -1e300;
  for (int y = 0; y < g->ny_; ++y)
    for (int x = 0; x < g->nx_; ++x) {
      if (!valid[static_cast<std::size_t>(y) * g->nx_ + x]) continue;
      const double lx = g->x0_ + x * g->dx_, ly = g->y0_ + y * g->dy_;
      bx0 = std::min(bx0, lx), bx1 = std::max(bx1, lx), by0 = std::min(by0, ly),
      by1 = std::max(by1, ly);
    }
  g->valid_x0 = bx0, g->valid_x1 = bx1, g->valid_y0 = by0, g->valid_y1 = by1;
  return g;
}

double DemGrid::height(double x, double y) const {
  const double u = std::clamp((x - x0_) / dx_, 0.0, static_cast<double>(nx_ - 1));
  const double v = std::clamp((y - y0_) / dy_, 0.0, static_cast<double>(ny_ - 1));
  const int i = std::min(static_cast<int>(u), std::max(0, nx_ - 2));
  const int j = std::min(static_cast<int>(v), std::max(0, ny_ - 2));
  const double a = nx_ > 1 ? u - i : 0, b = ny_ > 1 ? v - j : 0;
  auto at = [&](int ii, int jj) {
    return static_cast<double>(
        z_[static_cast<std::size_t>(std::min(jj, ny_ - 1)) * nx_ + std::min(ii, nx_ - 1)]);
  };
  return (1 - a) * (1 - b) * at(i, j) + a * (1 - b) * at(i + 1, j) + (1 - a) * b * at(i, j + 1) +
         a * b * at(i + 1, j + 1);
}

}  // namespace slam
