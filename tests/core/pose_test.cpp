#include "core/pose.hpp"

#include <gtest/gtest.h>

#include "core/survey.hpp"

namespace slam {
namespace {

TEST(Pose, HeadingYawRoundTrip) {
  for (double h : {0.0, 45.0, 90.0, 179.0, 181.0, 270.0, 359.5}) {
    EXPECT_NEAR(yaw_to_heading(heading_to_yaw(h)), h, 1e-9) << h;
  }
  EXPECT_NEAR(heading_to_yaw(0), kPi / 2, 1e-12);  // north is +y
  EXPECT_NEAR(heading_to_yaw(90), 0, 1e-12);       // east is +x
}

TEST(Pose, SoundingFollowsTheInterchangeFormula) {
  // east = x + along sin h + across cos h; north = y + along cos h - across sin h;
  // z = -(vehicle depth + depth).
  const NavSample n{0, 100, 200, 30, 33.0, 0, 0};
  const Beam b{0, 4.0f, -7.0f, 50.0f, 0};
  const Eigen::Vector3d p = vehicle_pose(n) * beam_point(b);
  const double h = deg2rad(33.0);
  EXPECT_NEAR(p.x(), 100 + 4 * std::sin(h) + -7 * std::cos(h), 1e-9);
  EXPECT_NEAR(p.y(), 200 + 4 * std::cos(h) - -7 * std::sin(h), 1e-9);
  EXPECT_NEAR(p.z(), -(30 + 50), 1e-9);
}

TEST(Pose, RpyRoundTripAndSe3Update) {
  const Eigen::Isometry3d T = make_pose(1, 2, 3, 0.1, -0.2, 2.5);
  const Vector6d v = pose_vector(T);
  EXPECT_NEAR(v[3], 0.1, 1e-12);
  EXPECT_NEAR(v[4], -0.2, 1e-12);
  EXPECT_NEAR(v[5], 2.5, 1e-12);
  Vector6d d;
  d << 0.1, 0.2, 0.3, 0.01, 0.02, 0.03;
  const Eigen::Isometry3d U = se3_left_update(T, d);
  // Left update: U = [exp(phi), rho] * T.
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.linear() = so3_exp(d.tail<3>());
  D.translation() = d.head<3>();
  EXPECT_TRUE((D * T).matrix().isApprox(U.matrix(), 1e-12));
  EXPECT_TRUE(so3_log(so3_exp(d.tail<3>())).isApprox(d.tail<3>(), 1e-12));
}

TEST(Survey, InterpolatesHeadingAcrossNorth) {
  std::vector<NavSample> nav{{0, 0, 0, 0, 350, 0, 0}, {10, 10, 0, 0, 10, 0, 0}};
  const NavSample m = interpolate_nav(nav, 5);
  EXPECT_NEAR(m.heading_deg, 0.0, 1e-9);
  EXPECT_NEAR(m.x, 5, 1e-12);
  const NavSample q = interpolate_nav(nav, 7.5);
  EXPECT_NEAR(q.heading_deg, 5.0, 1e-9);
}

TEST(Pose, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi / 2 - 2 * kPi), -kPi / 2, 1e-12);
}

}  // namespace
}  // namespace slam
