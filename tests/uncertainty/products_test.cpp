// End to end on a small simulated survey: the stated uncertainty is calibrated against the
// truth, dead reckoning's grows with distance while SLAM's stays bounded, and the products
// (soundings.csv, PLY properties, dem_uncertainty.tif, dem.bag, metrics.json) are written.
// Also: dem.bag's bands and CRS through GDAL, its bad-input path, the configuration keys.
#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <filesystem>
#include <fstream>

#include "config/config_yaml.hpp"
#include "core/error.hpp"
#include "core/georef.hpp"
#include "mapping/bag_writer.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/run_outputs.hpp"
#include "pipeline/uncertainty_outputs.hpp"
#include "sim/simulator.hpp"

namespace slam {
namespace fs = std::filesystem;
namespace {

struct SmallRun {
  SimulatedSurvey sim;
  PipelineConfig cfg;
  PipelineResult result;
};

// Small pockmarks scene, seed 104 (a development seed; docs/results.md reports 1-5).
const SmallRun& small_run() {
  static const SmallRun run = [] {
    SmallRun r;
    SimulationConfig sc;
    sc.scene = "pockmarks";
    sc.scale = "small";
    sc.seed = 104;
    r.sim = simulate(sc);
    // The simulator has no sound-speed error (as its vessel file would say).
    r.cfg = load_pipeline_config(
        std::string(BATHYSLAM_SOURCE_DIR) + "/configs/pockmarks.yaml",
        {"uncertainty.sound_speed_sigma=0", "uncertainty.surface_sound_speed_sigma=0"});
    const Terrain& terrain = r.sim.terrain;
    r.result = run_pipeline(r.sim.survey, r.cfg, nullptr,
                            [&](double x, double y) { return terrain.height(x, y); });
    return r;
  }();
  return run;
}

TEST(UncertaintyCalibration, TrueErrorsLieWithinTheStatedBounds) {
  const UncertaintyResult& u = small_run().result.uncertainty;
  ASSERT_TRUE(u.computed) << u.message;
  ASSERT_TRUE(u.has_truth);
  const Coverage& s = u.optimized.coverage;
  const Coverage& g = u.optimized.grid_coverage;
  std::cout << "soundings " << s.samples << ": within THU " << s.within_thu << ", TVU "
            << s.within_tvu << "; grid cells " << g.samples << " within U " << g.within_tvu
            << "; DR within THU " << u.dr.coverage.within_thu << ", TVU "
            << u.dr.coverage.within_tvu << "\n";
  EXPECT_GT(s.samples, 100000u);
  // Vertical: calibrated (sonar, pressure depth and the graph's vertical).
  EXPECT_GE(s.within_tvu, 0.93);
  EXPECT_LE(s.within_tvu, 0.97);
  // Grid: at least 93 %, conservative by a little (docs/results.md: 97-99 %).
  EXPECT_GE(g.within_tvu, 0.93);
  EXPECT_LE(g.within_tvu, 0.995);
  // Horizontal: at least 93 %; the graph's factor floors make it conservative (docs/results.md).
  EXPECT_GE(s.within_thu, 0.93);
  EXPECT_GE(u.dr.coverage.within_thu, 0.93);
}

TEST(UncertaintyCalibration, DeadReckoningThuGrowsWithDistanceSlamStaysBounded) {
  const UncertaintyResult& u = small_run().result.uncertainty;
  ASSERT_GE(u.per_submap.size(), 10u);
  const SubmapUncertainty& first = u.per_submap[1];
  const SubmapUncertainty& last = u.per_submap.back();
  EXPECT_GT(last.track_from_start, 3 * first.track_from_start);
  EXPECT_GT(last.thu_dr, 3 * first.thu_dr);  // dead reckoning: grows along the track
  double opt_max = 0;
  for (const SubmapUncertainty& s : u.per_submap) opt_max = std::max(opt_max, s.thu_opt);
  EXPECT_LT(opt_max, 0.25 * last.thu_dr);  // SLAM: bounded by the loop closures
  EXPECT_LT(u.optimized.coverage.median_thu, 0.3 * u.dr.coverage.median_thu);
}

// Band count, CRS (EPSG) and one value of a raster, through GDAL.
struct RasterFacts {
  int bands = 0, epsg = 0;
  std::string driver;
};
RasterFacts open_raster(const fs::path& file) {
  GDALAllRegister();
  RasterFacts f;
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen(file.c_str(), GA_ReadOnly));
  if (!ds) return f;
  f.bands = ds->GetRasterCount();
  f.driver = ds->GetDriverName();
  // BAG's CRS is compound (projected + vertical): the projected part carries the EPSG code.
  if (const OGRSpatialReference* srs = ds->GetSpatialRef()) {
    const char* code = srs->GetAuthorityCode(nullptr);
    if (!code) code = srs->GetAuthorityCode("PROJCS");
    if (code) f.epsg = std::atoi(code);
  }
  GDALClose(ds);
  return f;
}

TEST(UncertaintyProducts, RunWritesSoundingsGridBagAndMetrics) {
  const SmallRun& run = small_run();
  Survey survey = run.sim.survey;
  survey.geo = make_georeference(60.0, 5.0);  // UTM 32N
  ASSERT_EQ(survey.geo.epsg(), 32632);
  const fs::path dir = fs::temp_directory_path() / "bathyslam_uncertainty_products";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::vector<std::string> warnings = write_run_outputs(dir, survey, run.cfg, run.result);
  for (const std::string& w : warnings) EXPECT_EQ(w.find("dem.bag"), std::string::npos) << w;

  std::ifstream csv(dir / "soundings.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "submap,x,y,z,thu,tvu");
  std::size_t rows = 0;
  while (std::getline(csv, line)) ++rows;
  std::size_t points = 0;
  for (const Submap& m : run.result.submaps) points += m.cloud.size();
  EXPECT_EQ(rows, points);

  std::ifstream ply(dir / "map.ply", std::ios::binary);
  std::string ply_header;
  for (std::string l; std::getline(ply, l) && l != "end_header";) ply_header += l + "\n";
  EXPECT_NE(ply_header.find("property float thu\nproperty float tvu\n"), std::string::npos);

  const RasterFacts bag = open_raster(dir / "dem.bag");
  EXPECT_EQ(bag.driver, "BAG");
  EXPECT_EQ(bag.bands, 2);
  EXPECT_EQ(bag.epsg, 32632);
  const RasterFacts tif = open_raster(dir / "dem_uncertainty.tif");
  EXPECT_EQ(tif.bands, 6);
  EXPECT_EQ(tif.epsg, 32632);

  std::ifstream metrics(dir / "metrics.json");
  const std::string m((std::istreambuf_iterator<char>(metrics)), std::istreambuf_iterator<char>());
  EXPECT_NE(m.find("\"uncertainty\""), std::string::npos);
  EXPECT_NE(m.find("\"s44\""), std::string::npos);
  EXPECT_NE(m.find("\"order_1a\""), std::string::npos);
  const std::string table = s44_table(run.result.uncertainty);
  EXPECT_NE(table.find("| dead reckoning |"), std::string::npos);
  EXPECT_NE(table.find("| optimized |"), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir))  // nothing left under a temporary name
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  fs::remove_all(dir);
}

GridRaster tiny(float v) {
  GridRaster g;
  g.width = 3, g.height = 2, g.cell_size = 2.0, g.x_min = 10, g.y_max = 20;
  g.values.assign(6, v);
  g.values[4] = g.nodata;
  return g;
}

TEST(BagWriter, TwoBandsElevationUpAndTheCrs) {
  const fs::path file = fs::temp_directory_path() / "bathyslam_tiny.bag";
  fs::remove(file);
  write_bag(file, tiny(35.0f), tiny(0.4f), make_georeference(-33.9, 151.2), "test");
  const RasterFacts facts = open_raster(file);
  EXPECT_EQ(facts.bands, 2);
  EXPECT_EQ(facts.epsg, 32756);  // UTM 56S
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen(file.c_str(), GA_ReadOnly));
  ASSERT_NE(ds, nullptr);
  float v[6];
  ASSERT_EQ(ds->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, 3, 2, v, 3, 2, GDT_Float32, 0, 0),
            CE_None);
  EXPECT_FLOAT_EQ(v[0], -35.0f);  // elevation, positive up
  EXPECT_FLOAT_EQ(v[4], kBagNoData);
  ASSERT_EQ(ds->GetRasterBand(2)->RasterIO(GF_Read, 0, 0, 3, 2, v, 3, 2, GDT_Float32, 0, 0),
            CE_None);
  EXPECT_FLOAT_EQ(v[0], 0.4f);
  GDALClose(ds);
  fs::remove(file);
}

