// `bathyslam info` and `bathyslam import` on the real files: the printed numbers, the
// written interchange directory read back, and a bad file rejected with nothing written.
#include <sys/wait.h>

#include <cstdio>
#include <memory>

#include "io/survey_csv.hpp"
#include "io_vendor/mbes_data.hpp"

namespace {
using io_vendor_test::CliResult;
using io_vendor_test::run_cli;
using io_vendor_test::TempDir;

TEST(Cli, InfoPrintsTheSummary) {
  REQUIRE_SAMPLE(path, "kongsberg-all/investigator_em710_fremantle.all");
  const CliResult r = run_cli("info " + path.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("EM710"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("158 (up to 400 beams)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("63200 (62936 valid)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("-32.1537210, 115.7650557"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("skipped (damaged)      0"), std::string::npos) << r.out;
}

TEST(Cli, ImportWritesAnInterchangeDirectoryThatReadsBack) {
  REQUIRE_SAMPLE(path, "gsf/ex1811_em302_line.gsf");
  TempDir dir;
  const auto out = dir.path / "survey";
  const CliResult r = run_cli("import " + path.string() + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const slam::Survey s = slam::read_survey_dir(out);
  EXPECT_EQ(s.pings.size(), 50u);
  EXPECT_EQ(s.sounding_count(false), 50u * 432u);
  EXPECT_EQ(s.geo.utm_zone, 20);
  EXPECT_NEAR(s.geo.origin_lat, 17.8471517, 1e-6);
}

TEST(Cli, ImportRejectsANonVendorFileAndWritesNothing) {
  TempDir dir;
  const auto bad = dir.path / "line1.all";
  io_vendor_test::spit(bad, {'n', 'o', 't', ' ', 'a', 'n', ' ', 'a', 'l', 'l', '\n'});
  const auto out = dir.path / "survey";
  const CliResult r = run_cli("import " + bad.string() + " --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.out;
  EXPECT_NE(r.out.find(bad.string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not a Kongsberg .all file"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

// Issue 4: `run` completes on the real EX1811 line and the Investigator file (little or no
// repeat coverage): it must say it found no overlapping pairs and still export a DEM.
class RunOnRealFile : public ::testing::TestWithParam<const char*> {};

TEST_P(RunOnRealFile, ImportThenRunExportsADem) {
  REQUIRE_SAMPLE(path, GetParam());
  TempDir dir;
  const auto survey = dir.path / "survey", out = dir.path / "run";
  ASSERT_EQ(run_cli("import " + path.string() + " --out " + survey.string()).status, 0);
  const CliResult r =
      run_cli("run --survey " + survey.string() + " --config " + std::string(BATHYSLAM_SOURCE_DIR) +
              "/configs/pipeline.yaml --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(" 0 overlapping pairs"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(out / "dem.tif"));
  EXPECT_TRUE(std::filesystem::exists(out / "nav_corrected.csv"));
  // The vendor file given directly to `run` gives the same outcome.
  const auto direct = dir.path / "direct";
  const CliResult d =
      run_cli("run --survey " + path.string() + " --config " + std::string(BATHYSLAM_SOURCE_DIR) +
              "/configs/pipeline.yaml --out " + direct.string());
  ASSERT_EQ(d.status, 0) << d.out;
  EXPECT_NE(d.out.find(" 0 overlapping pairs"), std::string::npos) << d.out;
  EXPECT_TRUE(std::filesystem::exists(direct / "dem.tif"));
}

INSTANTIATE_TEST_SUITE_P(
    Mbes, RunOnRealFile,
    ::testing::Values("gsf/ex1811_em302_line.gsf", "kongsberg-all/investigator_em710_fremantle.all",
                      "xtf/r2sonic2026_qinsy_line.xtf"),
    [](const ::testing::TestParamInfo<const char*>& i) {
      return std::string(i.index == 0 ? "ex1811" : i.index == 1 ? "investigator" : "r2sonic_xtf");
    });

}  // namespace
