// Candidate pairs widened by the pose uncertainty: two parallel swaths 30 m apart do not
// overlap as dead reckoning places them, but do within 3 sigma of a 12 m relative sigma.
#include "overlap/uncertain_pairs.hpp"

#include <gtest/gtest.h>

namespace slam {
namespace {

std::vector<Eigen::Vector3d> strip(double y0) {
  std::vector<Eigen::Vector3d> p;
  for (double x = 0; x < 200; x += 0.5)
    for (double y = y0; y < y0 + 40; y += 0.5) p.emplace_back(x, y, -30);
  return p;
}

TEST(UncertainPairs, DilationBySigmaFindsTheMissedOverlap) {
  OverlapConfig c;
  const std::vector<Footprint> fp = {make_footprint(strip(0), c), make_footprint(strip(70), c)};
  ASSERT_TRUE(find_overlapping_pairs(fp, c).empty());
  const std::vector<double> var = {0.0, 144.0};  // sigma 12 m between them
  EXPECT_TRUE(find_candidate_pairs(fp, var, c).empty()) << "off by default";
  c.uncertainty_sigmas = 3;  // 36 m: reaches 30 m across the gap
  const std::vector<SubmapPair> p = find_candidate_pairs(fp, var, c);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].target, 0);
  EXPECT_EQ(p[0].source, 1);
  EXPECT_DOUBLE_EQ(p[0].dilation, 36.0);
  EXPECT_EQ(p[0].shared_cells, 0);
  c.uncertainty_sigmas = 2;  // 24 m: not enough
  EXPECT_TRUE(find_candidate_pairs(fp, var, c).empty());
  c.uncertainty_sigmas = 3;
  c.max_dilation = 20;  // the cap applies
  EXPECT_TRUE(find_candidate_pairs(fp, var, c).empty());
}

TEST(UncertainPairs, PairsFoundAsTheyAreAreKept) {
  OverlapConfig c;
  c.uncertainty_sigmas = 3;
  const std::vector<Footprint> fp = {make_footprint(strip(0), c), make_footprint(strip(20), c)};
  const std::vector<SubmapPair> a = find_overlapping_pairs(fp, c),
                                b = find_candidate_pairs(fp, {0, 1}, c);
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_EQ(b[0].shared_cells, a[0].shared_cells);
  EXPECT_EQ(b[0].dilation, 0.0);
}

}  // namespace
}  // namespace slam
