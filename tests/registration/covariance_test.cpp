// Covariance calibration: over many simulated pairs with known truth, the average normalised
// estimation error squared (NEES) lies within [0.5, 2] x DOF.
#include <gtest/gtest.h>

#include <random>

#include "registration/registration.hpp"
#include "synthetic_seabed.hpp"

namespace slam {
namespace {

struct NeesCase {
  std::string method;
  bool four_dof;
  int blocks = 0;  ///< RegistrationSettings::covariance_blocks
};

class CovarianceCalibration : public ::testing::TestWithParam<NeesCase> {};

TEST_P(CovarianceCalibration, AverageNeesWithinHalfToTwiceDof) {
  const NeesCase c = GetParam();
  const int dof = c.four_dof ? 4 : 6;
  const int id6[6] = {0, 1, 2, 3, 4, 5}, id4[4] = {0, 1, 2, 5};
  const int* id = c.four_dof ? id4 : id6;
  const int trials = 16;
  double sum = 0;
  for (int t = 0; t < trials; ++t) {
    std::mt19937 rng(5000 + t);
    test::Seabed bed;
    std::uniform_real_distribution<double> u(-1, 1);
    const double roll = c.four_dof ? 0 : deg2rad(1.5 * u(rng));
    const double pitch = c.four_dof ? 0 : deg2rad(1.5 * u(rng));
    const Eigen::Isometry3d T_true = make_pose(60 + 2 * u(rng), 20 + 2 * u(rng), -20 + 0.5 * u(rng),
                                               roll, pitch, deg2rad(30 + 2 * u(rng)));
    const Eigen::Isometry3d T_init = make_pose(60, 20, -20, 0, 0, deg2rad(30));
    const PointCloud target = test::sample_seabed(bed, 0, 60, 0, 40, 0.5, 0.05, rng);
    const PointCloud source = test::sample_seabed(bed, 25, 95, 0, 40, 0.5, 0.05, rng, T_true);
    RegistrationSettings s;
    ASSERT_TRUE(parse_enum(c.method, &s.method)) << c.method;
    s.four_dof = c.four_dof;
    s.max_correspondence_distance = 3.0;
    s.covariance_blocks = c.blocks;
    const RegistrationResult r = register_clouds(target, source, T_init, s);
    ASSERT_TRUE(r.converged) << "trial " << t << ": " << r.failure << " it " << r.iterations;
    const Vector6d e = test::pose_error(T_true, r.T_target_source);
    Eigen::MatrixXd C(dof, dof);
    Eigen::VectorXd ed(dof);
    for (int i = 0; i < dof; ++i) {
      ed[i] = e[id[i]];
      for (int j = 0; j < dof; ++j) C(i, j) = r.covariance(id[i], id[j]);
    }
    const double nees_t = ed.dot(C.ldlt().solve(ed));
    sum += nees_t;
  }
  const double nees = sum / trials;
  RecordProperty("nees", std::to_string(nees));
  EXPECT_GE(nees, 0.5 * dof);
  EXPECT_LE(nees, 2.0 * dof);
}

INSTANTIATE_TEST_SUITE_P(Methods, CovarianceCalibration,
                         ::testing::Values(NeesCase{"gicp", false}, NeesCase{"gicp", true},
                                           NeesCase{"point-to-plane", false},
                                           NeesCase{"gicp", true, 4}),
                         [](const auto& info) {
                           std::string n = info.param.method +
                                           (info.param.four_dof ? "_4dof" : "_6dof") +
                                           (info.param.blocks ? "_blocks" : "");
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

// NEES (x, y, z, yaw) of a 4-DOF result against the truth.
double nees4(const Eigen::Isometry3d& T_true, const RegistrationResult& r) {
  return test::nees4(test::pose_error(T_true, r.T_target_source), r.covariance);
}

// Soundings of `height` on [x0,x1] x [y0,y1] (jittered grid, noise on every axis), reported at
// p + warp(p) (a submap bent by dead reckoning), in the frame given by T_world_frame.
template <class Height, class Warp>
PointCloud sample_surface(Height height, Warp warp, double x0, double x1, double y0, double y1,
                          double spacing, double noise, std::mt19937& rng,
                          const Eigen::Isometry3d& T_world_frame) {
  std::uniform_real_distribution<double> jitter(-0.5 * spacing, 0.5 * spacing);
  std::normal_distribution<double> n(0.0, noise);
  PointCloud c;
  for (double x = x0; x <= x1; x += spacing)
    for (double y = y0; y <= y1; y += spacing) {
      const double px = x + jitter(rng), py = y + jitter(rng);
      Eigen::Vector3d p(px, py, height(px, py));
      p += warp(p) + Eigen::Vector3d(n(rng), n(rng), n(rng));
      c.points.push_back(T_world_frame.inverse() * p);
    }
  return c;
}

// A source submap bent by dead reckoning (a smooth warp of random phase, 0.3 m horizontal,
// 18 m wavelength over a 35 m x 40 m overlap): its residuals are correlated over metres, so
// the thousands of correspondences are not independent evidence. Censi's model, which takes
// them as independent, is over-confident by far (NEES 93 over 32 trials); the block model
// must bring it within [0.5, 3] x DOF (9.6). Measured with other wavelengths (32 trials):
// 14-22 m give 7.8-11.7 against Censi's 72-107; with 16 trials 10 m (shorter than a block:
// it cancels inside each) gave 24 and 30 m (nearly rigid over the overlap: no residual shows
// it) 13, the limits of what residuals can reveal.
TEST(CovarianceBlocks, BentSourceNeesCalibratedWhereCensiIsOverConfident) {
  const double WL = 18;  // [m] warp wavelength: about two of the 4 x 4 blocks of the overlap
  const int trials = 32;
  double sum_censi = 0, sum_blocks = 0;
  for (int t = 0; t < trials; ++t) {
    std::mt19937 rng(7000 + t);
    std::uniform_real_distribution<double> u(-1, 1), phase(0, 2 * M_PI);
    test::Seabed bed;
    bed.ripple = 0.3;
    auto height = [&](double x, double y) { return bed.height(x, y); };
    const double p1 = phase(rng), p2 = phase(rng), p3 = phase(rng);
    auto warp = [=](const Eigen::Vector3d& p) {
      return Eigen::Vector3d(0.3 * std::sin(2 * M_PI * p.y() / WL + p1),
                             0.3 * std::sin(2 * M_PI * p.x() / WL + p2),
                             0.03 * std::sin(2 * M_PI * (p.x() + p.y()) / WL + p3));
    };
    auto none = [](const Eigen::Vector3d&) { return Eigen::Vector3d::Zero().eval(); };
    const Eigen::Isometry3d T_true =
        make_pose(60 + 2 * u(rng), 20 + 2 * u(rng), -20, 0, 0, deg2rad(30 + 2 * u(rng)));
    const Eigen::Isometry3d T_init = make_pose(60, 20, -20, 0, 0, deg2rad(30));
    const PointCloud target =
        sample_surface(height, none, 0, 60, 0, 40, 0.5, 0.05, rng, Eigen::Isometry3d::Identity());
    const PointCloud source = sample_surface(height, warp, 25, 95, 0, 40, 0.5, 0.05, rng, T_true);
    RegistrationSettings s;
    s.method = RegistrationMethod::kGicp;
    s.covariance_model = CovarianceModel::kCensi;
    s.four_dof = true;
    s.max_correspondence_distance = 3.0;
    const RegistrationResult censi = register_clouds(target, source, T_init, s);
    s.covariance_blocks = 4;
    const RegistrationResult blocks = register_clouds(target, source, T_init, s);
    ASSERT_TRUE(censi.converged && blocks.converged) << "trial " << t;
    // The blocks change the covariance only, never the pose.
    EXPECT_TRUE(censi.T_target_source.isApprox(blocks.T_target_source, 1e-12));
    sum_censi += nees4(T_true, censi);
    sum_blocks += nees4(T_true, blocks);
  }
  const double censi = sum_censi / trials, blocks = sum_blocks / trials;
  RecordProperty("nees_censi", std::to_string(censi));
  RecordProperty("nees_blocks", std::to_string(blocks));
  EXPECT_GT(censi, 10 * 4.0) << "the bend must make the independent model over-confident";
  EXPECT_GE(blocks, 0.5 * 4);
  EXPECT_LE(blocks, 3.0 * 4);
}

// A pipeline along x on a flat seabed: nothing fixes the position along it, the flanks fix it
// across. The covariance must say so (large sigma along, small across) and the across error
// must lie within it, with and without the blocks.
TEST(CovarianceBlocks, PipelineAlongAxisLooseAcrossTight) {
  for (int blocks : {0, 4}) {
    std::mt19937 rng(42);
    auto height = [](double, double y) {
      const double r = 1.0, d = y - 20;  // a 2 m pipe on the seabed at y = 20 m
      return -20 + (std::abs(d) < r ? std::sqrt(r * r - d * d) : 0.0);
    };
    auto none = [](const Eigen::Vector3d&) { return Eigen::Vector3d::Zero().eval(); };
    // Both clouds cover the same 40 m x 20 m about the target origin (no lever from yaw).
    const Eigen::Isometry3d T_true = make_pose(0.8, 0.3, 0.05, 0, 0, deg2rad(0.2));
    const Eigen::Isometry3d T_init = Eigen::Isometry3d::Identity();
    const PointCloud target = sample_surface(height, none, -20, 20, 10, 30, 0.25, 0.02, rng,
                                             make_pose(0, -20, 0, 0, 0, 0));
    const PointCloud source = sample_surface(height, none, -20, 20, 10, 30, 0.25, 0.02, rng,
                                             make_pose(0, -20, 0, 0, 0, 0) * T_true);
    RegistrationSettings s;
    s.method = RegistrationMethod::kGicp;
    s.covariance_model = CovarianceModel::kCensi;
    s.four_dof = true;
    s.max_correspondence_distance = 2.0;
    s.covariance_blocks = blocks;
    const RegistrationResult r = register_clouds(target, source, T_init, s);
    ASSERT_TRUE(r.converged) << r.failure;
    const Vector6d e = test::pose_error(T_true, r.T_target_source);
    const double sx = std::sqrt(r.covariance(0, 0)), sy = std::sqrt(r.covariance(1, 1));
    EXPECT_GT(sx, 1.0) << "blocks " << blocks << ": along the pipe";
    EXPECT_LT(sy, 0.05) << "blocks " << blocks << ": across the pipe";
    EXPECT_LT(std::abs(e[1]), 3 * sy + 1e-3) << "blocks " << blocks;
    EXPECT_LT(std::abs(e[1]), 0.05) << "blocks " << blocks << ": across error";
  }
}

}  // namespace
}  // namespace slam
