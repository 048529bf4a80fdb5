// Factors from registrations: the checks' verdicts (codes and their order) and the transport
// of the registration's left-perturbation covariance into the graph's right error.
#include "pipeline/factor_builder.hpp"

#include <gtest/gtest.h>

#include <random>

#include "posegraph/information.hpp"
#include "posegraph/pose_graph.hpp"

namespace slam {
namespace {

RegistrationResult good_result(const Eigen::Isometry3d& T) {
  RegistrationResult r;
  r.converged = true;
  r.status = RegistrationStatus::kConverged;
  r.T_target_source = T;
  r.inlier_ratio = 0.6;
  r.rms_distance = 0.1;
  Vector6d sigma;
  sigma << 0.05, 0.08, 0.02, 0.001, 0.002, 0.004;
  r.covariance = sigma.cwiseAbs2().asDiagonal();
  r.covariance(0, 5) = r.covariance(5, 0) = 0.5 * 0.05 * 0.004;  // correlated x and yaw
  return r;
}

TEST(CheckRegistration, VerdictCodesInOrder) {
  const Eigen::Isometry3d T = make_pose(10, -4, 0.5, 0, 0, 0.2);
  ValidationConfig c;
  EXPECT_TRUE(check_registration(good_result(T), T, 1.0, c).passed());

  RegistrationResult r = good_result(T);
  r.converged = false;
  r.failure = "no convergence in 50 iterations";
  Check k = check_registration(r, T, 1.0, c);
  EXPECT_EQ(k.verdict, Verdict::kNoConvergence);
  EXPECT_NE(k.message.find("no convergence in 50"), std::string::npos);

  r = good_result(T);
  r.inlier_ratio = 0.1;
  r.rms_distance = 5;  // also fails, later in the order: the first failure is reported
  EXPECT_EQ(check_registration(r, T, 1.0, c).verdict, Verdict::kFewInliers);
  // The inlier bound scales with the footprint overlap (floor 5 %).
  EXPECT_TRUE(check_registration(good_result(T), T, 0.5, c).passed());
  r.rms_distance = 0.1;
  EXPECT_EQ(check_registration(r, T, 0.2, c).verdict, Verdict::kAccepted);

  r = good_result(T);
  r.rms_distance = c.max_rms_distance + 0.01;
  EXPECT_EQ(check_registration(r, T, 1.0, c).verdict, Verdict::kHighRms);

  const Eigen::Isometry3d far = make_pose(0, c.max_translation_jump + 1, 0, 0, 0, 0) * T;
  EXPECT_EQ(check_registration(good_result(far), T, 1.0, c).verdict, Verdict::kTranslationJump);
  const Eigen::Isometry3d turned = T * make_pose(0, 0, 0, 0, 0, deg2rad(c.max_rotation_jump + 1));
  EXPECT_EQ(check_registration(good_result(turned), T, 1.0, c).verdict, Verdict::kRotationJump);
  EXPECT_TRUE(is_jump(Verdict::kRotationJump));
  EXPECT_FALSE(is_jump(Verdict::kHighRms));

  r = good_result(T);
  r.covariance(2, 2) = std::nan("");
  EXPECT_EQ(check_registration(r, T, 1.0, c).verdict, Verdict::kNonFinite);
  EXPECT_STREQ(verdict_name(Verdict::kBasinMismatch), "basin-mismatch");
}

TEST(FactorCovariance, ScaledAndFloored) {
  ValidationConfig c;
  c.covariance_scale = 4;
  c.min_sigma_xy = 0.2;
  const RegistrationResult r = good_result(Eigen::Isometry3d::Identity());
  const Matrix6d cov = factor_covariance(r, c);
  EXPECT_NEAR(cov(0, 0), 4 * 0.05 * 0.05 + 0.04, 1e-12);
  EXPECT_NEAR(cov(0, 5), 4 * r.covariance(0, 5), 1e-12);
  EXPECT_NEAR(cov(2, 2), 4 * 0.02 * 0.02 + c.min_sigma_z * c.min_sigma_z, 1e-12);
}

// A measurement off by a left perturbation d (target frame) must cost d^T C^-1 d in the graph,
// with C the factor covariance: the edge's information is C moved into the right error.
TEST(RegistrationEdge, InformationIsTheTransportedCovariance) {
  const Eigen::Isometry3d T = make_pose(35, -12, 1.5, 0.01, -0.02, 0.7);
  const RegistrationResult r = good_result(T);
  ValidationConfig c;
  c.min_sigma_xy = c.min_sigma_z = c.min_sigma_rot = 0;
  const PoseGraphEdge e = registration_edge(0, 1, r, c);
  const Matrix6d info_left = factor_covariance(r, c).inverse();
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 1);
  for (int trial = 0; trial < 20; ++trial) {
    Vector6d d;
    for (int i = 0; i < 6; ++i) d[i] = 1e-3 * n(rng);
    PoseGraph g;
    g.nodes.push_back({0, Eigen::Isometry3d::Identity(), true});
    g.nodes.push_back({1, se3_left_update(T, d), false});
    g.edges.push_back(e);
    const double expected = d.dot(info_left * d);
    EXPECT_NEAR(edge_chi2(g, g.edges[0]), expected, 0.02 * expected + 1e-9) << "trial " << trial;
  }
}

// A 4-DOF registration's roll and pitch are held at the guess; on a strip pair their large
// placeholder variance must not reach z over the lever of the relative translation when the
// 4-DOF graph marginalises them (it did: the Ostend pair 0.11 m apart lost a sixth of its
// vertical offset to the odometry, docs/results.md "Real overlapping passes").
TEST(RegistrationEdge, HeldRollAndPitchDoNotDiluteTheVerticalOffset) {
  const Eigen::Isometry3d T = make_pose(35, -12, 1.5, 0, 0, 0.7);
  RegistrationResult r = good_result(T);
  r.covariance(3, 3) = r.covariance(4, 4) = 3.7;  // [rad^2] degenerate_variance / lever^2
  ValidationConfig c;
  c.min_sigma_xy = c.min_sigma_z = c.min_sigma_rot = 0;
  auto z_variance = [&](const RegistrationResult& reg) {
    return four_dof_information(registration_edge(0, 1, reg, c).information).inverse()(2, 2);
  };
  r.roll_pitch_held = r.strip_degenerate = true;
  EXPECT_NEAR(z_variance(r), 0.02 * 0.02, 1e-9);  // z is unchanged by a yaw-only transport
  r.roll_pitch_held = false;                      // as if measured: transported, and it leaks
  EXPECT_GT(z_variance(r), 100.0);
  r.roll_pitch_held = true, r.strip_degenerate = false;  // not a strip pair: as before
  EXPECT_GT(z_variance(r), 100.0);
}

}  // namespace
}  // namespace slam
