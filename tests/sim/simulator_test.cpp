// The simulator's breadth: random scenes drawn reproducibly from realistic ranges, real
// seabed grids, the new seabed features and the DVL velocity random walk.
#include "sim/simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/survey.hpp"
#include "sim/dem_grid.hpp"
#include "sim/random_scene.hpp"
#include "support/test_util.hpp"

namespace slam {
namespace {

TEST(RandomScene, SameSeedSameDraw) {
  const SceneDraw a = draw_scene("random", 7), b = draw_scene("random", 7);
  ASSERT_EQ(a.facts, b.facts);
  for (double x : {-100.0, 0.0, 55.5, 240.0})
    for (double y : {-80.0, 0.0, 13.0, 190.0})
      EXPECT_EQ(a.terrain.height(x, y), b.terrain.height(x, y));
  EXPECT_NE(draw_scene("random", 8).facts, a.facts);
}

TEST(RandomScene, DrawsSpanTheDocumentedRanges) {
  std::set<std::string> platforms, seabeds;
  int with_walk = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    const SceneDraw d = draw_scene("random", seed);
    platforms.insert(d.platform);
    seabeds.insert(d.seabed);
    with_walk += d.dead_reckoning.velocity_random_walk > 0;
    EXPECT_GE(d.mbes.beams, 64);
    EXPECT_LE(d.mbes.beams, 512);
    EXPECT_GE(d.mbes.swath_half_angle, 45);
    EXPECT_LE(d.mbes.swath_half_angle, 70);
    EXPECT_GT(d.swath_width, 0);
    EXPECT_GE(std::abs(d.dead_reckoning.speed_scale_error), 0.0005);
    EXPECT_LE(std::abs(d.dead_reckoning.speed_scale_error), 0.005);
    // The vehicle stays clear of the seabed over the whole pattern.
    for (const SurveyLine& l : d.trajectory.lines)
      for (double u = 0; u <= 1; u += 0.1) {
        const double x = l.x0 + u * (l.x1 - l.x0), y = l.y0 + u * (l.y1 - l.y0);
        EXPECT_GT(-d.trajectory.vehicle_depth - d.terrain.height(x, y), 3.0) << "seed " << seed;
      }
  }
  EXPECT_EQ(platforms.size(), 2u);
  EXPECT_EQ(seabeds.size(), 6u);
  EXPECT_GT(with_walk, 10);
  EXPECT_LT(with_walk, 35);
}

TEST(RandomScene, SimulatedSurveyKeepsItsBudgetAndRebuildsItsSeabed) {
  slam_test::TempDir tmp;
  SimulationConfig c;
  c.scene = "random";
  c.seed = 5;
  const SimulatedSurvey sim = simulate(c);
  ASSERT_FALSE(sim.survey.pings.empty());
  EXPECT_LE(sim.survey.sounding_count(false), 0.65e6);
  EXPECT_GT(sim.survey.sounding_count(false), 0.05e6);
  ASSERT_FALSE(sim.drawn.empty());
  write_simulation(sim, c, tmp.path());
  const std::string yaml = slam_test::read_file(tmp / "sim.yaml");
  EXPECT_NE(yaml.find("scene: random"), std::string::npos);
  EXPECT_NE(yaml.find("  platform: "), std::string::npos);
  EXPECT_NE(yaml.find("  dvl_scale_error: "), std::string::npos);
  const auto seabed = simulated_seabed(tmp.path());
  ASSERT_TRUE(seabed);
  // Soundings placed with the true navigation lie on the rebuilt seabed (within sonar noise).
  int checked = 0, close = 0;
  for (std::size_t i = 0; i < sim.survey.pings.size(); i += 97) {
    const Ping& p = sim.survey.pings[i];
    const Eigen::Isometry3d T = vehicle_pose(interpolate_nav(*sim.survey.nav_truth, p.time));
    for (std::size_t k = 0; k < p.beams.size(); k += 7) {
      const Beam& b = p.beams[k];
      if (b.flag != 0) continue;
      const Eigen::Vector3d w = T * beam_point(b);
      ++checked;
      close += std::abs(w.z() - seabed(w.x(), w.y())) < 0.5;
    }
  }
  ASSERT_GT(checked, 200);
  EXPECT_GT(close, 0.95 * checked);  // spikes and clutter are the rest
}

TEST(Terrain, FeaturesHaveTheirDocumentedShape) {
  Terrain t;
  t.base_height = -50;
  t.boulders.push_back({10, 10, 1.0, 0.8});
  t.trenches.push_back({-100, -40, 100, -40, 5.0, 2.0});
  t.index();
  EXPECT_NEAR(t.height(10, 10), -50 + 0.8, 1e-9);
  EXPECT_NEAR(t.height(10, 11.5), -50, 1e-9);
  EXPECT_NEAR(t.height(0, -40), -52, 1e-9);
  EXPECT_NEAR(t.height(0, -35), -50 - 2 * std::exp(-0.5), 1e-9);
  // An asymmetric sand wave: zero mean, one face steeper than the other.
  Terrain w;
  w.base_height = 0;
  w.ripples.push_back({2 * M_PI / 40, 0, 0, 0.5, 0.6});
  double mean = 0, max_up = 0, max_down = 0;
  for (int i = 0; i < 400; ++i) {
    const double x = i * 0.1;
    mean += w.height(x, 0) / 400;
    const double g = (w.height(x + 0.01, 0) - w.height(x, 0)) / 0.01;
    max_up = std::max(max_up, g), max_down = std::max(max_down, -g);
  }
  EXPECT_NEAR(mean, 0, 1e-3);
  EXPECT_GT(std::max(max_up, max_down) / std::min(max_up, max_down), 1.5);
}

TEST(DeadReckoning, VelocityRandomWalkGrowsTheDrift) {
  std::vector<NavSample> truth;
  for (int i = 0; i < 5000; ++i) {
    NavSample s;
    s.time = i * 0.2;
    s.x = 0.3 * i;
    s.heading_deg = 90;
    truth.push_back(s);
  }
  DeadReckoningConfig c;
  c.heading_bias = c.heading_bias_walk = c.speed_scale_error = c.velocity_noise = 0;
  c.deviation_cos = c.deviation_sin = 0;
  const auto plain = dead_reckon(truth, c, 3);
  EXPECT_NEAR(plain.back().x, truth.back().x, 1e-6);
  c.velocity_random_walk = 0.002;  // the top of the old range: a strong effect, easy to see
  double mean_err = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto dr = dead_reckon(truth, c, seed);
    mean_err += std::hypot(dr.back().x - truth.back().x, dr.back().y - truth.back().y) / 20;
  }
  // A bias walking at sigma sqrt(t) integrates to sigma t^1.5 / sqrt(3) per axis (1000 s):
  // about 36.5 m per axis, 45.7 m mean radial error for two axes.
  EXPECT_GT(mean_err, 20);
  EXPECT_LT(mean_err, 80);
}

