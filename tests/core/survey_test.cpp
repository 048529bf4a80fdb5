// Survey::release_beams (bounded memory): what the uncertainty stage still reads stays, in
// order, and the sounding counts do not change.
#include "core/survey.hpp"

#include <gtest/gtest.h>

namespace slam {
namespace {

TEST(Survey, ReleasedBeamsAreStillCountedAndDetectionBeamsStay) {
  Survey s;
  for (int p = 0; p < 3; ++p) {
    Ping ping;
    ping.id = 100 + p;
    ping.time = p;
    for (int b = 0; b < 10; ++b) {
      Beam beam;
      beam.beam = b;
      beam.flag = b % 4 == 0 ? 1 : 0;
      beam.sigma_vertical = (p == 1 && b % 3 == 0) ? 0.1f : 0.0f;
      ping.beams.push_back(beam);
    }
    s.pings.push_back(ping);
  }
  const std::size_t valid = s.sounding_count(true), all = s.sounding_count(false);
  ASSERT_EQ(all, 30u);
  s.release_beams();
  EXPECT_EQ(s.sounding_count(true), valid);
  EXPECT_EQ(s.sounding_count(false), all);
  ASSERT_EQ(s.pings.size(), 3u);
  EXPECT_TRUE(s.pings[0].beams.empty());
  EXPECT_EQ(s.pings[0].beams.capacity(), 0u);  // freed
  ASSERT_EQ(s.pings[1].beams.size(), 4u);      // beams 0, 3, 6, 9 carry a detection sigma
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(s.pings[1].beams[i].beam, static_cast<int>(3 * i));
  EXPECT_EQ(s.pings[2].id, 102);
  EXPECT_EQ(s.pings[2].time, 2.0);
  s.release_beams();  // again: nothing more to release, counts unchanged
  EXPECT_EQ(s.sounding_count(true), valid);
  EXPECT_EQ(s.sounding_count(false), all);
}

}  // namespace
}  // namespace slam
