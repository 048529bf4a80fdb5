#include "report/map_images.hpp"

#include <cpl_string.h>
#include <cpl_vsi.h>
#include <gdal_alg.h>
#include <gdal_priv.h>
#include <gdal_utils.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <sstream>

#include "core/error.hpp"
#include "mapping/raster_geotiff.hpp"

namespace slam {
namespace fs = std::filesystem;
namespace {

constexpr float kNoData = -9999.0f;

struct DatasetCloser {
  void operator()(GDALDataset* d) const {
    if (d) GDALClose(d);
  }
};
using Dataset = std::unique_ptr<GDALDataset, DatasetCloser>;

// GDAL's messages are collected, not printed; the last one explains a failure.
struct QuietGdal {
  QuietGdal() {
    CPLPushErrorHandler(CPLQuietErrorHandler);
    CPLErrorReset();
  }
  ~QuietGdal() { CPLPopErrorHandler(); }
};

[[noreturn]] void gdal_fail(const fs::path& file, const std::string& what) {
  const std::string msg = CPLGetLastErrorMsg();
  throw InputError::in_file(file.string(), what + (msg.empty() ? "" : ": " + msg));
}

Dataset open(const fs::path& file) {
  register_gdal_drivers();
  Dataset ds(static_cast<GDALDataset*>(GDALOpen(file.c_str(), GA_ReadOnly)));
  if (!ds) gdal_fail(file, "not a raster GDAL can read");
  return ds;
}

// argv-style option list for the GDAL utilities.
struct Args {
  CPLStringList list;
  Args(std::initializer_list<std::string> a) {
    for (const auto& s : a) list.AddString(s.c_str());
  }
  void add(const std::string& s) { list.AddString(s.c_str()); }
  char** get() { return list.List(); }
};

std::string str(double v) {
  std::ostringstream o;
  o.precision(12);
  o << v;
  return o.str();
}

// The raster resampled onto `view`, outside nodata: the average of the cells in a pixel,
// or bilinear where a pixel is smaller than a cell (the zoomed detail).
Dataset warp(const fs::path& file, const MapView& v) {
  Dataset src = open(file);
  double gt[6] = {0, 1, 0, 0, 0, -1};
  src->GetGeoTransform(gt);
  const char* resampling = v.pixel < 0.99 * std::abs(gt[1]) ? "bilinear" : "average";
  Args a{"-of",
         "MEM",
         "-ot",
         "Float32",
         "-r",
         resampling,
         "-dstnodata",
         str(kNoData),
         "-te",
         str(v.x_min),
         str(v.y_max - v.height * v.pixel),
         str(v.x_min + v.width * v.pixel),
         str(v.y_max),
         "-ts",
         std::to_string(v.width),
         std::to_string(v.height)};
  GDALWarpAppOptions* o = GDALWarpAppOptionsNew(a.get(), nullptr);
  GDALDatasetH h = src.get();
  int usage = 0;
  Dataset out(GDALDataset::FromHandle(GDALWarp("", nullptr, 1, &h, o, &usage)));
  GDALWarpAppOptionsFree(o);
  if (!out) gdal_fail(file, "cannot resample onto the report's map view");
  return out;
}

// For each pixel, whether valid data lies within `d` pixels on both sides along a row or
// along a column: a hole between pings, not the open edge of the survey.
std::vector<char> enclosed(const std::vector<float>& z, int w, int h, int d) {
  std::vector<char> in(z.size(), 0);
  auto scan = [&](int n, int lines, auto at) {  // one direction: rows or columns
    std::vector<int> before(n), after(n);
    for (int l = 0; l < lines; ++l) {
      int last = -1000000;
      for (int i = 0; i < n; ++i) before[i] = (z[at(l, i)] != kNoData ? last = i : last);
      last = 1000000;
      for (int i = n - 1; i >= 0; --i) after[i] = (z[at(l, i)] != kNoData ? last = i : last);
      for (int i = 0; i < n; ++i)
        if (i - before[i] <= d && after[i] - i <= d) in[at(l, i)] = 1;
    }
  };
  scan(w, h, [w](int row, int col) { return static_cast<std::size_t>(row) * w + col; });
  scan(h, w, [w](int col, int row) { return static_cast<std::size_t>(row) * w + col; });
  return in;
}

// Holes up to `pixels` wide interpolated from their edges by gdal_fillnodata (display
// only); the survey's outer edge is left as it is.
void fill_holes(GDALDataset* ds, const fs::path& file, double pixels) {
  if (pixels <= 0) return;
  GDALRasterBand* band = ds->GetRasterBand(1);
  const int w = ds->GetRasterXSize(), h = ds->GetRasterYSize();
  std::vector<float> before(static_cast<std::size_t>(w) * h), after(before.size());
  if (band->RasterIO(GF_Read, 0, 0, w, h, before.data(), w, h, GDT_Float32, 0, 0) != CE_None ||
      GDALFillNodata(band, nullptr, pixels, 0, 0, nullptr, nullptr, nullptr) != CE_None ||
      band->RasterIO(GF_Read, 0, 0, w, h, after.data(), w, h, GDT_Float32, 0, 0) != CE_None)
    gdal_fail(file, "cannot fill the picture's holes");
  const std::vector<char> hole = enclosed(before, w, h, static_cast<int>(std::floor(pixels)));
  for (std::size_t i = 0; i < after.size(); ++i)
    if (before[i] == kNoData && !hole[i]) after[i] = kNoData;
  if (band->RasterIO(GF_Write, 0, 0, w, h, after.data(), w, h, GDT_Float32, 0, 0) != CE_None)
    gdal_fail(file, "cannot fill the picture's holes");
}

// A unique /vsimem/ name (in-memory file).
std::string mem_name(const char* stem) {
  static std::atomic<int> counter{0};
  return std::string("/vsimem/bathyslam_report_") + stem + "_" + std::to_string(counter++);
}

// The colour file of gdaldem color-relief: `ramp` over [lo, hi] (values mapped by `sign`).
std::string write_colour_file(const std::vector<ColourStop>& ramp, double lo, double hi,
                              double sign) {
  std::ostringstream o;
  for (const ColourStop& s : ramp)
    o << str(sign * (lo + s.t * (hi - lo))) << " " << s.r << " " << s.g << " " << s.b << " 255\n";
  o << "nv 0 0 0 0\n";
  const std::string name = mem_name("colours") + ".txt";
  const std::string text = o.str();
  VSILFILE* f = VSIFOpenL(name.c_str(), "wb");
  VSIFWriteL(text.data(), 1, text.size(), f);
  VSIFCloseL(f);
  return name;
}

Dataset dem_processing(GDALDataset* src, const fs::path& file, const char* what, Args a,
                       const std::string& colours = "") {
  GDALDEMProcessingOptions* o = GDALDEMProcessingOptionsNew(a.get(), nullptr);
  int usage = 0;
  Dataset out(GDALDataset::FromHandle(
      GDALDEMProcessing("", src, what, colours.empty() ? nullptr : colours.c_str(), o, &usage)));
  GDALDEMProcessingOptionsFree(o);
  if (!colours.empty()) VSIUnlink(colours.c_str());
  if (!out) gdal_fail(file, std::string("gdaldem ") + what + " failed");
  return out;
}

Dataset colour_relief(GDALDataset* src, const fs::path& file, const std::vector<ColourStop>& ramp,
                      double lo, double hi, double sign) {
  return dem_processing(src, file, "color-relief", Args{"-of", "MEM", "-alpha"},
                        write_colour_file(ramp, lo, hi, sign));
}

std::vector<unsigned char> read_bytes(GDALDataset* ds, int band, int w, int h) {
  std::vector<unsigned char> b(static_cast<std::size_t>(w) * h);
  if (ds->GetRasterBand(band)->RasterIO(GF_Read, 0, 0, w, h, b.data(), w, h, GDT_Byte, 0, 0) !=
      CE_None)
    throw InputError("GDAL: cannot read a rendered band");
  return b;
}

// PNG bytes of a 4-band (RGBA) Byte dataset, via GDAL's PNG driver on an in-memory file.
std::string to_png(GDALDataset* rgba, const fs::path& file) {
  GDALDriver* png = GetGDALDriverManager()->GetDriverByName("PNG");
  if (!png) throw InputError("GDAL has no PNG driver");
  const std::string name = mem_name("map") + ".png";
  Dataset out(png->CreateCopy(name.c_str(), rgba, FALSE, nullptr, nullptr, nullptr));
  if (!out) gdal_fail(file, "PNG encoding failed");
  out.reset();  // flushes the file
  vsi_l_offset len = 0;
  GByte* data = VSIGetMemFileBuffer(name.c_str(), &len, TRUE);
  std::string bytes(reinterpret_cast<const char*>(data), static_cast<std::size_t>(len));
  CPLFree(data);
  return bytes;
}

}  // namespace

MapView union_view(const std::vector<fs::path>& rasters, int max_pixels) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, cell = 1e300;
  for (const fs::path& f : rasters) {
    QuietGdal quiet;
    const Dataset ds = open(f);
    double gt[6];
    if (ds->GetGeoTransform(gt) != CE_None) gdal_fail(f, "raster has no geotransform");
    x0 = std::min(x0, gt[0]), y1 = std::max(y1, gt[3]);
    x1 = std::max(x1, gt[0] + gt[1] * ds->GetRasterXSize());
    y0 = std::min(y0, gt[3] + gt[5] * ds->GetRasterYSize());
    cell = std::min(cell, std::abs(gt[1]));
  }
  MapView v;
  if (rasters.empty()) return v;
  v.pixel = std::max(cell, std::max(x1 - x0, y1 - y0) / std::max(1, max_pixels));
  v.x_min = x0, v.y_max = y1;
  v.width = std::max(1, static_cast<int>(std::ceil((x1 - x0) / v.pixel - 1e-9)));
  v.height = std::max(1, static_cast<int>(std::ceil((y1 - y0) / v.pixel - 1e-9)));
  return v;
}

