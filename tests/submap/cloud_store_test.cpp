// The scratch cloud store (submap/cloud_store): a cloud read back is the cloud written, bit for
// bit; bad paths and damaged files fail naming the path; the directory goes with the store.
#include "submap/cloud_store.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "core/error.hpp"
#include "support/test_util.hpp"

namespace slam {
namespace {

Submap random_submap(int n, bool covariances) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-300, 300);
  Submap m;
  m.span.id = 3;
  m.span.first_ping = 10, m.span.last_ping = 20, m.span.anchor_ping = 15;
  m.T_world_submap.translation() = Eigen::Vector3d(1.5, -2.25, 40);
  for (int i = 0; i < n; ++i) {
    m.cloud.points.emplace_back(u(rng), u(rng), u(rng) / 7);
    m.ping_of_point.push_back(static_cast<std::uint32_t>(10 + i % 11));
    if (covariances) m.cloud.sensor_covariances.push_back(Eigen::Matrix3d::Random());
  }
  return m;
}

void expect_same_cloud(const Submap& a, const Submap& b) {
  ASSERT_EQ(a.cloud.points.size(), b.cloud.points.size());
  for (std::size_t i = 0; i < a.cloud.points.size(); ++i)
    ASSERT_EQ(a.cloud.points[i], b.cloud.points[i]) << i;  // exact: doubles bit for bit
  ASSERT_EQ(a.cloud.sensor_covariances.size(), b.cloud.sensor_covariances.size());
  for (std::size_t i = 0; i < a.cloud.sensor_covariances.size(); ++i)
    ASSERT_EQ(a.cloud.sensor_covariances[i], b.cloud.sensor_covariances[i]) << i;
  EXPECT_EQ(a.ping_of_point, b.ping_of_point);
}

TEST(CloudStore, RoundTripIsBitForBitAndFreesTheCloud) {
  slam_test::TempDir tmp;
  std::filesystem::path dir;
  {
    CloudStore store(tmp.path());
    dir = store.dir();
    EXPECT_EQ(dir.parent_path(), tmp.path());
    for (const bool cov : {false, true}) {
      const Submap original = random_submap(1000, cov);
      Submap m = original;
      store.put(cov ? 1 : 0, m);
      EXPECT_TRUE(m.cloud.points.empty());
      EXPECT_EQ(m.cloud.points.capacity(), 0u);  // freed, not only cleared
      EXPECT_TRUE(m.ping_of_point.empty());
      EXPECT_TRUE(std::filesystem::exists(store.file(cov ? 1 : 0)));
      const Submap back = store.load(cov ? 1 : 0, m);
      expect_same_cloud(original, back);
      EXPECT_EQ(back.span.id, 3);  // the shell's span and pose are kept
      EXPECT_EQ(back.T_world_submap.translation(), original.T_world_submap.translation());
    }
    Submap empty;
    store.put(2, empty);
    EXPECT_TRUE(store.load(2, empty).cloud.empty());
  }
  EXPECT_FALSE(std::filesystem::exists(dir));  // removed with the store
}

TEST(CloudStore, IsRemovedWhenTheRunFails) {
  slam_test::TempDir tmp;
  std::filesystem::path dir;
  try {
    CloudStore store(tmp.path());
    dir = store.dir();
    Submap m = random_submap(10, false);
    store.put(0, m);
    throw InputError("a later stage failed");
  } catch (const InputError&) {
  }
  ASSERT_FALSE(dir.empty());
  EXPECT_FALSE(std::filesystem::exists(dir));
  EXPECT_TRUE(std::filesystem::is_empty(tmp.path()));
}

TEST(CloudStore, UnusableParentIsAnErrorNamingIt) {
  slam_test::TempDir tmp;
  const std::filesystem::path file = tmp / "not-a-directory";
  slam_test::write_file(file, "x");
  try {
    CloudStore store(file);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("scratch directory"), std::string::npos) << e.what();
  }
  try {
    CloudStore store(tmp / "missing" / "deeper");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
}

TEST(CloudStore, FailedWriteNamesTheFileAndKeepsTheCloud) {
  slam_test::TempDir tmp;
  CloudStore store(tmp.path());
  std::filesystem::remove_all(store.dir());  // as if the disk went away under the run
  const Submap original = random_submap(50, false);
  Submap m = original;
  try {
    store.put(4, m);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(store.file(4).string()), std::string::npos) << e.what();
  }
  expect_same_cloud(original, m);  // nothing was freed
  EXPECT_FALSE(std::filesystem::exists(store.file(4)));
}

TEST(CloudStore, DamagedOrMissingFileNamesIt) {
  slam_test::TempDir tmp;
  CloudStore store(tmp.path());
  Submap m = random_submap(100, false);
  store.put(0, m);
  std::string bytes = slam_test::read_file(store.file(0));
  bytes[40] ^= 1;
  slam_test::write_file(store.file(0), bytes);
  try {
    store.load(0, m);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(store.file(0).string()), std::string::npos) << e.what();
  }
  try {
    store.load(9, m);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(store.file(9).string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace slam
