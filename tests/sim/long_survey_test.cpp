// Long surveys (`simulate --lines N --line-length L`): the pattern's lines and cross lines,
// the soundings they give, determinism, streaming to disk equal to the in-memory survey, and
// the seabed rebuilt from sim.yaml.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.hpp"
#include "io/survey_csv.hpp"
#include "sim/simulator.hpp"
#include "support/test_util.hpp"

namespace slam {
namespace {
namespace fs = std::filesystem;
using slam_test::read_file;
using slam_test::TempDir;

SimulationConfig long_config() {
  SimulationConfig c;
  c.scene = "pockmarks";
  c.seed = 21;
  c.lines = 9;  // a block of 8 and a block of 1
  c.line_length = 300;
  return c;
}

TEST(LongSurvey, HasItsLinesAndCrossLinesAndTheSoundingsTheyGive) {
  const SimulationConfig c = long_config();
  const SimulatedSurvey sim = simulate(c);
  const std::vector<SurveyLine>& lines = sim.trajectory.lines;
  // Block 1: 8 lines + a cross line at x = 120; block 2: 1 line + its cross line.
  ASSERT_EQ(lines.size(), 11u);
  double length = 0;
  int along_x = 0;
  for (const SurveyLine& l : lines) {
    length += std::hypot(l.x1 - l.x0, l.y1 - l.y0);
    if (l.y0 == l.y1) {
      ++along_x;
      EXPECT_DOUBLE_EQ(std::abs(l.x1 - l.x0), 300);
    } else {  // a cross line at x = 120 across every line of its block (+- 30 m)
      EXPECT_DOUBLE_EQ(l.x0, 120);
      EXPECT_DOUBLE_EQ(l.x1, 120);
    }
  }
  EXPECT_EQ(along_x, 9);
  EXPECT_DOUBLE_EQ(std::abs(lines[8].y1 - lines[8].y0), 7 * 45 + 60);
  EXPECT_DOUBLE_EQ(std::abs(lines[10].y1 - lines[10].y0), 60);
  // Pings at 1 Hz on the lines at 1.5 m/s (small scale), 96 beams a ping.
  const double expected_pings = length / 1.5;
  const auto pings = static_cast<double>(sim.survey.pings.size());
  EXPECT_NEAR(pings, expected_pings, 0.03 * expected_pings);
  const auto soundings = static_cast<double>(sim.survey.sounding_count(false));
  EXPECT_LE(soundings, 96 * pings);
  EXPECT_GE(soundings, 0.95 * 96 * pings);
  // The features are spread over the whole area, not only the scene's 560 m x 400 m.
  int far = 0;
  for (const Pockmark& p : sim.terrain.pockmarks) far += p.y > 340;  // the scene: y <= 340
  EXPECT_GT(far, 0);
}

TEST(LongSurvey, StreamedToDiskIsDeterministicAndEqualsTheInMemorySurvey) {
  const SimulationConfig c = long_config();
  TempDir a, b, mem;
  const SimulationSummary sa = simulate_to_dir(c, a.path(), PingsFormat::kCsv);
  simulate_to_dir(c, b.path(), PingsFormat::kCsv);
  const SimulatedSurvey sim = simulate(c);
  write_simulation(sim, c, mem.path());
  EXPECT_EQ(sa.pings, sim.survey.pings.size());
  EXPECT_EQ(sa.soundings, sim.survey.sounding_count(false));
  for (const char* f : {"nav.csv", "nav_truth.csv", "pings.csv", "spikes.csv", "sim.yaml"}) {
    const std::string text = read_file(a / f);
    EXPECT_FALSE(text.empty()) << f;
    EXPECT_EQ(text, read_file(b / f)) << f;
    EXPECT_EQ(text, read_file(mem / f)) << f;
  }
  SimulationConfig other = c;
  other.seed = 22;
  TempDir o;
  simulate_to_dir(other, o.path(), PingsFormat::kBinary);
  simulate_to_dir(c, b.path(), PingsFormat::kBinary);
  EXPECT_NE(read_file(o / "pings.bin"), read_file(b / "pings.bin"));
  // The seabed is rebuilt from sim.yaml (lines, line_length) far from the scene's own area.
  const auto seabed = simulated_seabed(a.path());
  ASSERT_TRUE(seabed);
  for (double x : {10.0, 150.0, 290.0})
    for (double y : {0.0, 200.0, 360.0}) EXPECT_EQ(seabed(x, y), sim.terrain.height(x, y));
}

TEST(LongSurvey, BadOptionsAreRefused) {
  SimulationConfig c = long_config();
  c.scene = "random";
  EXPECT_THROW(simulate(c), InputError);
  c = long_config();
  c.line_length = 10;
  EXPECT_THROW(simulate(c), InputError);
  c = SimulationConfig{};
  c.line_length = 300;
  EXPECT_THROW(simulate(c), InputError);
  TempDir d;
  const auto r =
      slam_test::run_bathyslam("simulate --scene pockmarks --lines 3 --out " + (d / "s").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--lines and --line-length go together"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "s"));
}

}  // namespace
}  // namespace slam
