// Prepare once, align many: registrations on PreparedClouds give exactly register_clouds'
// answer, also when the clouds are reused, for every method; surfaces are kept between
// registrations; a cloud prepared with another voxel size is refused; and the reused answer
// is still the truth.
#include "registration/prepared_cloud.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "registration/registration.hpp"
#include "synthetic_seabed.hpp"

namespace slam {
namespace {

using Pair = test::CloudPair;
using test::pose_error;

Pair make_pair(unsigned seed) {
  std::mt19937 rng(seed);
  Pair p;
  p.T_init = make_pose(60, 20, -20, 0, 0, deg2rad(30));
  p.T_true = make_pose(61.2, 19.1, -19.8, deg2rad(0.5), deg2rad(-0.8), deg2rad(31.5));
  const test::Seabed bed;
  p.target = test::sample_seabed(bed, 0, 60, 0, 40, 0.5, 0.05, rng);
  p.source = test::sample_seabed(bed, 25, 95, 0, 40, 0.5, 0.05, rng, p.T_true);
  return p;
}

void expect_same(const RegistrationResult& a, const RegistrationResult& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.num_inliers, b.num_inliers);
  EXPECT_TRUE(a.T_target_source.matrix() == b.T_target_source.matrix())
      << a.T_target_source.matrix() << "\nvs\n"
      << b.T_target_source.matrix();
  EXPECT_TRUE(a.covariance == b.covariance);
  EXPECT_EQ(a.final_error, b.final_error);
  EXPECT_EQ(a.source_points, b.source_points);
}

class PreparedMethods : public ::testing::TestWithParam<std::string> {};

TEST_P(PreparedMethods, SameAnswerFreshOrReusedAndNearTheTruth) {
  const Pair p = make_pair(11);
  RegistrationSettings s;
  ASSERT_TRUE(parse_enum(GetParam(), &s.method));
  s.max_correspondence_distance = 3.0;
  s.max_iterations = 100;
  s.voxel_size = 0.6;
  const RegistrationResult fresh = register_clouds(p.target, p.source, p.T_init, s);
  PreparedCloud target(p.target, s.voxel_size), source(p.source, s.voxel_size);
  // From a different start first, so that the reused clouds carry surfaces of another pose.
  Eigen::Isometry3d other = p.T_init;
  other.pretranslate(Eigen::Vector3d(0.8, -0.6, 0));
  register_prepared(target, source, other, s);
  const RegistrationResult reused = register_prepared(target, source, p.T_init, s);
  expect_same(fresh, reused);
  // Point-to-point ICP stalls on this smooth seabed from this start (2.1 m off: the reason
  // the pipeline uses gicp); its answer is checked for sameness only.
  if (s.method == RegistrationMethod::kIcp) return;
  ASSERT_TRUE(reused.converged) << reused.failure;
  const Vector6d e = pose_error(p.T_true, reused.T_target_source);
  EXPECT_LT(e.head<3>().norm(), 0.3) << e.transpose();
}

INSTANTIATE_TEST_SUITE_P(AllMethods, PreparedMethods,
                         ::testing::Values("icp", "point-to-plane", "gicp", "ndt", "picp",
                                           "semi-picp"));

TEST(PreparedCloud, DownsamplesOnceAndKeepsSurfacesBetweenRegistrations) {
  const Pair p = make_pair(3);
  RegistrationSettings s;  // gicp, block surfaces with the edge from the data
  s.max_correspondence_distance = 3.0;
  s.voxel_size = 0.6;
  PreparedCloud target(p.target, s.voxel_size), source(p.source, s.voxel_size);
  EXPECT_EQ(target.input_size(), p.target.size());
  EXPECT_LT(target.size(), p.target.size());
  EXPECT_EQ(target.size(), voxel_downsample(p.target, s.voxel_size).size());
  const RegistrationResult first = register_prepared(target, source, p.T_init, s);
  ASSERT_TRUE(first.converged) << first.failure;
  // Target: one model of its own parameters; source: one with the target's block edge.
  EXPECT_EQ(target.num_surface_models(), 1u);
  EXPECT_EQ(source.num_surface_models(), 1u);
  SurfaceParams tp;
  tp.num_neighbors = s.num_neighbors;
  tp.plane_epsilon = s.plane_epsilon;
  tp.voxel = s.surface_voxel;
  tp.support_floor = s.surface_support_floor;
  const std::size_t computed = target.surfaces(tp).computed();
  EXPECT_GT(computed, 0u);
  // The same registration again computes no new target surface: all were kept.
  const RegistrationResult second = register_prepared(target, source, p.T_init, s);
  expect_same(first, second);
  EXPECT_EQ(target.surfaces(tp).computed(), computed);
  EXPECT_EQ(target.num_surface_models(), 1u);
  // Other surface parameters get their own model (NDT's cells), leaving the first intact.
  RegistrationSettings ndt = s;
  ndt.method = RegistrationMethod::kNdt;
  register_prepared(target, source, p.T_init, ndt);
  EXPECT_EQ(target.num_surface_models(), 2u);
  EXPECT_EQ(target.surfaces(tp).computed(), computed);
}

TEST(PreparedCloud, AnotherVoxelSizeIsRefusedNamingBoth) {
  const Pair p = make_pair(5);
  RegistrationSettings s;
  s.voxel_size = 0.5;
  PreparedCloud target(p.target, 0.8), source(p.source, 0.5);
  const RegistrationResult r = register_prepared(target, source, p.T_init, s);
  EXPECT_EQ(r.status, RegistrationStatus::kInvalidInput);
  EXPECT_NE(r.failure.find("0.8"), std::string::npos) << r.failure;
  EXPECT_NE(r.failure.find("0.5"), std::string::npos) << r.failure;
  EXPECT_TRUE(r.T_target_source.isApprox(p.T_init));
}

TEST(PreparedCloud, NonFiniteInputIsRefusedWithItsIndex) {
  Pair p = make_pair(5);
  p.source.points[17].y() = std::numeric_limits<double>::quiet_NaN();
  RegistrationSettings s;
  s.voxel_size = 0.5;
  PreparedCloud target(p.target, 0.5), source(p.source, 0.5);
  EXPECT_EQ(source.first_non_finite(), 17);
  EXPECT_EQ(source.size(), 0u);  // not downsampled
  const RegistrationResult r = register_prepared(target, source, p.T_init, s);
  EXPECT_EQ(r.status, RegistrationStatus::kInvalidInput);
  EXPECT_NE(r.failure.find("source cloud has a non-finite point (index 17)"), std::string::npos)
      << r.failure;
}

}  // namespace
}  // namespace slam
