// register_clouds on synthetic seabed with known truth: recovery per method, 4-DOF,
// determinism across thread counts, degeneracy on a flat seabed, bad inputs.
#include "registration/registration.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "synthetic_seabed.hpp"

namespace slam {
namespace {

using test::pose_error;
using test::sample_seabed;
using test::Seabed;

// Target: world x in [0,60]; source: x in [25,95] in a frame at its centre, so 35 of 70 m
// overlap. The initial guess is the truth perturbed by 1.8 m and about 2.7 degrees.
using Pair = test::CloudPair;

Pair make_pair(unsigned seed, bool four_dof_truth = false, const Seabed& bed = Seabed()) {
  std::mt19937 rng(seed);
  Pair p;
  const double roll = four_dof_truth ? 0 : deg2rad(1.0), pitch = four_dof_truth ? 0 : deg2rad(-1.5);
  p.T_init = make_pose(60, 20, -20, 0, 0, deg2rad(30));
  p.T_true = make_pose(60 + 1.5, 20 - 1.0, -20 + 0.3, roll, pitch, deg2rad(32));
  p.target = sample_seabed(bed, 0, 60, 0, 40, 0.5, 0.05, rng);
  p.source = sample_seabed(bed, 25, 95, 0, 40, 0.5, 0.05, rng, p.T_true);
  return p;
}

double rotation_error_deg(const Vector6d& d) { return rad2deg(d.tail<3>().norm()); }

struct MethodCase {
  std::string method;
  double max_translation_error;  // [m]
  double max_rotation_error;     // [deg]
};

class RecoveryTest : public ::testing::TestWithParam<MethodCase> {};

TEST_P(RecoveryTest, RecoversKnownTransformWithNoiseAndPartialOverlap) {
  const MethodCase c = GetParam();
  const Pair p = make_pair(7);
  RegistrationSettings s;
  ASSERT_TRUE(parse_enum(c.method, &s.method)) << c.method;
  s.max_correspondence_distance = 3.0;
  s.max_iterations = 100;
  const RegistrationResult r = register_clouds(p.target, p.source, p.T_init, s);
  ASSERT_TRUE(r.converged) << r.failure;
  const Vector6d e = pose_error(p.T_true, r.T_target_source);
  EXPECT_LT(e.head<3>().norm(), c.max_translation_error) << e.transpose();
  EXPECT_LT(rotation_error_deg(e), c.max_rotation_error) << e.transpose();
  // The error is plausible under the reported covariance (chi^2, 6 dof, 99.9%: 22.5).
  EXPECT_LT(e.dot(r.covariance.inverse() * e), 22.5) << e.transpose();
  EXPECT_GT(r.inlier_ratio, 0.3);
  EXPECT_LT(r.inlier_ratio, 0.7);
  EXPECT_LT(r.rms_distance, 0.6);
  EXPECT_TRUE(r.failure.empty());
  EXPECT_TRUE(r.degenerate_directions.empty());
  EXPECT_TRUE(r.covariance.allFinite());
  EXPECT_GT(r.time_s, 0);
}

INSTANTIATE_TEST_SUITE_P(Methods, RecoveryTest,
                         ::testing::Values(MethodCase{"gicp", 0.08, 0.05},
                                           MethodCase{"point-to-plane", 0.08, 0.05},
                                           MethodCase{"picp", 0.08, 0.05},
                                           MethodCase{"semi-picp", 0.08, 0.05},
                                           MethodCase{"ndt", 0.12, 0.15}),
                         [](const auto& info) {
                           std::string n = info.param.method;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

TEST(Registration, PointToPointIcpRecoversFromSmallOffsetOnRoughSeabed) {
  // Point-to-point ICP slides on gentle terrain (sampling bias); on sand waves it holds.
  Seabed rough;
  rough.ripple = 0.8;
  Pair p = make_pair(11, false, rough);
  p.T_init = p.T_true * make_pose(0.3, -0.2, 0.1, 0, 0, deg2rad(0.3));
  RegistrationSettings s;
  s.method = RegistrationMethod::kIcp;
  s.max_correspondence_distance = 1.5;
  s.max_iterations = 200;
  const RegistrationResult r = register_clouds(p.target, p.source, p.T_init, s);
  ASSERT_TRUE(r.converged) << r.failure;
  const Vector6d e = pose_error(p.T_true, r.T_target_source);
  EXPECT_LT(e.head<3>().norm(), 0.2) << e.transpose();
  EXPECT_LT(rotation_error_deg(e), 0.2);
}

TEST(Registration, PicpUsesSensorCovariances) {
  Pair p = make_pair(13);
  // Sensor model: 5 cm isotropic, as simulated.
  p.target.sensor_covariances.assign(p.target.size(), 0.05 * 0.05 * Eigen::Matrix3d::Identity());
  p.source.sensor_covariances.assign(p.source.size(), 0.05 * 0.05 * Eigen::Matrix3d::Identity());
  RegistrationSettings s;
  s.method = RegistrationMethod::kPicp;
  s.max_correspondence_distance = 3.0;
  const RegistrationResult r = register_clouds(p.target, p.source, p.T_init, s);
  ASSERT_TRUE(r.converged) << r.failure;
  const Vector6d e = pose_error(p.T_true, r.T_target_source);
  EXPECT_LT(e.head<3>().norm(), 0.08) << e.transpose();
  EXPECT_LT(rotation_error_deg(e), 0.1);
  // Whitened by the sensor model, the point-to-plane residuals are ~unit.
  EXPECT_GT(r.final_error, 0.5);
  EXPECT_LT(r.final_error, 1.5);
}

TEST(Registration, GicpFourDofKeepsRollPitchAndRecoversTheRest) {
  const Pair p = make_pair(3, /*four_dof_truth=*/true);
  RegistrationSettings s;
  s.four_dof = true;
  s.max_correspondence_distance = 3.0;
  const RegistrationResult r = register_clouds(p.target, p.source, p.T_init, s);
  ASSERT_TRUE(r.converged) << r.failure;
  const Vector6d e = pose_error(p.T_true, r.T_target_source);
  EXPECT_LT(e.head<3>().norm(), 0.12) << e.transpose();  // at the target origin, 60 m away
  EXPECT_LT(rotation_error_deg(e), 0.15);
  EXPECT_LT(test::nees4(e, r.covariance), 18.5);  // chi^2, 4 dof, 99.9%
  const Vector6d v = pose_vector(r.T_target_source);
  EXPECT_NEAR(v[3], 0.0, 1e-12);
  EXPECT_NEAR(v[4], 0.0, 1e-12);
  // Unestimated roll and pitch carry a large variance.
  EXPECT_GT(r.covariance(3, 3), 1e-3);
  EXPECT_GT(r.covariance(4, 4), 1e-3);
}

TEST(Registration, GicpWithTrimmingAndRobustKernelIgnoresOutliers) {
  Pair p = make_pair(5);
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> ux(-35, 35), uy(-20, 20), uz(-3, 3);
  for (int i = 0; i < 1500; ++i) p.source.points.emplace_back(ux(rng), uy(rng), uz(rng));
  RegistrationSettings s;
  s.max_correspondence_distance = 3.0;
  s.trim_fraction = 0.8;
  s.robust_kernel = RobustKernel::kCauchy;
  const RegistrationResult r = register_clouds(p.target, p.source, p.T_init, s);
  ASSERT_TRUE(r.converged) << r.failure;
  const Vector6d e = pose_error(p.T_true, r.T_target_source);
  EXPECT_LT(e.head<3>().norm(), 0.08) << e.transpose();
  EXPECT_LT(rotation_error_deg(e), 0.15);
}

TEST(Registration, VoxelDownsamplingStillRecovers) {
  const Pair p = make_pair(8);
  RegistrationSettings s;
  s.max_correspondence_distance = 3.0;
  s.voxel_size = 1.0;
  const RegistrationResult r = register_clouds(p.target, p.source, p.T_init, s);
  ASSERT_TRUE(r.converged) << r.failure;
  EXPECT_LT(r.source_points, p.source.size() / 2);
  const Vector6d e = pose_error(p.T_true, r.T_target_source);
  EXPECT_LT(e.head<3>().norm(), 0.2) << e.transpose();
  EXPECT_LT(rotation_error_deg(e), 0.25);
  EXPECT_LT(e.dot(r.covariance.inverse() * e), 22.5);
}

TEST(Registration, IdenticalResultsForAnyThreadCount) {
  const Pair p = make_pair(21);
  RegistrationSettings s;
  s.max_correspondence_distance = 3.0;
  s.num_threads = 1;
  const RegistrationResult r1 = register_clouds(p.target, p.source, p.T_init, s);
  s.num_threads = 2;
  const RegistrationResult r2 = register_clouds(p.target, p.source, p.T_init, s);
  s.num_threads = 3;
  const RegistrationResult r3 = register_clouds(p.target, p.source, p.T_init, s);
  ASSERT_TRUE(r1.converged);
  EXPECT_EQ(r1.iterations, r2.iterations);
  EXPECT_TRUE(r1.T_target_source.matrix() == r2.T_target_source.matrix());
  EXPECT_TRUE(r1.T_target_source.matrix() == r3.T_target_source.matrix());
  EXPECT_TRUE(r1.covariance == r3.covariance);
}

TEST(Registration, FlatSeabedIsReportedDegenerateInXYAndYaw) {
  Seabed flat;
  flat.flat = true;
  Pair p = make_pair(4, false, flat);
  RegistrationSettings s;
  s.max_correspondence_distance = 3.0;
  const RegistrationResult r = register_clouds(p.target, p.source, p.T_init, s);
  ASSERT_TRUE(r.converged) << r.failure;
  ASSERT_EQ(r.degenerate_directions.size(), 3u);
  for (const Vector6d& d : r.degenerate_directions) {
    // Degenerate directions lie in span{x, y, yaw}: no z, roll or pitch component.
    EXPECT_LT(std::abs(d[2]), 1e-2) << d.transpose();
    EXPECT_LT(std::abs(d[3]), 1e-2) << d.transpose();
    EXPECT_LT(std::abs(d[4]), 1e-2) << d.transpose();
  }
  // Honest: x, y and yaw get the large "unknown" variance, z, roll, pitch stay tight.
  EXPECT_GE(r.covariance(0, 0), 1.0);
  EXPECT_GE(r.covariance(1, 1), 1.0);
  EXPECT_GT(r.covariance(5, 5), deg2rad(1.0) * deg2rad(1.0));
  EXPECT_LT(r.covariance(2, 2), 1e-2);
  EXPECT_LT(r.covariance(3, 3), deg2rad(0.1) * deg2rad(0.1));
  EXPECT_LT(r.covariance(4, 4), deg2rad(0.1) * deg2rad(0.1));
  // The well-constrained part is right: the plane z = 0 maps onto itself.
  const Vector6d e = pose_error(p.T_true, r.T_target_source);
  EXPECT_LT(std::abs(e[2]), 0.05);  // z of the error at the target origin (on the plane)
  const Eigen::Vector3d n =
      r.T_target_source.linear() * (p.T_true.linear().transpose() * Eigen::Vector3d::UnitZ());
  EXPECT_GT(n.z(), std::cos(deg2rad(0.05)));
}

// --- bad inputs: a clear failed result, never a crash ---

RegistrationResult try_register(const PointCloud& t, const PointCloud& s,
                                const RegistrationSettings& settings = {}) {
  return register_clouds(t, s, Eigen::Isometry3d::Identity(), settings);
}

TEST(RegistrationBadInput, EmptyClouds) {
  const Pair p = make_pair(1);
  RegistrationResult r = try_register(PointCloud(), p.source);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.failure, "target cloud is empty");
  r = try_register(p.target, PointCloud());
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.failure, "source cloud is empty");
}

TEST(RegistrationBadInput, NonFinitePoints) {
  Pair p = make_pair(1);
  p.source.points[17].y() = std::numeric_limits<double>::quiet_NaN();
  RegistrationResult r = try_register(p.target, p.source);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.failure, "source cloud has a non-finite point (index 17)");
  p.target.points[3].x() = std::numeric_limits<double>::infinity();
  r = try_register(p.target, p.source);
  EXPECT_EQ(r.failure, "target cloud has a non-finite point (index 3)");
}

TEST(RegistrationBadInput, TooFewPoints) {
  const Pair p = make_pair(1);
  PointCloud few;
  few.points.assign(p.source.points.begin(), p.source.points.begin() + 5);
  const RegistrationResult r = try_register(p.target, few);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.status, RegistrationStatus::kTooFewPoints);
  EXPECT_EQ(r.failure, "too few points (target " + std::to_string(p.target.size()) +
                           ", source 5, minimum 10)");
}

