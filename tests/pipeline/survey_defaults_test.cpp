// The configuration `run` derives from the survey when --config is omitted.
#include "pipeline/survey_defaults.hpp"

#include <gtest/gtest.h>

#include <map>

#include "config/config_yaml.hpp"
#include "pipeline/pipeline.hpp"
#include "sim/simulator.hpp"

namespace slam {
namespace {

SimulatedSurvey small(const std::string& scene, std::uint64_t seed) {
  SimulationConfig sc;
  sc.scene = scene;
  sc.scale = "small";
  sc.seed = seed;
  return simulate(sc);
}

// The small pockmarks scene: AUV at 40 m depth, 1.5 m/s, 1 ping/s, 96 beams over +-60 deg,
// seabed 58-67 m deep (altitude ~18-27 m).
TEST(SurveyGeometry, MeasuresThePockmarksSurvey) {
  const SimulatedSurvey sim = small("pockmarks", 2);
  const SurveyGeometry g = measure_survey(sim.survey);
  EXPECT_EQ(g.pings, sim.survey.pings.size());
  EXPECT_NEAR(g.along_spacing, 1.5, 0.05);
  EXPECT_GT(g.swath_width, 2 * 18 * std::tan(60 * M_PI / 180) * 0.9);
  EXPECT_LT(g.swath_width, 2 * 27 * std::tan(60 * M_PI / 180) * 1.1);
  EXPECT_NEAR(g.across_spacing, g.swath_width / 95, 0.2 * g.swath_width / 95);
  EXPECT_GT(g.water_depth, 55);
  EXPECT_LT(g.water_depth, 70);
  EXPECT_NEAR(g.water_depth - g.range, 40, 0.5);
  // Simulated range noise 0.02 m + 0.1 % of ~30 m range, seen in depth at the beam angles.
  EXPECT_GT(g.depth_noise, 0.005);
  EXPECT_LT(g.depth_noise, 0.15);
  EXPECT_NEAR(g.line_length, 480, 40);  // the 480 m lines
}

TEST(SurveyGeometry, DerivedSettingsAreValidConfigurationAndScaleWithTheSurvey) {
  const SurveyGeometry g = measure_survey(small("pockmarks", 2).survey);
  const std::vector<DerivedSetting> s = derive_settings(g);
  std::map<std::string, double> v;
  for (const DerivedSetting& d : s) {
    EXPECT_FALSE(d.reason.empty()) << d.key;
    try {
      v[d.key] = std::stod(d.value);
    } catch (...) {
    }
  }
  const PipelineConfig cfg = load_pipeline_config("", as_overrides(s));  // every key is known
  EXPECT_DOUBLE_EQ(cfg.registration.voxel_size, v["registration.voxel_size"]);
  // Block covariance is not derived (measured: held-out NEES in band 25 -> 24 of 32,
  // docs/results.md).
  EXPECT_EQ(cfg.registration.covariance_blocks, 0);
  EXPECT_EQ(v.count("registration.covariance_blocks"), 0u);
  EXPECT_GT(cfg.registration.voxel_size, 0.5 * std::sqrt(g.along_spacing * g.across_spacing));
  EXPECT_LT(cfg.registration.voxel_size, 2.0 * std::sqrt(g.along_spacing * g.across_spacing));
  // 480 m lines in equal pieces of about 2.5 swath widths.
  const double pieces = 480 / cfg.submaps.max_length;
  EXPECT_NEAR(pieces, std::round(pieces), 0.1);
  // A survey twice as wide gets a coarser overlap grid.
  SurveyGeometry wide = g;
  wide.swath_width *= 2;
  double cell = 0, cell_wide = 0;
  for (const DerivedSetting& d : derive_settings(wide))
    if (d.key == "overlap.cell_size") cell_wide = std::stod(d.value);
  for (const DerivedSetting& d : s)
    if (d.key == "overlap.cell_size") cell = std::stod(d.value);
  EXPECT_NEAR(cell_wide / cell, 2.0, 0.3);
  EXPECT_TRUE(derive_settings(SurveyGeometry{}).empty());  // nothing measured: library defaults
  EXPECT_NE(as_comment(g, s).find("registration.voxel_size = "), std::string::npos);
}

// The strip rules (docs/configuration.md, "Derived from the survey"): on for a footprint that
// covers less seabed along track than a quarter swath, off for every other survey.
TEST(SurveyGeometry, StripRulesOnlyForNarrowFootprints) {
  const SurveyGeometry pockmarks = measure_survey(small("pockmarks", 2).survey);
  EXPECT_FALSE(is_narrow_strip(pockmarks));
  EXPECT_GT(pockmarks.footprint_along, pockmarks.line_length);
  EXPECT_NEAR(pockmarks.vehicle_depth, 40, 1);  // the AUV
  for (const DerivedSetting& d : derive_settings(pockmarks)) {
    EXPECT_EQ(d.reason.find("narrow strip"), std::string::npos) << d.key;
    EXPECT_NE(d.key, "registration.min_overlap_extent");
  }
  // A moored vessel's two passes (the Ostend pair: swath 15.7 m, lines 7 mm, pings' along
  // spread 0.58 m, passes 30 min apart).
  SurveyGeometry strip = pockmarks;
  strip.swath_width = 15.7, strip.across_spacing = 0.031, strip.along_spacing = 0.0015;
  strip.line_length = 0.007, strip.ping_along_spread = 0.58, strip.footprint_along = 0.587;
  strip.vehicle_depth = 0, strip.time_span = 1800;
  ASSERT_TRUE(is_narrow_strip(strip));
  std::map<std::string, std::string> v;
  for (const DerivedSetting& d : derive_settings(strip)) {
    EXPECT_TRUE(v.emplace(d.key, d.value).second) << "given twice: " << d.key;
    if (d.reason.find("narrow strip") != std::string::npos) {
      EXPECT_FALSE(d.value.empty()) << d.key;
    }
  }
  const PipelineConfig cfg = load_pipeline_config("", as_overrides(derive_settings(strip)));
  EXPECT_NEAR(cfg.overlap.cell_size, 15.7 / 40, 0.03);  // 40 cells along the strip
  EXPECT_NEAR(cfg.registration.min_overlap_extent, 15.7 / 4, 0.1);
  EXPECT_NEAR(cfg.registration.surface_voxel, 1.0, 1e-9);
  EXPECT_NEAR(cfg.registration.surface_support_floor, 0.5, 1e-9);
  EXPECT_FALSE(cfg.validation.basin_covariance);
  EXPECT_NEAR(cfg.validation.basin_offset, 0.3, 1e-9);  // half the 0.587 m along track
  // Surface vessel: the tide (1 m/h) in the odometry and in the correspondence distance
  // (3 x 1 m/h x 0.5 h).
  EXPECT_DOUBLE_EQ(cfg.odometry.sigma_z_per_hour, 1.0);
  EXPECT_NEAR(cfg.registration.max_correspondence_distance, 1.5, 1e-9);
  // The same strip from an AUV (pressure depth): no tide terms.
  strip.vehicle_depth = 30;
  const PipelineConfig auv = load_pipeline_config("", as_overrides(derive_settings(strip)));
  EXPECT_DOUBLE_EQ(auv.odometry.sigma_z_per_hour, 0.0);
  EXPECT_NEAR(auv.registration.max_correspondence_distance, 4 * auv.registration.voxel_size, 1e-9);
}

// End to end with the derived settings on a random scene the settings were not developed
// on: the navigation must come out closer to the truth than dead reckoning.
TEST(SurveyGeometry, DerivedConfigurationBeatsDeadReckoningOnARandomScene) {
  const SimulatedSurvey sim = small("random", 21);
  const std::vector<DerivedSetting> s = derive_settings(measure_survey(sim.survey));
  const PipelineConfig cfg = load_pipeline_config("", as_overrides(s));
  const PipelineResult r = run_pipeline(sim.survey, cfg, nullptr);
  std::cout << "random 21: DR nav ATE " << r.metrics_dr.nav_ate.ate_rms << " m -> "
            << r.metrics_optimized.nav_ate.ate_rms << " m, " << r.pairs.size()
            << " pairs, check: " << r.solution_check.reason << "\n";
  EXPECT_LE(r.metrics_optimized.nav_ate.ate_rms, r.metrics_dr.nav_ate.ate_rms);
}

}  // namespace
}  // namespace slam
