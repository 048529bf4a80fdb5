// IHO S-44 Ed. 6 limits and grades, and the exact 95 % horizontal radius.
#include "uncertainty/s44.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "uncertainty/horizontal_95.hpp"

namespace slam {
namespace {

TEST(S44, LimitsOfEdition6) {
  EXPECT_NEAR(s44_tvu_limit(S44Order::kExclusive, 0), 0.15, 1e-12);
  EXPECT_NEAR(s44_tvu_limit(S44Order::kSpecial, 40), std::hypot(0.25, 0.3), 1e-12);
  EXPECT_NEAR(s44_tvu_limit(S44Order::kOrder1a, 100), std::hypot(0.5, 1.3), 1e-12);
  EXPECT_NEAR(s44_tvu_limit(S44Order::kOrder1b, 100), s44_tvu_limit(S44Order::kOrder1a, 100),
              1e-12);
  EXPECT_NEAR(s44_tvu_limit(S44Order::kOrder2, 100), std::hypot(1.0, 2.3), 1e-12);
  EXPECT_NEAR(s44_thu_limit(S44Order::kExclusive, 100), 1.0, 1e-12);
  EXPECT_NEAR(s44_thu_limit(S44Order::kSpecial, 100), 2.0, 1e-12);
  EXPECT_NEAR(s44_thu_limit(S44Order::kOrder1a, 100), 10.0, 1e-12);
  EXPECT_NEAR(s44_thu_limit(S44Order::kOrder2, 100), 30.0, 1e-12);
}

TEST(S44, BestOrderNeedsBothLimits) {
  EXPECT_EQ(best_s44_order(40, 0.5, 0.1), S44Order::kExclusive);
  EXPECT_EQ(best_s44_order(40, 1.5, 0.1), S44Order::kSpecial);   // THU too large for exclusive
  EXPECT_EQ(best_s44_order(40, 0.5, 0.36), S44Order::kSpecial);  // 0.335 < 0.36 <= 0.3905
  EXPECT_EQ(best_s44_order(40, 3.0, 0.1), S44Order::kOrder1a);
  EXPECT_EQ(best_s44_order(40, 8.0, 0.1), S44Order::kOrder2);
  EXPECT_EQ(best_s44_order(40, 30.0, 0.1), S44Order::kNone);
  EXPECT_EQ(best_s44_order(40, 0.5, 2.0), S44Order::kNone);
}

TEST(S44, SharesAreCumulative) {
  const S44Shares s =
      s44_shares({S44Order::kExclusive, S44Order::kSpecial, S44Order::kOrder2, S44Order::kNone});
  EXPECT_EQ(s.cells, 4u);
  EXPECT_DOUBLE_EQ(s.meets[0], 0.25);
  EXPECT_DOUBLE_EQ(s.meets[1], 0.5);
  EXPECT_DOUBLE_EQ(s.meets[2], 0.5);
  EXPECT_DOUBLE_EQ(s.meets[3], 0.5);
  EXPECT_DOUBLE_EQ(s.meets[4], 0.75);
}

TEST(Horizontal95, RoundAndFlatLimits) {
  EXPECT_NEAR(horizontal_radius_95(Eigen::Matrix2d::Identity() * 4.0), 2 * 2.4477, 2e-3);
  EXPECT_NEAR(horizontal_radius_95(Eigen::Vector2d(9.0, 0.0).asDiagonal()), 3 * 1.95996, 2e-3);
  EXPECT_EQ(horizontal_radius_95(Eigen::Matrix2d::Zero()), 0.0);
}

TEST(Horizontal95, HoldsNinetyFivePercentOfAnEllipse) {
  // Seeded Monte Carlo over a rotated ellipse with axis ratio 0.3.
  Eigen::Matrix2d C;
  C << 2.0, 0.9, 0.9, 0.8;
  const double r = horizontal_radius_95(C);
  const Eigen::Matrix2d L = C.llt().matrixL();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> N;
  int inside = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) inside += (L * Eigen::Vector2d(N(rng), N(rng))).norm() <= r;
  EXPECT_NEAR(inside / double(n), 0.95, 0.002);
}

}  // namespace
}  // namespace slam
