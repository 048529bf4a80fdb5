// The QC report's parts: the consistency map, the map images (decoded again with GDAL),
// reading a run back (errors name the file and line, nothing written), progress lines.
#include <cpl_vsi.h>
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "eval/consistency.hpp"
#include "mapping/map_writers.hpp"
#include "mapping/raster_geotiff.hpp"
#include "report/html_report.hpp"
#include "report/map_images.hpp"
#include "support/test_util.hpp"

namespace slam {
namespace {

using slam_test::TempDir;
using slam_test::write_file;

// A 20 x 20 m plane at z = -10 sampled every 0.25 m, raised by `dz` where x >= x_from.
std::vector<Eigen::Vector3d> plane(double dz, double x_from) {
  std::vector<Eigen::Vector3d> p;
  for (double x = 0.125; x < 20; x += 0.25)
    for (double y = 0.125; y < 20; y += 0.25) p.emplace_back(x, y, x >= x_from ? -10 + dz : -10);
  return p;
}

TEST(ConsistencyMap, CellsWhereTheSubmapsDisagreeCarryTheirOffset) {
  // Submap 1 lies 0.3 m above submap 0 where x >= 10, on top of it elsewhere.
  ConsistencyConfig c;
  c.cell_size = 1.0;
  const ConsistencyResult r = consistency_error({plane(0, 0), plane(0.3, 10)}, c);
  ASSERT_EQ(r.per_cell.size(), static_cast<std::size_t>(r.cells));
  ASSERT_EQ(r.cells, 400);
  const GridRaster g = consistency_raster(r);
  ASSERT_EQ(g.width, 20);
  ASSERT_EQ(g.height, 20);
  EXPECT_DOUBLE_EQ(g.x_min, 0);
  EXPECT_DOUBLE_EQ(g.y_max, 20);
  // Row 0 is the north edge; columns x < 9 (away from the step) agree, x >= 11 are 0.3 apart.
  for (int row = 0; row < 20; ++row) {
    EXPECT_NEAR(g.values[row * 20 + 3], 0.0, 1e-6) << row;
    EXPECT_NEAR(g.values[row * 20 + 15], 0.3, 1e-4) << row;
  }
  double ss = 0;
  for (const ConsistencyCell& e : r.per_cell) ss += double(e.error) * e.error;
  EXPECT_NEAR(std::sqrt(ss / r.cells), r.rms, 1e-6);
}

TEST(ConsistencyMap, NoOverlapGivesAnEmptyRaster) {
  const ConsistencyResult r = consistency_error({plane(0, 0)}, ConsistencyConfig{});
  EXPECT_EQ(r.cells, 0);
  EXPECT_EQ(consistency_raster(r).width, 0);
}

struct Rgba {
  int r, g, b, a;
};

// Pixel (col, row) of a PNG, decoded by GDAL from memory.
class Png {
 public:
  explicit Png(const std::string& bytes) {
    register_gdal_drivers();
    VSIFCloseL(VSIFileFromMemBuffer(
        name_, reinterpret_cast<GByte*>(const_cast<char*>(bytes.data())), bytes.size(), FALSE));
    ds_ = static_cast<GDALDataset*>(GDALOpen(name_, GA_ReadOnly));
  }
  ~Png() {
    if (ds_) GDALClose(ds_);
    VSIUnlink(name_);
  }
  bool ok() const { return ds_ != nullptr; }
  int width() const { return ds_->GetRasterXSize(); }
  int height() const { return ds_->GetRasterYSize(); }
  int bands() const { return ds_->GetRasterCount(); }
  Rgba at(int col, int row) const {
    int v[4] = {0, 0, 0, 0};
    for (int b = 0; b < 4; ++b) {
      unsigned char x = 0;
      EXPECT_EQ(
          ds_->GetRasterBand(b + 1)->RasterIO(GF_Read, col, row, 1, 1, &x, 1, 1, GDT_Byte, 0, 0),
          CE_None);
      v[b] = x;
    }
    return {v[0], v[1], v[2], v[3]};
  }

