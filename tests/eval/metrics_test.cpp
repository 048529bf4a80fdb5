#include <gtest/gtest.h>

#include <cmath>

#include "config/config_yaml.hpp"
#include "core/error.hpp"
#include "core/pose.hpp"
#include "eval/consistency.hpp"
#include "eval/map_metrics.hpp"
#include "eval/trajectory_error.hpp"

namespace slam {
namespace {

std::vector<Eigen::Vector3d> grid(double dz, double step = 0.25) {
  std::vector<Eigen::Vector3d> p;
  for (double x = 0; x < 20; x += step)
    for (double y = 0; y < 20; y += step) p.emplace_back(x, y, -30 + dz);
  return p;
}

TEST(Consistency, IdenticalSubmapsAreConsistent) {
  const auto r = consistency_error({grid(0), grid(0)}, {});
  EXPECT_GT(r.cells, 300);
  EXPECT_NEAR(r.rms, 0, 1e-9);
}

TEST(Consistency, VerticalOffsetIsMeasured) {
  const auto r = consistency_error({grid(0), grid(0.3)}, {});
  EXPECT_NEAR(r.rms, 0.3, 1e-5);
  EXPECT_NEAR(r.max, 0.3, 1e-5);
}

TEST(Consistency, OnlyCellsSeenTwiceCount) {
  auto a = grid(0);
  std::vector<Eigen::Vector3d> b;
  for (const auto& p : grid(0.5))
    if (p.x() < 5) b.push_back(p);
  const auto r = consistency_error({a, b}, {});
  EXPECT_NEAR(r.cells, 5 * 20, 1);
  EXPECT_NEAR(r.rms, 0.5, 1e-5);
  // A single submap has no cell covered twice.
  EXPECT_EQ(consistency_error({a}, {}).cells, 0);
}

TEST(Consistency, IsDeterministic) {
  auto a = grid(0.1, 0.37), b = grid(-0.2, 0.41);
  const auto r1 = consistency_error({a, b}, {});
  const auto r2 = consistency_error({a, b}, {});
  EXPECT_EQ(r1.rms, r2.rms);
}

// Sparse soundings (1.3 m spacing), two aligned submaps sampled at different places: the
// point metric reports the spacing, the surface metric the (zero) misalignment; a vertical
// offset shows in both.
std::vector<Eigen::Vector3d> sloped(double x0, double dz, double step = 1.3) {
  std::vector<Eigen::Vector3d> p;
  for (double x = x0; x < 30; x += step)
    for (double y = x0; y < 30; y += step) p.emplace_back(x, y, -30 + 0.2 * x + dz);
  return p;
}

TEST(Consistency, SurfaceModeRemovesTheSamplingFloor) {
  ConsistencyConfig point, surface;
  surface.mode = ConsistencyConfig::Mode::kSurface;
  const auto a = sloped(0, 0), b = sloped(0.65, 0);
  const double floor_point = consistency_error({a, b}, point).rms;
  const double floor_surface = consistency_error({a, b}, surface).rms;
  EXPECT_GT(floor_point, 0.4);  // half the spacing, diagonally
  EXPECT_LT(floor_surface, 1e-4);
  // A 0.3 m vertical offset: 0.3 * cos(slope) from the plane.
  const double off = consistency_error({a, sloped(0.65, 0.3)}, surface).rms;
  EXPECT_NEAR(off, 0.3 / std::sqrt(1 + 0.04), 1e-3);
  EXPECT_EQ(off, consistency_error({a, sloped(0.65, 0.3)}, surface).rms);  // deterministic
}

TEST(Consistency, UnknownModeIsAConfigError) {
  // The mode is parsed at load (the allowed names in the error); the cell size checked here.
  try {
    load_pipeline_config("", {"evaluation.mode=volume"});
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("allowed: point, surface"), std::string::npos) << e.what();
  }
  EXPECT_EQ(load_pipeline_config("", {"evaluation.mode=surface"}).evaluation.mode,
            ConsistencyConfig::Mode::kSurface);
  ConsistencyConfig c;
  c.cell_size = 0;
  EXPECT_THROW(validate(c, "evaluation."), ConfigError);
  c.cell_size = 1;
  EXPECT_NO_THROW(validate(c, "evaluation."));
}

// Points built when a map is scored (MapPlacement::make_points, one submap in memory at a
// time) give exactly the numbers of points held up front, each submap built once per map.
TEST(SurveyMapMetrics, PointsBuiltOnDemandScoreAsPointsHeld) {
  const std::vector<NavSample> nav = {{0.0, 0, 0, 0, 0, 0, 0}, {10.0, 20, 0, 0, 0, 0, 0}};
  const std::vector<std::vector<Eigen::Vector3d>> dr_pts = {grid(0), grid(0.3)};
  const std::vector<std::vector<Eigen::Vector3d>> opt_pts = {grid(0), grid(0.05)};
  auto held = [&](const std::vector<std::vector<Eigen::Vector3d>>& pts) {
    MapPlacement m;
    m.points = pts;
    m.anchors = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)};
    m.nav = &nav;
    return m;
  };
  int builds = 0;
  auto built = [&](const std::vector<std::vector<Eigen::Vector3d>>& pts) {
    MapPlacement m = held({});
    m.make_points = [&builds, &pts](std::size_t s) {
      ++builds;
      return pts[s];
    };
    return m;
  };
  const auto seabed = [](double, double) { return -30.0; };
  const SurveyMapMetrics a = evaluate_survey_maps(held(dr_pts), held(opt_pts), nullptr, {}, seabed);
  const SurveyMapMetrics b =
      evaluate_survey_maps(built(dr_pts), built(opt_pts), nullptr, {}, seabed);
  EXPECT_EQ(builds, 4);  // 2 submaps x 2 maps
  EXPECT_NEAR(a.dr.consistency.rms, 0.3, 1e-5);
  EXPECT_NEAR(a.evaluated.consistency.rms, 0.05, 1e-5);
  EXPECT_EQ(a.dr.consistency.rms, b.dr.consistency.rms);
  EXPECT_EQ(a.evaluated.consistency.rms, b.evaluated.consistency.rms);
  EXPECT_EQ(a.dr.consistency.cells, b.dr.consistency.cells);
  EXPECT_EQ(a.dr.height.rms, b.dr.height.rms);
  EXPECT_EQ(a.evaluated.height.count, b.evaluated.height.count);
  EXPECT_GT(b.evaluated.height.count, 0u);
}

TEST(TrajectoryError, RigidMotionIsAlignedAway) {
  std::vector<Eigen::Vector3d> truth, est;
  const Eigen::Isometry3d T = make_pose(12, -5, 0.7, 0, 0, 0.3);
  for (int i = 0; i < 50; ++i) {
    truth.emplace_back(i * 3.0, std::sin(i * 0.3) * 20, -40 + 0.1 * i);
    est.push_back(T * truth.back());
  }
  const TrajectoryError e = trajectory_error(est, truth);
  EXPECT_NEAR(e.ate_rms, 0, 1e-9);
  EXPECT_GT(e.ate_rms_unaligned, 5);
  // A non-rigid error survives the alignment.
  est[10].x() += 2;
  EXPECT_GT(trajectory_error(est, truth).ate_rms, 0.2);
}

}  // namespace
}  // namespace slam
