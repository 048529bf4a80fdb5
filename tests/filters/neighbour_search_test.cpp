// The grid neighbour search of the filters: exact k-nearest answers (or an honest "not
// settled") against brute force, and the statistical, time and MLS filters give the
// same answers with the grid as with the kd-tree, for any thread count.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <utility>

#include "filters/grid_index.hpp"
#include "filters/mls_smoothing.hpp"
#include "filters/statistical_outlier.hpp"
#include "filters/time_filter.hpp"
#include "labelled_cloud.hpp"

namespace slam {
namespace {

// A rough seabed over 60 m x 40 m with uneven spacing, plus returns far above it.
std::vector<Eigen::Vector3d> seabed_with_clutter(std::size_t* clutter_from) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 4000; ++i) {
    const double x = 60 * U(rng), y = 40 * U(rng) * U(rng);  // denser near y = 0
    p.emplace_back(x, y, 0.2 * std::sin(0.3 * x) + 0.05 * U(rng));
  }
  *clutter_from = p.size();
  for (int i = 0; i < 40; ++i) p.emplace_back(60 * U(rng), 40 * U(rng), 5 + 20 * U(rng));
  return p;
}

std::vector<std::pair<double, int>> brute_force(const std::vector<Eigen::Vector3d>& p,
                                                const Eigen::Vector3d& q, int k, double max_dist) {
  std::vector<std::pair<double, int>> all;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (const double d2 = (p[i] - q).squaredNorm(); d2 <= max_dist * max_dist)
      all.emplace_back(d2, static_cast<int>(i));
  std::sort(all.begin(), all.end());
  all.resize(std::min<std::size_t>(all.size(), k));
  return all;
}

TEST(GridIndex, NearestNeighboursAreExactOrReportedUnsettled) {
  std::size_t clutter_from = 0;
  const std::vector<Eigen::Vector3d> p = seabed_with_clutter(&clutter_from);
  for (const auto& [k, max_dist, rings] :
       std::vector<std::tuple<int, double, int>>{{9, 1e9, 6}, {24, 2.0, 2}, {5, 1e9, 1}}) {
    const GridIndex grid(p, k == 24 ? 1.0 : GridIndex::cell_for_knn(p, k));
    std::size_t unsettled = 0, unsettled_clutter = 0;
    std::vector<int> idx(k);
    std::vector<double> d2(k);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const int m = grid.knn(p[i], k, max_dist, rings, idx.data(), d2.data());
      if (m < 0) {
        ++unsettled, unsettled_clutter += i >= clutter_from;
        continue;
      }
      const auto want = brute_force(p, p[i], k, max_dist);
      ASSERT_EQ(m, static_cast<int>(want.size())) << "k " << k << " point " << i;
      for (int j = 0; j < m; ++j) {
        ASSERT_EQ(idx[j], want[j].second) << "k " << k << " point " << i << " rank " << j;
        ASSERT_EQ(d2[j], want[j].first);
      }
    }
    // A radius query within two rings is always settled; otherwise mostly the clutter is not.
    if (k == 24) {
      EXPECT_EQ(unsettled, 0u);
    } else if (k == 9) {
      EXPECT_GE(unsettled_clutter, 30u);
      EXPECT_LT(unsettled, p.size() / 20);
    }
  }
}

TEST(GridIndex, ColumnsHoldTheirPointsBySortKey) {
  std::size_t clutter_from = 0;
  const std::vector<Eigen::Vector3d> p = seabed_with_clutter(&clutter_from);
  std::vector<int> key(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) key[i] = static_cast<int>((i * 7919) % 101);
  const GridIndex grid(p, 2.0, &key);
  std::size_t total = 0;
  for (int cy = -1; cy <= 21; ++cy)
    for (int cx = -1; cx <= 31; ++cx) {
      const GridIndex::Span s = grid.points_in(Eigen::Vector2i(cx, cy));
      for (const int* it = s.begin; it != s.end; ++it) {
        ++total;
        EXPECT_EQ(grid.column_of(p[*it]), Eigen::Vector2i(cx, cy));
        if (it == s.begin) continue;
        EXPECT_TRUE(key[it[-1]] < key[*it] || (key[it[-1]] == key[*it] && it[-1] < *it));
      }
    }
  EXPECT_EQ(total, p.size());
}

TEST(NeighbourSearch, GridAndKdTreeAgreeOnANoisySubmapForAnyThreadCount) {
  SimulationConfig sc;
  sc.noise = "noisy";
  const SimulatedSurvey sim = simulate(sc);
  const test::LabelledCloud c = test::labelled_submaps(sim).front();
  ASSERT_GT(c.cloud.size(), 10000u);
  const StatisticalOutlierConfig sor;
  const auto sor_grid = statistical_outlier_mask(c.cloud, sor, 2, NeighbourSearch::grid);
  EXPECT_EQ(sor_grid, statistical_outlier_mask(c.cloud, sor, 1, NeighbourSearch::grid));
  EXPECT_EQ(sor_grid, statistical_outlier_mask(c.cloud, sor, 2, NeighbourSearch::kdtree));
  EXPECT_GT(std::count(sor_grid.begin(), sor_grid.end(), false), 50);
  const TimeFilterConfig tf;
  const auto time_grid = time_filter_mask(c.cloud, c.ping, tf, 2, NeighbourSearch::grid);
  EXPECT_EQ(time_grid, time_filter_mask(c.cloud, c.ping, tf, 1, NeighbourSearch::grid));
  EXPECT_EQ(time_grid, time_filter_mask(c.cloud, c.ping, tf, 2, NeighbourSearch::kdtree));
  EXPECT_GT(std::count(time_grid.begin(), time_grid.end(), false), 100);
  PointCloud a = c.cloud, b = c.cloud;
  const MlsResult ra = mls_smooth(a, MlsConfig{}, 2, NeighbourSearch::grid);
  const MlsResult rb = mls_smooth(b, MlsConfig{}, 2, NeighbourSearch::kdtree);
  EXPECT_EQ(ra.moved, rb.moved);
  EXPECT_GT(ra.moved, c.cloud.size() / 2);
  for (std::size_t i = 0; i < a.size(); ++i)
    ASSERT_LT((a.points[i] - b.points[i]).norm(), 1e-9) << i;
}

}  // namespace
}  // namespace slam
