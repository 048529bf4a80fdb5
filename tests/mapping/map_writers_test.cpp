#include "mapping/map_writers.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include "core/error.hpp"
#include "core/georef.hpp"
#include "io/load_survey.hpp"
#include "support/test_util.hpp"

namespace slam {
namespace {

using slam_test::TempDir;

std::vector<std::vector<Eigen::Vector3d>> two_points() {
  return {{{0.2, 0.2, -10}, {5.7, 3.1, -12}}};
}

TEST(Dem, LocalDemHasNoCrsAndTheGridOfThePoints) {
  TempDir d;
  const DemInfo info = write_dem_geotiff(d / "dem.tif", two_points(), 1.0, GeoReference{});
  const DemHeader h = read_dem_header(d / "dem.tif");
  EXPECT_EQ(h.epsg, 0);
  EXPECT_EQ(h.width, info.width);
  EXPECT_EQ(h.width, 6);
  EXPECT_EQ(h.height, 4);
  EXPECT_DOUBLE_EQ(h.cell_size, 1.0);
  EXPECT_FALSE(std::filesystem::exists(d / ("dem.tif.tmp-" + std::to_string(::getpid()))));
}

TEST(Dem, GeoreferencedDemCarriesTheUtmCrs) {
  TempDir d;
  const GeoReference geo = make_georeference(-32.15, 115.76);  // Fremantle: UTM 50 S
  write_dem_geotiff(d / "dem.tif", two_points(), 0.5, geo);
  const DemHeader h = read_dem_header(d / "dem.tif");
  EXPECT_EQ(h.epsg, 32750);
  EXPECT_NEAR(h.x_min, geo.origin_easting, 1.0);
}

TEST(Dem, RealKongsbergSurveyDemIsInItsUtmZone) {
  const auto file = slam_test::data_dir() / "mbes/kongsberg-all/investigator_em710_fremantle.all";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "sample data missing: " << file;
  const Survey s = load_survey(file);
  ASSERT_TRUE(s.geo.valid);
  std::vector<std::vector<Eigen::Vector3d>> maps(1);
  for (const Ping& p : s.pings) {
    const Eigen::Isometry3d T = vehicle_pose(interpolate_nav(s.nav, p.time));
    for (const Beam& b : p.beams)
      if (b.flag == 0) maps[0].push_back(T * beam_point(b));
  }
  TempDir d;
  write_dem_geotiff(d / "dem.tif", maps, 1.0, s.geo);
  EXPECT_EQ(read_dem_header(d / "dem.tif").epsg, 32750);
}

TEST(Dem, UnreadableFileIsNamed) {
  TempDir d;
  slam_test::write_file(d / "x.tif", "not a tiff");
  try {
    read_dem_header(d / "x.tif");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("x.tif"), std::string::npos);
  }
}

}  // namespace
}  // namespace slam
