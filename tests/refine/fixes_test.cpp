// Absolute fixes: fixes.csv read with clear errors (file and line; `run` writes nothing),
// simulated USBL fixes (noise growing with slant range, outliers, gaps).
#include <gtest/gtest.h>

#include "core/error.hpp"
#include "io/fixes_csv.hpp"
#include "sim/simulator.hpp"
#include "sim/usbl_fixes.hpp"
#include "support/test_util.hpp"

namespace slam {
namespace {

using slam_test::TempDir;
using slam_test::write_file;

std::string read_error(const std::filesystem::path& file) {
  try {
    read_fixes_csv(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FixesCsv, ReadsBackWhatItWrites) {
  TempDir tmp;
  std::vector<PositionFix> fixes{{10, 1.5, -2.25, std::nan(""), 0.5, 1.0},
                                 {15, 3, 4, 41.5, 0.7, 0.2}};
  write_fixes_csv(tmp / "fixes.csv", fixes);
  const std::vector<PositionFix> back = read_fixes_csv(tmp / "fixes.csv");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_DOUBLE_EQ(back[0].y, -2.25);
  EXPECT_TRUE(std::isnan(back[0].depth));
  EXPECT_DOUBLE_EQ(back[1].depth, 41.5);
  EXPECT_DOUBLE_EQ(back[1].sigma_v, 0.2);
}

TEST(FixesCsv, BadRowsNameTheFileAndLine) {
  TempDir tmp;
  const auto f = tmp / "fixes.csv";
  write_file(f, "time,x,y,sigma_h\n1,2,3,0.5\n2,2,3,0\n");
  std::string e = read_error(f);
  EXPECT_NE(e.find("fixes.csv:3"), std::string::npos) << e;
  EXPECT_NE(e.find("sigma_h must be positive"), std::string::npos) << e;
  write_file(f, "time,x,y,sigma_h\n5,2,3,0.5\n4,2,3,0.5\n");
  e = read_error(f);
  EXPECT_NE(e.find("fixes.csv:3"), std::string::npos) << e;
  EXPECT_NE(e.find("before the previous fix"), std::string::npos) << e;
  write_file(f, "time,x,y,sigma_h,depth\n5,2,3,0.5,40\n");
  EXPECT_NE(read_error(f).find("depth and sigma_v come together"), std::string::npos);
  write_file(f, "time,x,sigma_h\n5,2,0.5\n");
  EXPECT_NE(read_error(f).find("'y'"), std::string::npos) << read_error(f);
  write_file(f, "time,x,y,sigma_h\n5,2,abc,0.5\n");
  EXPECT_NE(read_error(f).find("fixes.csv:2"), std::string::npos) << read_error(f);
}

TEST(FixesCsv, RunRefusesABadFixesFileAndWritesNothing) {
  TempDir tmp;
  SimulationConfig sc;
  sc.seed = 14;
  write_simulation(simulate(sc), sc, tmp / "survey");
  write_file(tmp / "survey" / "fixes.csv", "time,x,y,sigma_h\n1,2,3,-1\n");
  const auto r = slam_test::run_bathyslam("run --quiet --survey " + (tmp / "survey").string() +
                                          " --out " + (tmp / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("fixes.csv:2"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(tmp / "out"));
}

TEST(UsblFixes, NoiseGrowsWithSlantRangeWithOutliersAndGaps) {
  std::vector<NavSample> truth;
  for (int i = 0; i <= 2000; ++i) {
    NavSample n;
    n.time = i;
    n.x = 1.5 * i;
    n.depth = 40;
    truth.push_back(n);
  }
  UsblConfig c;
  const UsblFixes f = simulate_usbl_fixes(truth, c, 3);
  const double expected = 2000 / c.interval + 1;
  EXPECT_LT(f.fixes.size(), expected - 2 * c.gap_min / c.interval);  // the gaps
  EXPECT_GT(f.fixes.size(), expected - 3 * c.gap_max / c.interval - 3);
  const double rate = static_cast<double>(f.outliers) / static_cast<double>(f.fixes.size());
  EXPECT_GT(rate, 0.02);
  EXPECT_LT(rate, 0.09);
  for (const PositionFix& x : f.fixes) {
    EXPECT_GE(x.sigma_h, 0.01 * 40 - 1e-9);  // at least 1 % of the depth (slant >= depth)
    EXPECT_TRUE(std::isnan(x.depth));
  }
  const UsblFixes again = simulate_usbl_fixes(truth, c, 3);
  ASSERT_EQ(again.fixes.size(), f.fixes.size());
  EXPECT_EQ(again.fixes.back().x, f.fixes.back().x);
}

}  // namespace
}  // namespace slam
