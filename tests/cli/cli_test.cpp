// The command line on bad input: a clear message naming the problem, a non-zero
// exit, and nothing (half-)written in --out.
#include <gtest/gtest.h>

#include <filesystem>

#include "support/test_util.hpp"

namespace {

using slam_test::run_bathyslam;
using slam_test::TempDir;
using slam_test::write_file;

bool empty_dir(const std::filesystem::path& p) {
  return !std::filesystem::exists(p) || std::filesystem::is_empty(p);
}

TEST(Cli, RunOnBadSurveyFailsAndWritesNothing) {
  TempDir d;
  write_file(d / "nav.csv", "time,x,y,depth,heading\n1,0,0,0,0\n0.5,1,0,0,0\n");
  write_file(d / "pings.csv", "ping,time,beam,along,across,depth\n1,0.7,0,0,1,20\n");
  const auto r =
      run_bathyslam("run --survey " + d.path().string() + " --out " + (d / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("nav.csv:3: time"), std::string::npos) << r.output;
  EXPECT_TRUE(empty_dir(d / "out"));
}

TEST(Cli, RunNamesTheUnknownConfigKey) {
  TempDir d;
  write_file(d / "c.yaml", "graph:\n  loss_scal: 2\n");
  const auto r = run_bathyslam("run --survey " + d.path().string() + " --config " +
                               (d / "c.yaml").string() + " --out " + (d / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("'graph.loss_scal': unknown key"), std::string::npos) << r.output;
  EXPECT_TRUE(empty_dir(d / "out"));
}

TEST(Cli, UnwritableOutputDirectoryIsReportedBeforeAnyWork) {
  TempDir d;
  write_file(d / "file", "x");
  const auto r = run_bathyslam("run --survey " + d.path().string() + " --out " +
                               (d / "file" / "sub").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("cannot create output directory"), std::string::npos) << r.output;
}

TEST(Cli, MissingSurveyIsNamed) {
  TempDir d;
  const auto r =
      run_bathyslam("run --survey " + (d / "nope").string() + " --out " + (d / "out").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("nope: no such file or directory"), std::string::npos) << r.output;
}

TEST(Cli, SimulateThenRunProducesEveryOutput) {
  TempDir d;
  auto r = run_bathyslam("simulate --scene pipeline --seed 2 --out " + (d / "s").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_bathyslam("run --survey " + (d / "s").string() +
                    " --config " BATHYSLAM_SOURCE_DIR "/configs/pipeline.yaml --out " +
                    (d / "o").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("| optimized |"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("QC report: "), std::string::npos) << r.output;
  for (const char* f : {"nav_corrected.csv", "submaps.csv", "pairs.csv", "map.ply", "dem.tif",
                        "metrics.json", "config.yaml", "report.html", "dem_dr.tif",
                        "consistency.tif", "consistency_dr.tif", "tracks.csv", "run.json"})
    EXPECT_TRUE(std::filesystem::exists(d / "o" / f)) << f;
  for (const auto& e : std::filesystem::directory_iterator(d / "o")) {
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
    EXPECT_FALSE(e.is_directory()) << e.path();  // no scratch cloud store left behind
  }
  for (const auto& e : std::filesystem::directory_iterator(d.path()))  // nor a staging dir
    EXPECT_TRUE(e.path().filename() == "s" || e.path().filename() == "o") << e.path();
  // nav_corrected.csv has one row per nav.csv row.
  const auto lines = [](const std::string& s) { return std::count(s.begin(), s.end(), '\n'); };
  EXPECT_EQ(lines(slam_test::read_file(d / "o" / "nav_corrected.csv")),
            lines(slam_test::read_file(d / "s" / "nav.csv")));
}

TEST(Cli, ReportOnADirectoryThatIsNoRunIsNamedAndWritesNothing) {
  TempDir d;
  write_file(d / "config.yaml", "num_threads: 1\n");
  const auto r = run_bathyslam("report --run " + d.path().string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(
      r.output.find("run.json: missing: not the output directory of a complete `bathyslam run`"),
      std::string::npos)
      << r.output;
  EXPECT_FALSE(std::filesystem::exists(d / "report.html"));
  const auto none = run_bathyslam("report --run " + (d / "nope").string());
  EXPECT_NE(none.exit_code, 0);
  EXPECT_NE(none.output.find("nope: no such run directory"), std::string::npos) << none.output;
}

}  // namespace

namespace {

TEST(Cli, EvaluateScoresANavigationAndRejectsAMismatchedOne) {
  TempDir d;
  ASSERT_EQ(
      run_bathyslam("simulate --scene pockmarks --seed 4 --out " + (d / "s").string()).exit_code,
      0);
  auto r = run_bathyslam("evaluate --survey " + (d / "s").string() + " --nav " +
                         (d / "s" / "nav_truth.csv").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Scoring the true navigation: its row has zero ATE.
  EXPECT_NE(r.output.find("| evaluated | "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| 0.0000 | 0.0000 |"), std::string::npos) << r.output;
  write_file(d / "short.csv",
             "time,x,y,depth,heading\n1767225600,0,0,40,90\n1767225601,1,0,40,90\n");
  r = run_bathyslam("evaluate --survey " + (d / "s").string() + " --nav " +
                    (d / "short.csv").string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("short.csv: has 2 rows"), std::string::npos) << r.output;
}

// evaluate cleans the submaps with the configured filter chain, like run: a noisy survey
// scores a lower consistency error with the noisy preset's chain than with the spike
// stage alone, and the true navigation still scores zero ATE.
TEST(Cli, EvaluateAppliesTheConfiguredFilters) {
  TempDir d;
  ASSERT_EQ(
      run_bathyslam("simulate --scene pockmarks --seed 4 --noise noisy --out " + (d / "s").string())
          .exit_code,
      0);
  const auto consistency_of_dr = [&](const std::string& order) {
    const auto r = run_bathyslam("evaluate --survey " + (d / "s").string() +
                                 " --set \"filters.order=" + order + "\"");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const auto at = r.output.find("| dead reckoning | ");
    EXPECT_NE(at, std::string::npos) << r.output;
    return at == std::string::npos ? -1.0 : std::stod(r.output.substr(at + 19));
  };
  const double spike_only = consistency_of_dr("[gates, spike]");
  const double chain = consistency_of_dr("[gates, spike, sor, time]");
  EXPECT_GT(spike_only, 0);
  EXPECT_LT(chain, 0.95 * spike_only) << "spike only " << spike_only << ", chain " << chain;
  const auto bad = run_bathyslam("evaluate --survey " + (d / "s").string() +
                                 " --set \"filters.order=[gates, fft]\"");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("filters.order"), std::string::npos) << bad.output;
}

}  // namespace