 private:
  const char* name_ = "/vsimem/report_test.png";
  GDALDataset* ds_ = nullptr;
};

TEST(MapImages, DepthMapIsColouredByDepthAndTransparentWithoutData) {
  TempDir d;
  // A ramp from 10 m (west) to 30 m (east) deep over 40 x 20 m, and a second DEM shifted
  // 10 m east: the common view spans both (50 x 20 m).
  std::vector<Eigen::Vector3d> a, b;
  for (double x = 0.5; x < 40; x += 1)
    for (double y = 0.5; y < 20; y += 1) {
      a.emplace_back(x, y, -(10 + 20 * x / 40));
      b.emplace_back(x + 10, y, -(10 + 20 * x / 40));
    }
  write_dem_geotiff(d / "a.tif", {a}, 1.0, GeoReference{});
  write_dem_geotiff(d / "b.tif", {b}, 1.0, GeoReference{});
  const MapView v = union_view({d / "a.tif", d / "b.tif"}, 1000);
  EXPECT_EQ(v.width, 50);
  EXPECT_EQ(v.height, 20);
  EXPECT_DOUBLE_EQ(v.pixel, 1.0);
  const MapView coarse = union_view({d / "a.tif", d / "b.tif"}, 25);
  EXPECT_EQ(coarse.width, 25);
  EXPECT_DOUBLE_EQ(coarse.pixel, 2.0);

  const std::vector<double> q = raster_quantiles(d / "a.tif", {0.0, 1.0});
  ASSERT_EQ(q.size(), 2u);
  EXPECT_NEAR(q[0], 10.25, 1e-4);
  EXPECT_NEAR(q[1], 29.75, 1e-4);

  const std::string bytes = hillshaded_depth_png(d / "a.tif", v, 10, 30, 1.0, 0);
  ASSERT_EQ(bytes.substr(1, 3), "PNG");
  const Png png(bytes);
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), 50);
  EXPECT_EQ(png.height(), 20);
  ASSERT_EQ(png.bands(), 4);
  const Rgba shallow = png.at(1, 10), deep = png.at(38, 10), none = png.at(45, 10);
  EXPECT_EQ(shallow.a, 255);
  EXPECT_EQ(deep.a, 255);
  EXPECT_EQ(none.a, 0);
  // Shallow end of the ramp is yellow (red and green over blue), the deep end violet.
  EXPECT_GT(shallow.r, shallow.b);
  EXPECT_GT(shallow.g, shallow.b);
  EXPECT_GT(deep.b, deep.g);
  EXPECT_GT(deep.r, deep.g);

  // The error ramp: 0 is white, the top dark red.
  GridRaster g;
  g.width = 2, g.height = 1, g.cell_size = 1, g.x_min = 0, g.y_max = 1, g.values = {0.0f, 1.0f};
  write_raster_geotiff(d / "e.tif", g, GeoReference{}, "error");
  const Png err(
      colour_relief_png(d / "e.tif", union_view({d / "e.tif"}, 100), 0, 1, error_ramp(), 0));
  ASSERT_TRUE(err.ok());
  const Rgba lo = err.at(0, 0), hi = err.at(1, 0);
  EXPECT_EQ(lo.r, 255);
  EXPECT_EQ(lo.g, 255);
  EXPECT_EQ(lo.b, 255);
  EXPECT_EQ(hi.r, error_ramp().back().r);
  EXPECT_EQ(hi.g, error_ramp().back().g);
}

TEST(MapImages, UnreadableRasterIsNamed) {
  TempDir d;
  write_file(d / "bad.tif", "not a tiff");
  try {
    union_view({d / "bad.tif"}, 100);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.tif"), std::string::npos) << e.what();
  }
}

