// PreparedSubmaps keeps the prepared clouds of the most recently used submaps only: an
// evicted one is prepared again (counted) and equals the first preparation; a kept one is
// reused; another voxel size prepares again.
#include <gtest/gtest.h>

#include "pipeline/pair_registration.hpp"
#include "registration/prepared_cloud.hpp"

namespace slam {
namespace {

SubmapSet three_submaps() {
  SubmapSet set;
  set.submaps.resize(3);
  for (int s = 0; s < 3; ++s)
    for (int i = 0; i < 40; ++i)
      for (int j = 0; j < 40; ++j)
        set.submaps[s].cloud.points.emplace_back(0.5 * i, 0.5 * j, 0.1 * s + 0.01 * (i % 3));
  return set;
}

TEST(PreparedSubmaps, KeepsTheMostRecentAndPreparesEvictedOnesAgain) {
  const SubmapSet set = three_submaps();
  PreparedSubmaps prepared(set, 2);
  const std::size_t n0 = prepared.get(0, 0.5).size();
  prepared.get(1, 0.5);
  EXPECT_EQ(prepared.prepared(), 2u);
  prepared.get(1, 0.5);  // kept
  EXPECT_EQ(prepared.prepared(), 2u);
  prepared.get(2, 0.5);  // evicts 0, the least recently used
  EXPECT_EQ(prepared.prepared(), 3u);
  prepared.get(1, 0.5);  // still kept
  EXPECT_EQ(prepared.prepared(), 3u);
  EXPECT_EQ(prepared.get(0, 0.5).size(), n0);  // prepared again, the same cloud
  EXPECT_EQ(prepared.prepared(), 4u);
  prepared.get(0, 0.0);  // another voxel size: prepared again
  EXPECT_EQ(prepared.prepared(), 5u);
  EXPECT_EQ(prepared.get(0, 0.0).size(), set.submaps[0].cloud.size());
}

}  // namespace
}  // namespace slam
