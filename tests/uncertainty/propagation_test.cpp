// Per-sounding propagation and the grid estimator against closed forms.
#include <gtest/gtest.h>

#include <random>

#include "uncertainty/sounding_uncertainty.hpp"
#include "uncertainty/uncertainty_grid.hpp"

namespace slam {
namespace {

// One ping at the origin heading east (x forward, y port), a beam 50 m to starboard at 30 m
// depth, and one at nadir.
Survey one_ping_survey() {
  Survey s;
  s.nav = {{0.0, 0, 0, 10, 90, 0, 0}, {2.0, 0, 0, 10, 90, 0, 0}};
  Ping p;
  p.time = 1.0;
  p.beams = {{0, 0.0f, 50.0f, 30.0f, 0}, {1, 0.0f, 0.0f, 30.0f, 0}};
  s.pings.push_back(p);
  return s;
}

Submap one_ping_submap(const Survey& s) {
  SubmapSpan span;
  span.first_ping = span.last_ping = span.anchor_ping = 0;
  return make_submap(s, span, s.nav);
}

PointNoiseConfig silent_sonar() {
  PointNoiseConfig c;
  c.range_sigma = c.range_sigma_rel = c.beam_angle_sigma = c.along_sigma = c.attitude_sigma = 0;
  c.yaw_sigma = c.depth_sigma = 0;
  return c;
}

UncertaintyConfig silent_rest() {
  UncertaintyConfig c;
  c.sound_speed_sigma = c.surface_sound_speed_sigma = 0;
  return c;
}

TEST(SoundingUncertainty, YawOfThePoseActsOnTheBeamsLeverArm) {
  const Survey s = one_ping_survey();
  const Submap m = one_ping_submap(s);
  ASSERT_EQ(m.cloud.size(), 2u);
  Matrix6d P = Matrix6d::Zero();
  const double sy = 0.01;  // [rad]
  P(5, 5) = sy * sy;
  const SoundingUncertainty u =
      sounding_uncertainty(m, s, m.T_world_submap, P, silent_sonar(), silent_rest());
  // The outer beam moves sideways... of its 50 m lever: a flat error of 0.5 m sigma.
  EXPECT_NEAR(u.thu[0], 1.95996 * 50 * sy, 2e-3);
  EXPECT_NEAR(u.tvu[0], 0.0, 1e-6);
  EXPECT_NEAR(u.thu[1], 0.0, 1e-6);  // nadir: no lever arm
}

TEST(SoundingUncertainty, PositionAndDepthOfThePoseAddDirectly) {
  const Survey s = one_ping_survey();
  const Submap m = one_ping_submap(s);
  Matrix6d P = Matrix6d::Zero();
  P(0, 0) = P(1, 1) = 0.04, P(2, 2) = 0.01;
  const SoundingUncertainty u =
      sounding_uncertainty(m, s, m.T_world_submap, P, silent_sonar(), silent_rest());
  EXPECT_NEAR(u.thu[1], 2.4477 * 0.2, 1e-3);  // round: 2.448 sigma
  EXPECT_NEAR(u.tvu[1], 1.95996 * 0.1, 1e-4);
  EXPECT_NEAR(u.var_z_shared[1], 0.01, 1e-7);
  EXPECT_NEAR(u.var_z_own[1], 0.0, 1e-9);
}

TEST(SoundingUncertainty, RangeNoiseAndSoundSpeedAtNadirAreVertical) {
  const Survey s = one_ping_survey();
  const Submap m = one_ping_submap(s);
  PointNoiseConfig sonar = silent_sonar();
  sonar.range_sigma = 0.05;
  UncertaintyConfig c = silent_rest();
  c.sound_speed_sigma = 3.0;  // 0.2 % of 1500 m/s: 6 cm over the 30 m range
  const SoundingUncertainty u =
      sounding_uncertainty(m, s, m.T_world_submap, Matrix6d::Zero(), sonar, c);
  EXPECT_NEAR(u.tvu[1], 1.95996 * std::hypot(0.05, 0.06), 1e-4);
  EXPECT_NEAR(u.thu[1], 0.0, 1e-4);
  // The transducer's sound speed steers a flat array's beams: nothing at nadir, tan(theta) off it.
  c.sound_speed_sigma = 0, c.surface_sound_speed_sigma = 3.0;
  const Eigen::Matrix3d C_nadir = sound_speed_covariance(Eigen::Vector3d(0, 0, -30), c);
  EXPECT_NEAR(C_nadir.norm(), 0.0, 1e-12);
  const Eigen::Matrix3d C_off = sound_speed_covariance(Eigen::Vector3d(0, -30, -30), c);  // 45 deg
  const double R = 30 * std::sqrt(2.0), dtheta = 1.0 * 3.0 / 1500;  // tan 45 = 1
  EXPECT_NEAR(C_off.trace(), R * R * dtheta * dtheta, 1e-9);
}

TEST(SoundingUncertainty, ShipHeaveAddsToEverySounding) {
  const Survey s = one_ping_survey();
  const Submap m = one_ping_submap(s);
  UncertaintyConfig c = silent_rest();
  c.platform = Platform::kShip;
  c.heave_sigma = 0.1;
  const SoundingUncertainty u =
      sounding_uncertainty(m, s, m.T_world_submap, Matrix6d::Zero(), silent_sonar(), c);
  EXPECT_NEAR(u.tvu[0], 0.196, 1e-3);
  c.platform = Platform::kAuv;
  EXPECT_NEAR(
      sounding_uncertainty(m, s, m.T_world_submap, Matrix6d::Zero(), silent_sonar(), c).tvu[0], 0.0,
      1e-6);
}

TEST(SoundingUncertainty, SonarDetectionUncertaintyReplacesTheRangeAndAngleModel) {
  // Beams that carry the sonar's own detection sigmas (.kmall) use them instead of the
  // range / beam-angle model; beams without keep the model.
  Survey s = one_ping_survey();
  s.pings[0].beams[1].sigma_vertical = 0.04f;  // nadir
  s.pings[0].beams[1].sigma_horizontal = 0.03f;
  const Submap m = one_ping_submap(s);
  PointNoiseConfig sonar = silent_sonar();
  sonar.range_sigma = 0.5;  // would dominate if the model were used
  const SoundingUncertainty u =
      sounding_uncertainty(m, s, m.T_world_submap, Matrix6d::Zero(), sonar, silent_rest());
  EXPECT_EQ(u.from_detection, 1u);
  EXPECT_NEAR(u.tvu[1], 1.95996 * 0.04, 1e-4);
  EXPECT_NEAR(u.thu[1], 1.95996 * 0.03, 1e-4);          // across track only: a flat error
  EXPECT_GT(u.tvu[0] + u.thu[0], 1.95996 * 0.5 * 0.9);  // the outer beam: the model's 0.5 m range
}

// n soundings per submap in one cell, each with shared variance S and own variance O.
SoundingUncertainty flat(std::size_t n, float S, float O) {
  SoundingUncertainty u;
  u.var_z_shared.assign(n, S), u.var_z_own.assign(n, O), u.var_h.assign(n, 0.01f);
  u.var_h_own.assign(n, 0.0f), u.tvu.assign(n, 1.96f * std::sqrt(S + O)), u.thu.assign(n, 0.5f);
  return u;
}

TEST(UncertaintyGrid, SharedErrorsDoNotAverageOutOwnErrorsDo) {
  // One cell (0.5 m), two submaps of 16 soundings on a flat seabed at 20 m: the estimate's
  // variance is (S / 2) + O / 32 for two independent submaps of equal weight.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(0.05, 0.45);
  std::vector<std::vector<Eigen::Vector3d>> maps(2);
  for (auto& m : maps)
    for (int i = 0; i < 16; ++i) m.emplace_back(U(rng), U(rng), -20.0);
  const float S = 0.04f, O = 0.09f;
  const UncertaintyGrid g = grid_with_uncertainty(maps, {flat(16, S, O), flat(16, S, O)}, 0.5, 3.0);
  ASSERT_EQ(g.width * g.height, 1);
  EXPECT_EQ(g.count[0], 32);
  EXPECT_NEAR(g.depth[0], 20.0, 1e-5);
  EXPECT_NEAR(g.uncertainty[0], 1.95996 * std::sqrt(S / 2 + O / 32), 1e-4);
  EXPECT_EQ(g.order[0], best_s44_order(20.0, 0.5, g.uncertainty[0]));
}

TEST(UncertaintyGrid, OutlierIsRejectedByTheGate) {
  std::vector<std::vector<Eigen::Vector3d>> maps(1);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> N(0, 0.05);
  for (int i = 0; i < 30; ++i) maps[0].emplace_back(0.1 + 0.01 * i, 0.2, -30.0 + N(rng));
  maps[0].emplace_back(0.5, 0.5, -25.0);  // a 5 m spike
  const UncertaintyGrid g = grid_with_uncertainty(maps, {flat(31, 0.0f, 0.0025f)}, 1.0, 3.0);
  ASSERT_EQ(g.width * g.height, 1);
  EXPECT_EQ(g.outliers[0], 1);
  EXPECT_EQ(g.count[0], 30);
  EXPECT_NEAR(g.depth[0], 30.0, 0.05);
  EXPECT_NEAR(g.stddev[0], 0.05, 0.02);
}

}  // namespace
}  // namespace slam

