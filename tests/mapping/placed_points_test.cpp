// PlacedPoints (submap/placed_points): world points computed as they are read equal
// world_points bit for bit, so dem.tif and map.ply written from the view are the bytes
// written from the points held.
#include "submap/placed_points.hpp"

#include <gtest/gtest.h>

#include <random>

#include "core/pose.hpp"
#include "mapping/map_writers.hpp"
#include "support/test_util.hpp"

namespace slam {
namespace {

TEST(PlacedPoints, ComputedPointsAreWorldPointsAndWriteTheSameFiles) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-40, 40);
  std::vector<Submap> submaps(3);
  std::vector<Eigen::Isometry3d> T;
  for (std::size_t s = 0; s < submaps.size(); ++s) {
    for (int i = 0; i < 500; ++i)
      submaps[s].cloud.points.emplace_back(u(rng), u(rng), -30 + u(rng) / 9);
    T.push_back(make_pose(100.0 * s + 0.123, -7.5 * s, 0.37 * s, 0.01, -0.02, 0.3 + s));
  }
  std::vector<std::vector<Eigen::Vector3d>> held;
  for (std::size_t s = 0; s < submaps.size(); ++s) held.push_back(world_points(submaps[s], T[s]));
  const PlacedPoints view(submaps, T), in_place(held);
  ASSERT_EQ(view.submaps(), 3u);
  EXPECT_EQ(view.total(), 1500u);
  for (std::size_t s = 0; s < 3; ++s)
    for (std::size_t i = 0; i < held[s].size(); ++i) {
      ASSERT_EQ(view.at(s, i), held[s][i]) << s << " " << i;  // exact
      ASSERT_EQ(in_place.at(s, i), held[s][i]);
    }
  slam_test::TempDir d;
  write_dem_geotiff(d / "held.tif", held, 1.0, GeoReference{});
  write_dem_geotiff(d / "view.tif", view, 1.0, GeoReference{});
  EXPECT_EQ(slam_test::read_file(d / "held.tif"), slam_test::read_file(d / "view.tif"));
  write_map_ply(d / "held.ply", held);
  write_map_ply(d / "view.ply", view);
  EXPECT_EQ(slam_test::read_file(d / "held.ply"), slam_test::read_file(d / "view.ply"));
  EXPECT_GT(slam_test::read_file(d / "view.ply").size(), 1500u * 28);
}

}  // namespace
}  // namespace slam
