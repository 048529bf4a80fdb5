#include "mapping/nav_correction.hpp"

#include <gtest/gtest.h>

#include "core/pose.hpp"

namespace slam {
namespace {

NavSample sample(double t, double x, double y, double heading) {
  NavSample n;
  n.time = t, n.x = x, n.y = y, n.depth = 40, n.heading_deg = heading;
  return n;
}

// Rotation by yaw about a world point p: moves nothing at p.
Eigen::Isometry3d rotation_about(const Eigen::Vector3d& p, double yaw_deg) {
  return Eigen::Translation3d(p) * make_pose(0, 0, 0, 0, 0, deg2rad(yaw_deg)) *
         Eigen::Translation3d(-p);
}

TEST(NavCorrection, InsideASubmapItsRigidCorrectionIsApplied) {
  SubmapCorrection c;
  c.t_begin = 0, c.t_end = 10;
  c.T_world_submap_dr = make_pose(100, 50, -40, 0, 0, 0.3);
  c.T_world_submap_opt = make_pose(103, 48, -40, 0, 0, 0.32);
  const std::vector<NavSample> nav{sample(5, 120, 60, 10)};
  const NavSample out = correct_navigation(nav, {c})[0];
  const Eigen::Isometry3d C = c.T_world_submap_opt * c.T_world_submap_dr.inverse();
  const Eigen::Vector3d expect = C * Eigen::Vector3d(120, 60, -40);
  EXPECT_NEAR(out.x, expect.x(), 1e-9);
  EXPECT_NEAR(out.y, expect.y(), 1e-9);
  EXPECT_NEAR(out.depth, 40, 1e-9);
  EXPECT_NEAR(wrap_angle(deg2rad(out.heading_deg - 10) + 0.02), 0.0,
              1e-9);  // yaw +0.02 rad = heading -1.15 deg
}

// A transit sample far from the world origin between a submap left as it was and one
// rotated by 4 deg about that very sample: both corrections leave the sample where it is,
// so its corrected position must not move. Blending the corrections themselves (rotation
// about the origin, 1.4 km away) would move it by ~0.85 m.
TEST(NavCorrection, BetweenSubmapsTheCorrectedPosesAreBlendedAtTheVehicle) {
  const Eigen::Vector3d p(1000, 1000, -40);
  SubmapCorrection a, b;
  a.t_begin = 0, a.t_end = 10;
  b.t_begin = 20, b.t_end = 30;
  a.T_world_submap_dr = a.T_world_submap_opt = make_pose(990, 1000, -40, 0, 0, 0);
  b.T_world_submap_dr = make_pose(1010, 1000, -40, 0, 0, 0);
  b.T_world_submap_opt = rotation_about(p, 4.0) * b.T_world_submap_dr;
  const std::vector<NavSample> nav{sample(15, p.x(), p.y(), 90), sample(17.5, p.x(), p.y(), 90)};
  const std::vector<NavSample> out = correct_navigation(nav, {a, b});
  for (const NavSample& n : out) {
    EXPECT_NEAR(n.x, p.x(), 1e-6);
    EXPECT_NEAR(n.y, p.y(), 1e-6);
  }
  // The heading turns with the blend: half-way 2 deg, three quarters 3 deg (yaw is
  // counter-clockwise, heading clockwise).
  EXPECT_NEAR(out[0].heading_deg, 88.0, 1e-6);
  EXPECT_NEAR(out[1].heading_deg, 87.0, 1e-6);
}

}  // namespace
}  // namespace slam
