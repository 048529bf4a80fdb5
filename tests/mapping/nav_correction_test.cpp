#include "mapping/nav_correction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "core/pose.hpp"
#include "sim/dead_reckoning.hpp"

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

// A U-turn between two survey lines: east along y = 0 for 60 s, a 180 deg turn of radius
// 30 m, west along y = 60 for 60 s; 1.5 m/s, nav at 5 Hz.
std::vector<NavSample> u_turn_truth() {
  std::vector<NavSample> nav;
  const double v = 1.5, r = 30, turn_s = kPi * r / v;
  for (int i = 0;; ++i) {
    const double t = 0.2 * i;
    NavSample n = sample(t, 0, 0, 90);
    if (t <= 60) {
      n.x = v * t;
    } else if (t <= 60 + turn_s) {
      const double a = (t - 60) * v / r;  // turned so far, counter-clockwise (to port)
      n.x = 90 + r * std::sin(a), n.y = r - r * std::cos(a);
      n.heading_deg = yaw_to_heading(a);
    } else if (t <= 120 + turn_s) {
      n.x = 90 - v * (t - 60 - turn_s), n.y = 2 * r, n.heading_deg = 270;
    } else {
      break;
    }
    nav.push_back(n);
  }
  return nav;
}

// The correction of a line that takes its DR pose at time `t_anchor` to the true pose there.
SubmapCorrection line_correction(const std::vector<NavSample>& dr,
                                 const std::vector<NavSample>& truth, double t_begin, double t_end,
                                 double t_anchor) {
  const std::size_t mid = static_cast<std::size_t>(std::lround(t_anchor / 0.2));
  auto pose = [](const NavSample& n) {
    return make_pose(n.x, n.y, -n.depth, 0, 0, heading_to_yaw(n.heading_deg));
  };
  SubmapCorrection c;
  c.t_begin = t_begin, c.t_end = t_end;
  c.T_world_submap_dr = pose(dr[mid]);
  c.T_world_submap_opt = pose(truth[mid]);
  return c;
}

double worst_transit_error(const std::vector<NavSample>& out, const std::vector<NavSample>& truth,
                           double t_begin, double t_end) {
  double worst = 0;
  for (std::size_t i = 0; i < out.size(); ++i)
    if (out[i].time > t_begin && out[i].time < t_end)
      worst = std::max(worst, std::hypot(out[i].x - truth[i].x, out[i].y - truth[i].y));
  return worst;
}

// Dead reckoning with a compass deviation (0.4 deg cos(heading) - 0.3 deg sin(heading)) and a
// DVL scale error of 0.5 %, nothing else. Each line's correction is exact at the line's end
// that meets the turn (a rigid correction cannot undo the scale along the line). Through the
// turn the heading error changes sign; re-integrated with the deviation and the scale that
// the solve estimates, the transit follows the true track to millimetres; with the two lines'
// corrections alone it is off by decimetres.
TEST(NavCorrection, TransitsFollowTheTrueTrackWithTheEstimatedDeviationAndScale) {
  const std::vector<NavSample> truth = u_turn_truth();
  DeadReckoningConfig dc;
  dc.heading_bias = dc.heading_bias_walk = dc.velocity_noise = dc.depth_noise = 0;
  dc.heading_noise = 0;
  dc.deviation_cos = 0.4, dc.deviation_sin = -0.3, dc.speed_scale_error = 0.005;
  const std::vector<NavSample> dr = dead_reckon(truth, dc, 1);
  const double turn_end = truth.back().time - 60;
  const std::vector<SubmapCorrection> cs{
      line_correction(dr, truth, 10, 59.8, 59.8),
      line_correction(dr, truth, turn_end + 0.2, turn_end + 50, turn_end + 0.2)};
  // The simulator turns the heading by +dev(heading); the yaw error is then
  // -dev = -(0.4 sin(yaw) - 0.3 cos(yaw)) deg.
  DeadReckoningTerms terms;
  terms.deviation_cos = deg2rad(0.3), terms.deviation_sin = deg2rad(-0.4);
  terms.scale_error = 0.005;
  const double with_terms =
      worst_transit_error(correct_navigation(dr, cs, terms), truth, 59.8, turn_end + 0.2);
  const double without =
      worst_transit_error(correct_navigation(dr, cs), truth, 59.8, turn_end + 0.2);
  EXPECT_LT(with_terms, 0.005);
  EXPECT_GT(without, 0.05);
  std::cout << "worst transit error: " << with_terms << " m with the terms, " << without
            << " m without\n";
  // The samples inside the lines keep their rigid corrections, terms or not.
  const std::vector<NavSample> out = correct_navigation(dr, cs, terms);
  const std::vector<NavSample> rigid = correct_navigation(dr, cs);
  for (std::size_t i = 0; i < out.size(); ++i)
    if (out[i].time <= 59.8 || out[i].time >= turn_end + 0.2) {
      ASSERT_EQ(out[i].x, rigid[i].x) << i;
      ASSERT_EQ(out[i].y, rigid[i].y) << i;
    }
}