// The BAG's XML metadata (GDAL domain xml:BAG), where the vertical reference system lives.
std::string bag_xml(const fs::path& file) {
  GDALDataset* ds = static_cast<GDALDataset*>(GDALOpen(file.c_str(), GA_ReadOnly));
  if (!ds) return "";
  char** md = ds->GetMetadata("xml:BAG");
  std::string xml = md && md[0] ? md[0] : "";
  GDALClose(ds);
  return xml;
}

TEST(BagWriter, VerticalDatumIsWrittenOrUnknown) {
  const fs::path file = fs::temp_directory_path() / "bathyslam_datum.bag";
  fs::remove(file);
  write_bag(file, tiny(35.0f), tiny(0.4f), make_georeference(-33.9, 151.2), "test", 5829);
  const std::string xml = bag_xml(file);
  EXPECT_NE(xml.find("Instantaneous Water Level"), std::string::npos) << xml.substr(0, 400);
  EXPECT_NE(xml.find("5829"), std::string::npos);
  fs::remove(file);
  write_bag(file, tiny(35.0f), tiny(0.4f), make_georeference(-33.9, 151.2), "test", 0);
  EXPECT_EQ(bag_xml(file).find("Instantaneous Water Level"), std::string::npos);
  fs::remove(file);
  // Not a vertical CRS (UTM 32N): refused with the code named, nothing written.
  try {
    write_bag(file, tiny(35.0f), tiny(0.4f), make_georeference(-33.9, 151.2), "test", 32632);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("EPSG:32632"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(file));
}

TEST(BagWriter, WithoutGeoreferenceItSaysWhyAndWritesNothing) {
  const fs::path dir = fs::temp_directory_path() / "bathyslam_bag_nogeo";
  fs::remove_all(dir);
  fs::create_directories(dir);
  try {
    write_bag(dir / "dem.bag", tiny(35.0f), tiny(0.4f), GeoReference{}, "test");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dem.bag"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no georeference"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

std::string config_error(const std::vector<std::string>& overrides) {
  try {
    load_pipeline_config("", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(UncertaintyConfig, PlatformIsAnEnumWithTheAllowedValuesInTheError) {
  EXPECT_EQ(load_pipeline_config("", {"uncertainty.platform=ship"}).uncertainty.platform,
            Platform::kShip);
  EXPECT_EQ(load_pipeline_config("").uncertainty.platform, Platform::kAuv);
  const std::string e = config_error({"uncertainty.platform=boat"});
  EXPECT_NE(e.find("uncertainty.platform"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed: auv, ship"), std::string::npos) << e;
  EXPECT_NE(config_error({"uncertainty.heave_sigma=-1"}).find("uncertainty.heave_sigma"),
            std::string::npos);
  EXPECT_NE(config_error({"uncertainty.sound_speed=300"}).find("uncertainty.sound_speed"),
            std::string::npos);
  EXPECT_NE(config_error({"uncertainty.colour=red"}).find("unknown key"), std::string::npos);
  // The resolved configuration writes the enum by name and reads back.
  const PipelineConfig ship = load_pipeline_config("", {"uncertainty.platform=ship"});
  EXPECT_NE(pipeline_config_yaml(ship).find("platform: ship"), std::string::npos);
}

}  // namespace
}  // namespace slam