std::vector<double> raster_quantiles(const fs::path& file, const std::vector<double>& q,
                                     const MapView* view) {
  QuietGdal quiet;
  const Dataset ds = view ? warp(file, *view) : open(file);
  const int w = ds->GetRasterXSize(), h = ds->GetRasterYSize();
  GDALRasterBand* band = ds->GetRasterBand(1);
  int has_nodata = 0;
  const double nodata = band->GetNoDataValue(&has_nodata);
  std::vector<float> v(static_cast<std::size_t>(w) * h);
  if (band->RasterIO(GF_Read, 0, 0, w, h, v.data(), w, h, GDT_Float32, 0, 0) != CE_None)
    gdal_fail(file, "cannot read");
  v.erase(std::remove_if(v.begin(), v.end(),
                         [&](float x) { return !std::isfinite(x) || (has_nodata && x == nodata); }),
          v.end());
  std::vector<double> out;
  if (v.empty()) return out;
  for (double p : q) {
    const std::size_t k =
        std::min(v.size() - 1, static_cast<std::size_t>(std::clamp(p, 0.0, 1.0) * (v.size() - 1)));
    std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
    out.push_back(v[k]);
  }
  return out;
}

MapView most_improved_window(const fs::path& a, const fs::path& b, const MapView& view, double side,
                             int pixels, double threshold) {
  QuietGdal quiet;
  const int w = view.width, h = view.height;
  std::vector<float> za(static_cast<std::size_t>(w) * h), zb(za.size());
  const Dataset da = warp(a, view), db = warp(b, view);
  if (da->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, za.data(), w, h, GDT_Float32, 0, 0) !=
      CE_None)
    gdal_fail(a, "cannot read");
  if (db->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, w, h, zb.data(), w, h, GDT_Float32, 0, 0) !=
      CE_None)
    gdal_fail(b, "cannot read");
  // Summed-area tables of the pixels where a - b > threshold and of those where both have data.
  std::vector<double> sum(static_cast<std::size_t>(w + 1) * (h + 1), 0.0), cnt(sum.size(), 0.0);
  auto at = [w](int r, int c) { return static_cast<std::size_t>(r) * (w + 1) + c; };
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) {
      const std::size_t k = static_cast<std::size_t>(r) * w + c;
      const bool both = za[k] != kNoData && zb[k] != kNoData;
      sum[at(r + 1, c + 1)] = (both && za[k] - zb[k] > threshold ? 1.0 : 0.0) + sum[at(r, c + 1)] +
                              sum[at(r + 1, c)] - sum[at(r, c)];
      cnt[at(r + 1, c + 1)] =
          (both ? 1.0 : 0.0) + cnt[at(r, c + 1)] + cnt[at(r + 1, c)] - cnt[at(r, c)];
    }
  const int n = std::max(1, std::min({w, h, static_cast<int>(std::lround(side / view.pixel))}));
  const int step = std::max(1, n / 8);
  double best = -1;
  int br = 0, bc = 0;
  for (int r = 0; r + n <= h; r += step)
    for (int c = 0; c + n <= w; c += step) {
      const double area =
          cnt[at(r + n, c + n)] - cnt[at(r, c + n)] - cnt[at(r + n, c)] + cnt[at(r, c)];
      if (area < 0.5 * n * n) continue;  // at least half covered by both maps
      const double above =
          sum[at(r + n, c + n)] - sum[at(r, c + n)] - sum[at(r + n, c)] + sum[at(r, c)];
      if (above > best) best = above, br = r, bc = c;
    }
  MapView out;
  if (best <= 0) return out;  // no square qualifies: width 0
  out.width = out.height = pixels;
  out.pixel = n * view.pixel / pixels;
  out.x_min = view.x_min + bc * view.pixel;
  out.y_max = view.y_max - br * view.pixel;
  return out;
}