TEST(DemScene, RealGridIsReadAndSurveyedOver) {
  const auto file = slam_test::data_dir() / "seabed" / "noaa_f00788_puget_sound_8m.tif";
  if (!std::filesystem::exists(file)) GTEST_SKIP() << "missing " << file << " (set BATHYSLAM_DATA)";
  const auto g = DemGrid::read(file);
  // Independent facts (shared/data/README.md): 179 x 179 cells of 8 m, 6,537 valid, 36-68 m.
  EXPECT_NEAR(g->valid_fraction, 6537.0 / (179 * 179), 1e-6);
  EXPECT_DOUBLE_EQ(g->cell_size, 8.0);
  EXPECT_NEAR(g->min_height, -68, 1.0);
  EXPECT_NEAR(g->max_height, -36, 1.0);
  EXPECT_LT(g->mean_height, -36);
  EXPECT_GT(g->mean_height, -68);
  SimulationConfig c;
  c.scene = "dem:" + file.string();
  c.seed = 2;
  const SimulatedSurvey sim = simulate(c);
  ASSERT_GT(sim.survey.pings.size(), 100u);
  const Ping& p = sim.survey.pings[sim.survey.pings.size() / 2];
  const NavSample n = interpolate_nav(*sim.survey.nav_truth, p.time);
  double nadir = 1e9;
  for (const Beam& b : p.beams)
    if (std::abs(b.across) < std::abs(nadir)) nadir = b.across;
  for (const Beam& b : p.beams) {
    if (b.across == nadir) {
      EXPECT_NEAR(-n.depth - b.depth, sim.terrain.height(n.x, n.y), 0.5);
    }
  }
  EXPECT_THROW(DemGrid::read(slam_test::data_dir() / "seabed" / "no-such.tif"), std::exception);
}

}  // namespace
}  // namespace slam