namespace slam {
namespace {

TEST(UncertaintyGrid, TooManyCellsIsRefusedNotThrown) {
  // dem.tif's writer reports the oversized grid as the run's error; the uncertainty grid
  // only says why it is empty.
  const std::vector<std::vector<Eigen::Vector3d>> maps = {{{0, 0, -10}, {500, 500, -10}}};
  const UncertaintyGrid g = grid_with_uncertainty(maps, {flat(2, 0.01f, 0.01f)}, 0.001, 3.0);
  EXPECT_EQ(g.width, 0);
  EXPECT_NE(g.refused.find("exceeds the limit"), std::string::npos) << g.refused;
}

}  // namespace
}  // namespace slam

namespace slam {
namespace {

TEST(UncertaintyGrid, BandsOfRowsGiveTheSameGridAndComputeEachSubmapOnce) {
  // Four overlapping strips on a sloping seabed, with per-sounding variances that differ: the
  // grid built one row at a time (each submap's uncertainties computed when its first row is
  // reached, dropped after its last) is the grid built at once, bit for bit.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<std::vector<Eigen::Vector3d>> maps(4);
  std::vector<SoundingUncertainty> unc(4);
  for (std::size_t s = 0; s < maps.size(); ++s) {
    for (int i = 0; i < 400; ++i) {
      const double x = 12 * U(rng), y = 3.0 * static_cast<double>(s) + 6 * U(rng);
      maps[s].emplace_back(x, y, -20.0 - 0.1 * x + 0.05 * y + 0.02 * U(rng));
    }
    unc[s] = flat(400, 0.01f * static_cast<float>(s + 1), 0.0f);
    for (int i = 0; i < 400; ++i)
      unc[s].var_z_own[i] = 0.001f + 0.004f * static_cast<float>(U(rng)),
      unc[s].var_h[i] = 0.01f + 0.05f * static_cast<float>(U(rng));
  }
  const UncertaintyGrid all = grid_with_uncertainty(maps, unc, 0.5, 3.0);
  std::vector<int> calls(maps.size(), 0);
  const SoundingSource source{[&](std::size_t s) {
                                ++calls[s];
                                return unc[s];
                              },
                              1};
  const UncertaintyGrid rows = grid_with_uncertainty(PlacedPoints(maps), source, 0.5, 3.0, 1);
  ASSERT_GT(all.height, 4);
  EXPECT_EQ(calls, std::vector<int>(maps.size(), 1));
  EXPECT_EQ(rows.width, all.width);
  EXPECT_EQ(rows.height, all.height);
  EXPECT_EQ(rows.depth, all.depth);
  EXPECT_EQ(rows.uncertainty, all.uncertainty);
  EXPECT_EQ(rows.thu, all.thu);
  EXPECT_EQ(rows.stddev, all.stddev);
  EXPECT_EQ(rows.slope, all.slope);
  EXPECT_EQ(rows.count, all.count);
  EXPECT_EQ(rows.outliers, all.outliers);
  EXPECT_EQ(rows.order, all.order);
  EXPECT_GT(all.filled(), 100u);
}

}  // namespace
}  // namespace slam