// Without the terms a transit is the DR track hung between the two corrected ends: the
// corrected poses at the last sample of one submap and the first of the next are met
// exactly, and a DR that needs no correction is returned as it was.
TEST(NavCorrection, ATransitMeetsBothCorrectedEndsAndLeavesAnUncorrectedTrackAlone) {
  const std::vector<NavSample> truth = u_turn_truth();
  const double turn_end = truth.back().time - 60;
  SubmapCorrection a, b;
  a.t_begin = 0, a.t_end = 59.8, b.t_begin = turn_end + 0.2, b.t_end = turn_end + 60;
  const std::vector<NavSample> same = correct_navigation(truth, {a, b});
  for (std::size_t i = 0; i < truth.size(); ++i) {
    ASSERT_NEAR(same[i].x, truth[i].x, 1e-9) << i;
    ASSERT_NEAR(same[i].y, truth[i].y, 1e-9) << i;
    ASSERT_NEAR(wrap_angle(deg2rad(same[i].heading_deg - truth[i].heading_deg)), 0, 1e-9) << i;
  }
  b.T_world_submap_opt = make_pose(2, -1, 0, 0, 0, 0.01);  // the second line moved
  const std::vector<NavSample> out = correct_navigation(truth, {a, b});
  double jump = 0;  // the largest step between consecutive samples, beyond the true one
  for (std::size_t i = 1; i < out.size(); ++i)
    jump = std::max(jump,
                    std::abs(std::hypot(out[i].x - out[i - 1].x, out[i].y - out[i - 1].y) -
                             std::hypot(truth[i].x - truth[i - 1].x, truth[i].y - truth[i - 1].y)));
  EXPECT_LT(jump, 0.05);  // 2.2 m of misclosure spread over ~63 s
}

// Two consecutive submaps of one line (no transit between them): at each anchor its own
// correction holds, in between the corrected track runs continuously from one to the other,
// and past the line's last anchor the last correction is applied as it is.
TEST(NavCorrection, InsideALineTheCorrectionRunsContinuouslyFromAnchorToAnchor) {
  SubmapCorrection a, b;
  a.t_begin = 0, a.t_end = 9.8, a.t_anchor = 5;
  b.t_begin = 10, b.t_end = 19.8, b.t_anchor = 15, b.continues_previous = true;
  a.T_world_submap_dr = make_pose(10, 0, -40, 0, 0, 0);
  a.T_world_submap_opt = make_pose(10.5, 0.2, -40, 0, 0, 0.002);
  b.T_world_submap_dr = make_pose(30, 0, -40, 0, 0, 0);
  b.T_world_submap_opt = make_pose(30.1, 0.6, -40, 0, 0, -0.001);
  std::vector<NavSample> nav;
  for (int i = 0; i < 100; ++i) nav.push_back(sample(0.2 * i, 2.0 * 0.2 * i, 0, 90));
  const std::vector<NavSample> out = correct_navigation(nav, {a, b});
  auto rigid = [&](const SubmapCorrection& c, const NavSample& n) {
    return Eigen::Vector3d((c.T_world_submap_opt * c.T_world_submap_dr.inverse()) *
                           Eigen::Vector3d(n.x, n.y, -n.depth));
  };
  EXPECT_NEAR(out[25].x, rigid(a, nav[25]).x(), 1e-9);  // t = 5: a's anchor
  EXPECT_NEAR(out[25].y, rigid(a, nav[25]).y(), 1e-9);
  EXPECT_NEAR(out[75].y, rigid(b, nav[75]).y(), 1e-9);  // t = 15: b's anchor
  EXPECT_NEAR(out[95].y, rigid(b, nav[95]).y(), 1e-9);  // past the last anchor: b as it is
  EXPECT_NEAR(out[10].y, rigid(a, nav[10]).y(), 1e-9);  // before the first anchor: a as it is
  // Half-way between the anchors the two corrected positions are averaged: no jump at the
  // boundary, where the rigid corrections differ by 0.4 m across track.
  const Eigen::Vector3d mid = 0.5 * (rigid(a, nav[50]) + rigid(b, nav[50]));
  EXPECT_NEAR(out[50].y, mid.y(), 1e-6);
  double jump = 0;
  for (std::size_t i = 1; i < out.size(); ++i)
    jump = std::max(jump, std::abs(out[i].y - out[i - 1].y));
  EXPECT_LT(jump, 0.02);
  // Without continues_previous the boundary is where one rigid correction gives way to the
  // other.
  b.continues_previous = false;
  const std::vector<NavSample> cut = correct_navigation(nav, {a, b});
  EXPECT_NEAR(cut[49].y, rigid(a, nav[49]).y(), 1e-9);
  EXPECT_NEAR(cut[50].y, rigid(b, nav[50]).y(), 1e-9);
}

}  // namespace
}  // namespace slam
