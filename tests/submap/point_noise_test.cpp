// Per-point covariances (submap/point_noise): the closed forms against Monte Carlo, and
// the whole model against the simulator's own sonar and dead-reckoning errors.
#include "submap/point_noise.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <iostream>
#include <random>

#include "config/config_yaml.hpp"
#include "config/pipeline_config.hpp"
#include "core/error.hpp"
#include "core/pose.hpp"
#include "pipeline/submap_builder.hpp"
#include "sim/simulator.hpp"

namespace slam {
namespace {

double nees(const Eigen::Vector3d& e, const Eigen::Matrix3d& C) { return e.dot(C.ldlt().solve(e)); }

TEST(SonarCovariance, MatchesMonteCarloOfRangeAndAngleNoise) {
  PointNoiseConfig c;
  c.range_sigma = 0.05, c.range_sigma_rel = 0.002, c.beam_angle_sigma = 0.5, c.along_sigma = 0.03;
  c.attitude_sigma = 0.2;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N(0, 1);
  for (double theta_deg : {0.0, 35.0, -60.0}) {
    const double R = 80, th = deg2rad(theta_deg);
    const Eigen::Vector3d p0(0, -R * std::sin(th), -R * std::cos(th));
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    const int n = 200000;
    for (int k = 0; k < n; ++k) {
      const double r = R + (c.range_sigma + c.range_sigma_rel * R) * N(rng);
      const double a = th + deg2rad(c.beam_angle_sigma) * N(rng);
      Eigen::Vector3d p(c.along_sigma * N(rng), -r * std::sin(a), -r * std::cos(a));
      const Eigen::Matrix3d att =
          (Eigen::AngleAxisd(deg2rad(c.attitude_sigma) * N(rng), Eigen::Vector3d::UnitX()) *
           Eigen::AngleAxisd(deg2rad(c.attitude_sigma) * N(rng), Eigen::Vector3d::UnitY()))
              .toRotationMatrix();
      p = att * p;
      S += (p - p0) * (p - p0).transpose();
    }
    S /= n;
    const Eigen::Matrix3d C = sonar_covariance(p0, c);
    EXPECT_LT((S - C).norm(), 0.02 * C.norm()) << "theta " << theta_deg << "\nMC\n"
                                               << S << "\nmodel\n"
                                               << C;
  }
}

TEST(SonarCovariance, NadirBeamIsRangeNoiseVerticallyAndPointingNoiseAcross) {
  PointNoiseConfig c;
  const Eigen::Matrix3d C = sonar_covariance(Eigen::Vector3d(0, 0, -50), c);
  const double sr = c.range_sigma + c.range_sigma_rel * 50, sa = 50 * deg2rad(c.beam_angle_sigma);
  EXPECT_NEAR(C(2, 2), sr * sr, 1e-12);
  EXPECT_NEAR(C(1, 1), sa * sa, 1e-12);
  EXPECT_NEAR(C(0, 0), c.along_sigma * c.along_sigma, 1e-12);
  EXPECT_NEAR(C(1, 2), 0, 1e-12);
}

TEST(DeadReckoningCovariance, GrowsWithTrackAndLeverArm) {
  PointNoiseConfig c;
  const Eigen::Vector3d lever(0, 60, 0);
  const Eigen::Matrix3d C0 = dead_reckoning_covariance(0, Eigen::Vector3d::Zero(), c);
  EXPECT_NEAR(C0(0, 0), 0, 1e-15);
  EXPECT_NEAR(C0(2, 2), 2 * c.depth_sigma * c.depth_sigma, 1e-15);
  double prev = 0;
  for (double d : {1.0, 10.0, 100.0}) {
    const Eigen::Matrix3d C = dead_reckoning_covariance(-d, lever, c);  // sign does not matter
    EXPECT_GT(C(0, 0), prev);
    prev = C(0, 0);
    EXPECT_GT(C(0, 0), C(1, 1));  // a yaw error moves a starboard sounding along track
    EXPECT_NEAR((C - C.transpose()).norm(), 0, 1e-15);
  }
}

TEST(PointNoiseConfig, RejectsBadValuesNamingTheKey) {
  try {
    load_pipeline_config("", {"point_noise.attach=sometimes"});
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("point_noise.attach"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("allowed: auto, always, never"), std::string::npos);
  }
  PointNoiseConfig c;
  c.yaw_per_sqrt_m = -1;
  EXPECT_THROW(validate(c), ConfigError);
  c = PointNoiseConfig();
  c.range_sigma = 0, c.range_sigma_rel = 0;
  EXPECT_THROW(validate(c), ConfigError);
}

TEST(PointNoise, AttachedOnlyWhenTheMethodUsesThem) {
  SimulationConfig sc;
  sc.scene = "pipeline", sc.seed = 4;
  const SimulatedSurvey sim = simulate(sc);
  PipelineConfig cfg;
  cfg.registration.method = RegistrationMethod::kGicp;
  EXPECT_FALSE(wants_point_covariances(cfg));
  EXPECT_FALSE(build_submaps(sim.survey, cfg).submaps[0].cloud.has_sensor_covariances());
  cfg.registration.method = RegistrationMethod::kSemiPicp;
  EXPECT_TRUE(wants_point_covariances(cfg));
  const SubmapSet set = build_submaps(sim.survey, cfg);
  for (const Submap& m : set.submaps) EXPECT_TRUE(m.cloud.has_sensor_covariances());
  EXPECT_FALSE(set.truth_submaps[0].cloud.has_sensor_covariances());
  cfg.point_noise.attach = CovarianceAttach::kNever;
  EXPECT_FALSE(wants_point_covariances(cfg));
}

// Calibration against the simulator, per scene: (1) the dead-reckoning part against the
// displacement of every sounding between the DR-built and the truth-built submap (same
// beams, so the sonar noise cancels); (2) the sonar part against each truth-placed
// sounding's vertical distance from the true seabed. Ratios of mean squared error to mean
// predicted variance (or mean NEES to its dimension) must lie within [0.5, 2].
class PointNoiseCalibration : public ::testing::TestWithParam<const char*> {};

TEST_P(PointNoiseCalibration, MatchesTheSimulatorsErrors) {
  SimulationConfig sc;
  sc.scene = GetParam();
  sc.seed = 2;
  const SimulatedSurvey sim = simulate(sc);
  const Survey& survey = sim.survey;
  PointNoiseConfig dr_only;  // the sonar terms (nearly) off: only the DR part is tested
  dr_only.range_sigma = 1e-6, dr_only.range_sigma_rel = 0, dr_only.beam_angle_sigma = 0;
  dr_only.along_sigma = 0;
  const PointNoiseConfig model;
  const std::vector<SubmapSpan> spans = split_into_submaps(survey, survey.nav, SubmapConfig());
  ASSERT_GE(spans.size(), 3u);
  double nees_sum = 0, nees_xy_sum = 0, e2_sum = 0, v_sum = 0;
  long n_dr = 0, n_sonar = 0;
  for (const SubmapSpan& span : spans) {
    Submap m = make_submap(survey, span, survey.nav);
    const Submap t = make_submap(survey, span, *survey.nav_truth);
    ASSERT_EQ(m.cloud.size(), t.cloud.size());
    attach_point_covariances(m, survey, survey.nav, dr_only);
    for (std::size_t i = 0; i < m.cloud.size(); i += 7) {
      const std::size_t k = m.ping_of_point[i];
      if (k == span.anchor_ping) continue;
      const Eigen::Vector3d e = m.cloud.points[i] - t.cloud.points[i];
      const Eigen::Matrix3d& C = m.cloud.sensor_covariances[i];
      nees_sum += nees(e, C);
      nees_xy_sum += e.head<2>().dot(C.topLeftCorner<2, 2>().ldlt().solve(e.head<2>()));
      ++n_dr;
      // Sonar part: the truth-placed sounding against the true seabed, along the vertical.
      const Eigen::Vector3d pw = t.T_world_submap * t.cloud.points[i];
      const double h = sim.terrain.height(pw.x(), pw.y());
      const double dz = pw.z() - h;
      if (std::abs(dz) > 1.0) continue;  // an injected spike
      const Eigen::Isometry3d T_world_vehicle =
          vehicle_pose(interpolate_nav(*survey.nav_truth, survey.pings[k].time));
      const Eigen::Matrix3d Rw = T_world_vehicle.linear();
      const Eigen::Matrix3d Cw =
          Rw * sonar_covariance(T_world_vehicle.inverse() * pw, model) * Rw.transpose();
      const double eps = 0.05;
      const Eigen::Vector3d g(
          -(sim.terrain.height(pw.x() + eps, pw.y()) - sim.terrain.height(pw.x() - eps, pw.y())) /
              (2 * eps),
          -(sim.terrain.height(pw.x(), pw.y() + eps) - sim.terrain.height(pw.x(), pw.y() - eps)) /
              (2 * eps),
          1.0);
      e2_sum += dz * dz;
      v_sum += g.dot(Cw * g);
      ++n_sonar;
    }
  }
  const double nees3 = nees_sum / n_dr / 3, nees2 = nees_xy_sum / n_dr / 2, sonar = e2_sum / v_sum;
  std::cout << GetParam() << ": " << n_dr << " soundings; DR NEES / 3 = " << nees3
            << ", horizontal NEES / 2 = " << nees2 << "; sonar mean dz^2 / predicted = " << sonar
            << " (" << n_sonar << ")\n";
  EXPECT_GT(nees2, 0.5);
  EXPECT_LT(nees2, 2.0);
  EXPECT_GT(nees3, 0.3);  // ship surveys: no depth noise at the surface, one axis near 0
  EXPECT_LT(nees3, 2.0);
  EXPECT_GT(sonar, 0.5);
  EXPECT_LT(sonar, 2.0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, PointNoiseCalibration, ::testing::Values("pockmarks", "pipeline"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace slam
