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
                                           NeesCase{"point-to-plane", false}),
                         [](const auto& info) {
                           std::string n =
                               info.param.method + (info.param.four_dof ? "_4dof" : "_6dof");
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

}  // namespace
}  // namespace slam