// A run directory with everything but tracks.csv, and pairs.csv broken at line 3.
void partial_run(const TempDir& d) {
  write_file(d / "run.json", "{\"survey_name\": \"s\", \"pings\": 3}\n");
  write_file(d / "config.yaml", "num_threads: 1\n");
  write_file(d / "metrics.json",
             "{\"time_s\": {\"total\": 1.0}, \"maps\": {\"dead_reckoning\": {\"consistency_rms\": "
             "0.3}}}\n");
  write_file(d / "submaps.csv",
             "id,first_ping,last_ping,anchor_time,points,x_dr,y_dr,z_dr,roll_dr_deg,pitch_dr_deg,"
             "yaw_dr_deg,x_opt,y_opt,z_opt,roll_opt_deg,pitch_opt_deg,yaw_opt_deg\n"
             "0,1,2,3,100,0,0,0,0,0,0,0,0,0,0,0,0\n");
  write_file(d / "pairs.csv",
             "target,source,overlap,accepted,verdict,iterations,inlier_ratio,rms_distance,time_s,"
             "dx,dy,dz,dyaw_deg,chi2_after,truth_translation_error,truth_rotation_error_deg\n"
             "0,1,0.5,1,accepted,10,0.9,0.1,0.2,0,0,0,0,1.5,-1,-1\n"
             "0,2,0.5,1,accepted,10,0.9,zero,0.2,0,0,0,0,1.5,-1,-1\n");
}

TEST(Report, NotARunDirectoryIsNamedAndNothingIsWritten) {
  TempDir d;
  try {
    render_report(d.path());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run.json: missing"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(d.path()));
}

TEST(Report, MalformedRunFileIsNamedWithItsLine) {
  TempDir d;
  partial_run(d);
  try {
    render_report(d.path());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pairs.csv:3: column 'rms_distance': not a number"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(d / "report.html"));
  for (const auto& f : std::filesystem::directory_iterator(d.path()))
    EXPECT_EQ(f.path().string().find(".tmp-"), std::string::npos) << f.path();
}

// stderr of `body` (fd 2 redirected to a file meanwhile).
template <typename F>
std::string stderr_of(F body) {
  TempDir d;
  std::fflush(stderr);
  const int saved = dup(2);
  FILE* f = std::fopen((d / "err").c_str(), "w");
  dup2(fileno(f), 2);
  body();
  std::fflush(stderr);
  dup2(saved, 2);
  close(saved);
  std::fclose(f);
  return slam_test::read_file(d / "err");
}

TEST(Progress, PlainLinesWhenAskedNothingByDefault) {
  const std::string quiet = stderr_of([] {
    set_progress_style(ProgressStyle::none);
    Progress p("stage", 3, "things");
    p.advance(3);
  });
  EXPECT_EQ(quiet, "");
  const std::string lines = stderr_of([] {
    set_progress_style(ProgressStyle::lines);
    Progress p("stage", 4, "things");
    p.advance(2);  // within 5 s of the start: no periodic line yet
    p.advance(2);
  });
  set_progress_style(ProgressStyle::none);
  EXPECT_EQ(lines.rfind("stage: 4/4 things", 0), 0u) << lines;
  EXPECT_NE(lines.find("(done)\n"), std::string::npos) << lines;
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 1) << lines;
  EXPECT_EQ(lines.find('\r'), std::string::npos) << lines;
}

TEST(Progress, TerminalLineShowsRateAndTimeLeftAndMessagesKeepIt) {
  const std::string out = stderr_of([] {
    set_progress_style(ProgressStyle::terminal);
    Progress p("pairs", 10, "pairs");
    usleep(120000);
    p.advance(5);  // drawn: 5/10 at about 40/s, a fraction of a second left
    progress_message("a message");
  });
  set_progress_style(ProgressStyle::none);
  EXPECT_NE(out.find("\r\033[Kpairs: 5/10 pairs, "), std::string::npos) << out;
  EXPECT_NE(out.find("/s, 0:00 left"), std::string::npos) << out;
  // The message clears the line, prints, and the progress line is drawn again.
  EXPECT_NE(out.find("\r\033[Ka message\npairs: 5/10"), std::string::npos) << out;
  EXPECT_EQ(out.back(), '\n');  // the closing line ends the row
}

}  // namespace
}  // namespace slam
