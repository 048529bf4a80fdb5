#include "overlap/footprint.hpp"

#include <gtest/gtest.h>

namespace slam {
namespace {

// Points filling the rectangle [x0,x1] x [y0,y1] every 0.5 m.
std::vector<Eigen::Vector3d> strip(double x0, double x1, double y0, double y1) {
  std::vector<Eigen::Vector3d> p;
  for (double x = x0; x <= x1; x += 0.5)
    for (double y = y0; y <= y1; y += 0.5) p.emplace_back(x, y, -50);
  return p;
}

TEST(Footprint, CrossingSwathsOverlapAlthoughNoCornerIsInside) {
  // A long east-west swath and a long north-south swath crossing in the middle:
  // no corner of either lies inside the other (the case bounding-box corner tests miss).
  OverlapConfig c;
  const std::vector<Footprint> f = {make_footprint(strip(0, 400, -30, 30), c),
                                    make_footprint(strip(170, 230, -200, 200), c)};
  const auto pairs = find_overlapping_pairs(f, c);
  ASSERT_EQ(pairs.size(), 1u);
  // Shared area 60 x 60 m of the smaller 60 x 400 m footprint: ~15 %.
  EXPECT_NEAR(pairs[0].overlap, 60.0 * 60.0 / (60.0 * 400.0), 0.02);
  EXPECT_TRUE(pairs[0].consecutive);
}

TEST(Footprint, ParallelSwathsOverlapByTheirSharedWidth) {
  OverlapConfig c;
  const std::vector<Footprint> f = {make_footprint(strip(0, 400, 0, 60), c),
                                    make_footprint(strip(0, 400, 40, 100), c),
                                    make_footprint(strip(0, 400, 200, 260), c)};
  const auto pairs = find_overlapping_pairs(f, c);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].target, 0);
  EXPECT_EQ(pairs[0].source, 1);
  EXPECT_NEAR(pairs[0].overlap, 20.0 / 60.0, 0.08);
}

TEST(Footprint, DisjointFootprintsInsideOneBoundingBoxDoNotOverlap) {
  // An L-shaped swath and a square in its empty corner: their bounding boxes
  // intersect but no cell is shared.
  OverlapConfig c;
  auto L = strip(0, 200, 0, 20);
  const auto leg = strip(0, 20, 0, 200);
  L.insert(L.end(), leg.begin(), leg.end());
  const std::vector<Footprint> f = {make_footprint(L, c),
                                    make_footprint(strip(100, 180, 100, 180), c)};
  EXPECT_TRUE(find_overlapping_pairs(f, c).empty());
}

TEST(Footprint, SparseCellsAreNotCoverage) {
  OverlapConfig c;
  c.min_points_per_cell = 3;
  const Footprint f = make_footprint({{0.1, 0.1, 0}, {0.2, 0.2, 0}, {10, 10, 0}}, c);
  EXPECT_TRUE(f.cells.empty());
}

}  // namespace
}  // namespace slam