TEST(RegistrationBadInput, ZeroOverlap) {
  const Pair p = make_pair(1);
  for (const char* m : {"icp", "point-to-plane", "gicp", "ndt", "picp", "semi-picp"}) {
    RegistrationSettings s;
    ASSERT_TRUE(parse_enum(m, &s.method)) << m;
    const Eigen::Isometry3d far = make_pose(1000, 0, 0, 0, 0, 0);
    const RegistrationResult r = register_clouds(p.target, p.source, far, s);
    EXPECT_FALSE(r.converged) << m;
    EXPECT_EQ(r.status, RegistrationStatus::kNoOverlap) << m;
    EXPECT_EQ(r.failure, "no correspondences within 2 m: the clouds do not overlap at this guess");
    EXPECT_TRUE(r.T_target_source.isApprox(far));
  }
}

TEST(RegistrationBadInput, UnknownMethodAndBadSettings) {
  const Pair p = make_pair(1);
  RegistrationSettings s;
  // Names are parsed at the edge (the configuration loader refuses them, listing the
  // allowed ones: tests/hostile); here only the names' round trip.
  RegistrationMethod m = RegistrationMethod::kGicp;
  EXPECT_FALSE(parse_enum("magic", &m));
  EXPECT_EQ(m, RegistrationMethod::kGicp);
  for (const std::string& name : registration_methods()) {
    ASSERT_TRUE(parse_enum(name, &m)) << name;
    EXPECT_EQ(enum_name(m), name);
  }
  RobustKernel k = RobustKernel::kNone;
  EXPECT_FALSE(parse_enum("tukey", &k));
  EXPECT_TRUE(parse_enum("geman-mcclure", &k));
  EXPECT_EQ(k, RobustKernel::kGemanMcClure);
  s.trim_fraction = 0;
  const RegistrationResult r = try_register(p.target, p.source, s);
  EXPECT_EQ(r.failure, "trim_fraction must be in (0, 1]");
  EXPECT_EQ(r.status, RegistrationStatus::kInvalidInput);
  EXPECT_STREQ(registration_status_name(r.status), "invalid-input");
}

}  // namespace
}  // namespace slam