std::string hillshaded_depth_png(const fs::path& dem, const MapView& view, double lo, double hi,
                                 double z_factor, double fill_pixels) {
  QuietGdal quiet;
  Dataset elev = warp(dem, view);
  fill_holes(elev.get(), dem, fill_pixels);
  const int w = view.width, h = view.height;
  // Depth (positive down) to elevation, so the hillshade lights pockmarks as hollows.
  GDALRasterBand* band = elev->GetRasterBand(1);
  std::vector<float> z(static_cast<std::size_t>(w) * h);
  if (band->RasterIO(GF_Read, 0, 0, w, h, z.data(), w, h, GDT_Float32, 0, 0) != CE_None)
    gdal_fail(dem, "cannot read");
  for (float& x : z)
    if (x != kNoData) x = -x;
  if (band->RasterIO(GF_Write, 0, 0, w, h, z.data(), w, h, GDT_Float32, 0, 0) != CE_None)
    gdal_fail(dem, "cannot write");
  Dataset shade = dem_processing(elev.get(), dem, "hillshade",
                                 Args{"-of", "MEM", "-z", str(z_factor), "-compute_edges"});
  Dataset colour = colour_relief(elev.get(), dem, depth_ramp(), lo, hi, -1.0);
  // Colour times light: the usual shaded relief (the light keeps a floor so deep shadows
  // still show their colour).
  const std::vector<unsigned char> s = read_bytes(shade.get(), 1, w, h);
  for (int b = 1; b <= 3; ++b) {
    std::vector<unsigned char> c = read_bytes(colour.get(), b, w, h);
    for (std::size_t i = 0; i < c.size(); ++i)
      c[i] = static_cast<unsigned char>(std::lround(c[i] * (0.35 + 0.65 * s[i] / 255.0)));
    if (colour->GetRasterBand(b)->RasterIO(GF_Write, 0, 0, w, h, c.data(), w, h, GDT_Byte, 0, 0) !=
        CE_None)
      gdal_fail(dem, "cannot write");
  }
  return to_png(colour.get(), dem);
}

std::string colour_relief_png(const fs::path& raster, const MapView& view, double lo, double hi,
                              const std::vector<ColourStop>& ramp, double fill_pixels) {
  QuietGdal quiet;
  Dataset values = warp(raster, view);
  fill_holes(values.get(), raster, fill_pixels);
  Dataset colour = colour_relief(values.get(), raster, ramp, lo, hi, 1.0);
  return to_png(colour.get(), raster);
}

std::string png_data_uri(const std::string& png) {
  char* b64 =
      CPLBase64Encode(static_cast<int>(png.size()), reinterpret_cast<const GByte*>(png.data()));
  std::string uri = std::string("data:image/png;base64,") + b64;
  CPLFree(b64);
  return uri;
}

}  // namespace slam