namespace slam {
namespace {

TEST(RegistrationBaselines, PclMethodsRunOnlyInPclBuilds) {
  const Pair p = make_pair(2);
  RegistrationSettings s;
  s.method = RegistrationMethod::kPclGicp;
  s.max_correspondence_distance = 3.0;
  const auto methods = registration_methods();
  const bool built = std::find(methods.begin(), methods.end(), "pcl-gicp") != methods.end();
  const RegistrationResult r = register_clouds(p.target, p.source, p.T_init, s);
  if (built) {
    EXPECT_TRUE(r.T_target_source.matrix().allFinite());
    EXPECT_GT(r.time_s, 0);
    // Scored on our terms (nearest neighbours within the correspondence distance), so the
    // pipeline's inlier and residual checks can judge the baseline like our methods.
    EXPECT_GT(r.inlier_ratio, 0.3);
    EXPECT_LE(r.inlier_ratio, 1.0);
    EXPECT_GT(r.num_inliers, 0u);
    EXPECT_GT(r.rms_distance, 0);
    EXPECT_LT(r.rms_distance, s.max_correspondence_distance);
  } else {
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.failure, "method 'pcl-gicp' needs a build with BATHYSLAM_WITH_PCL=ON");
  }
}

}  // namespace
}  // namespace slam
