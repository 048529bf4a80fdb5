// Hostile input, command level (issue 15): configuration validated at load, import that never
// mixes surveys, optimize that writes only on success, damaged vendor files gated with byte
// offsets, --out left as it was by a failed command, and a round trip import -> run ->
// evaluate whose every written file its own reader accepts. Damaged files are made here
// from the shared samples at run time.
#include <gtest/gtest.h>

#include <cstring>
#include <functional>
#include <sstream>

#include "core/output_dir.hpp"
#include "hostile/hostile_util.hpp"
#include "io/survey_csv.hpp"
#include "io/vendor.hpp"
#include "posegraph/g2o_io.hpp"
#include "support/test_util.hpp"

namespace {

using namespace hostile_test;
using slam_test::read_file;
using slam_test::run_bathyslam;
using slam_test::TempDir;
using slam_test::write_file;

const char* kNav = "time,x,y,depth,heading\n100,0,0,40,90\n101,1.5,0,40,90\n102,3,0,40,90\n";
const char* kPings = "ping,time,beam,along,across,depth\n1,100.5,0,0,-10,20\n1,100.5,1,0,10,20\n";

// ---- Configuration. ------------------------------------------------------------------

struct BadConfig {
  const char* name;
  const char* yaml;     ///< configuration file text ("" for none)
  const char* set;      ///< a --set argument ("" for none)
  const char* message;  ///< expected in the error
};

class HostileConfig : public ::testing::TestWithParam<BadConfig> {};

TEST_P(HostileConfig, IsRefusedAtLoadNamingTheKey) {
  const BadConfig& c = GetParam();
  TempDir d;
  write_file(d / "nav.csv", kNav);
  write_file(d / "pings.csv", kPings);
  std::string args = "run --survey " + q(d.path()) + " --out " + q(d / "out");
  if (*c.yaml) {
    write_file(d / "c.yaml", c.yaml);
    args += " --config " + q(d / "c.yaml");
  }
  if (*c.set) args += " --set '" + std::string(c.set) + "'";
  const auto r = run_bathyslam(args);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}

INSTANTIATE_TEST_SUITE_P(
    Cases, HostileConfig,
    ::testing::Values(
        BadConfig{"UnknownMethod", "registration:\n  method: bogus\n", "",
                  "config key 'registration.method': unknown value 'bogus' (allowed: icp, "
                  "point-to-plane, gicp"},
        BadConfig{"MethodWithEqualsViaSet", "", "registration.method=gicp=icp",
                  "config key 'registration.method': unknown value 'gicp=icp'"},
        BadConfig{"UnknownLoss", "graph:\n  loss: tukey\n", "",
                  "'graph.loss': unknown value 'tukey' (allowed: none, huber, cauchy)"},
        BadConfig{"UnknownSplit", "", "submaps.split=time",
                  "'submaps.split': unknown value 'time' (allowed: turns, pings, length)"},
        BadConfig{"NegativeIterations", "registration:\n  max_iterations: -5\n", "",
                  "'registration.max_iterations': must not be negative"},
        BadConfig{"ZeroIterations", "", "registration.max_iterations=0",
                  "'registration.max_iterations': must be at least 1"},
        BadConfig{"NanVoxel", "registration:\n  voxel_size: .nan\n", "",
                  "'registration.voxel_size': must be a finite number"},
        BadConfig{"InfVoxel", "", "registration.voxel_size=.inf",
                  "'registration.voxel_size': must be a finite number"},
        BadConfig{"TooManyThreads", "num_threads: 100000\n", "",
                  "'num_threads': must be 1 to 256, got 100000"},
        BadConfig{"DuplicateKey", "registration:\n  method: icp\n  method: gicp\n", "",
                  "'registration.method': given twice (lines 2 and 3)"},
        BadConfig{"DuplicateSection", "graph:\n  loss: none\ngraph:\n  loss: huber\n", "",
                  "'graph': given twice (lines 1 and 3)"},
        BadConfig{"NewlineInSet", "", "registration.method=icp\nnum_threads: 9",
                  "--set value must be one line"}),
    [](const ::testing::TestParamInfo<BadConfig>& i) { return std::string(i.param.name); });

TEST(HostileConfigFile, DirectoryAsConfigIsNamed) {
  TempDir d;
  fs::create_directories(d / "cfgdir");
  const auto r = run_bathyslam("run --survey " + q(d.path()) + " --config " + q(d / "cfgdir") +
                               " --out " + q(d / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cfgdir: is a directory, not a configuration file"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(HostileConfigFile, UnreadableConfigIsNamed) {
  TempDir d;
  const auto r = run_bathyslam("run --survey " + q(d.path()) + " --config " + q(d / "none.yaml") +
                               " --out " + q(d / "out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("none.yaml: no such configuration file"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "out"));
}

// ---- Damaged vendor files: gated with byte offsets, duplicates dropped. ------------------

std::vector<char> bytes_of(const fs::path& p) {
  const std::string s = read_file(p);
  return {s.begin(), s.end()};
}
void put_bytes(const fs::path& p, const std::vector<char>& b) {
  write_file(p, std::string(b.begin(), b.end()));
}

TEST(HostileVendor, ImplausibleTimesDepthAndAcrossDistanceAreDroppedWithOffsets) {
  const fs::path src = sample("kongsberg-kmall/em2042_ostend.kmall");
  REQUIRE_FILE(src);
  const slam::VendorFile clean = slam::read_vendor_file(src);
  ASSERT_GE(clean.pings.size(), 6u);
  std::vector<char> b = bytes_of(src);
  // #MRZ header: time_sec (u32) at +12. Ping 1 at time 0, ping 3 at 0xFFFFFFFF.
  const std::uint32_t zero = 0, ffff = 0xFFFFFFFFu;
  std::memcpy(&b[clean.pings[1].offset + 12], &zero, 4);
  std::memcpy(&b[clean.pings[3].offset + 12], &ffff, 4);
  // Ping 5: transducer depth 1e30 (pingInfo at body offset u16 @ +24; txTransducerDepth at +104).
  std::uint16_t info = 0;
  std::memcpy(&info, &b[clean.pings[5].offset + 24], 2);
  const float big = 1e30f;
  std::memcpy(&b[clean.pings[5].offset + 24 + info + 104], &big, 4);
  // Ping 2, first sounding: across-track 4.5e19 m (one flipped exponent bit).
  const float far = 4.5e19f;
  const std::size_t y =
      kmall_first_sounding(std::string(b.begin(), b.end()), clean.pings[2].offset) + 100;
  std::memcpy(&b[y], &far, 4);
  TempDir d;
  put_bytes(d / "damaged.kmall", b);
  const auto r = run_bathyslam("info " + q(d / "damaged.kmall"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("byte " + std::to_string(clean.pings[2].offset) + " (ping " +
                          std::to_string(clean.pings[2].id) +
                          ", beam 0): across-track distance impossible at its depth"),
            std::string::npos)
      << r.output;
  EXPECT_NE(
      r.output.find(std::to_string(clean.gates.total() + 4) + " implausible value(s) rejected"),
      std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("byte " + std::to_string(clean.pings[1].offset) +
                          ": ping time before 1980 or after 2100"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("byte " + std::to_string(clean.pings[5].offset) +
                          ": transducer depth out of range"),
            std::string::npos)
      << r.output;
  const slam::VendorFile gated = slam::read_vendor_file(d / "damaged.kmall");
  EXPECT_EQ(gated.pings.size(), clean.pings.size() - 3);
  EXPECT_EQ(gated.pings[1].beams.size() + 1, clean.pings[2].beams.size());
}

TEST(HostileVendor, FileConcatenatedWithItselfGivesEachPingOnce) {
  const fs::path src = sample("kongsberg-kmall/em2042_ostend.kmall");
  REQUIRE_FILE(src);
  std::vector<char> b = bytes_of(src);
  const std::vector<char> once = b;
  b.insert(b.end(), once.begin(), once.end());
  TempDir d;
  put_bytes(d / "twice.kmall", b);
  const slam::VendorFile one = slam::read_vendor_file(src);
  const slam::VendorFile two = slam::read_vendor_file(d / "twice.kmall");
  EXPECT_EQ(two.pings.size(), one.pings.size());
  ASSERT_EQ(two.gates.rejected.count("duplicate ping (same number, time and soundings)"), 1u);
  EXPECT_EQ(two.gates.rejected.at("duplicate ping (same number, time and soundings)"),
            static_cast<long>(one.pings.size()));
  const auto r = run_bathyslam("import " + q(d / "twice.kmall") + " --out " + q(d / "s"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("duplicate ping (same number, time and soundings): " +
                          std::to_string(one.pings.size())),
            std::string::npos)
      << r.output;
}

TEST(HostileVendor, ImportOfNothingReadableNamesTheFile) {
  TempDir d;
  std::string junk(4000, 'z');
  write_file(d / "junk.all", junk);
  const auto r = run_bathyslam("import " + q(d / "junk.all") + " --out " + q(d / "s"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("junk.all"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "s"));
}

TEST(HostileVendor, ImportOfAVendorFileWithoutPingsNamesTheFile) {
  // The case: "no pings in the given files", naming none. A .kmall holding only the
  // datagrams before its first ping (installation, runtime, position, attitude).
  const fs::path src = sample("kongsberg-kmall/em2042_ostend.kmall");
  REQUIRE_FILE(src);
  const slam::VendorFile clean = slam::read_vendor_file(src);
  TempDir d;
  write_file(d / "noping.kmall", read_file(src).substr(0, clean.pings[0].offset));
  const auto r = run_bathyslam("import " + q(d / "noping.kmall") + " --out " + q(d / "s"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no readable pings in " + (d / "noping.kmall").string()),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(d / "s"));
}

// ---- Never mix surveys. ----------------------------------------------------------------

TEST(HostileImport, NonEmptyDirectoryNeedsForceAndThenLosesStaleFiles) {
  const fs::path src = sample("kongsberg-all/em2040_snippet.all");
  REQUIRE_FILE(src);
  TempDir d;
  fs::create_directories(d / "s");
  for (const char* f : {"nav.csv", "pings.csv", "nav_truth.csv", "sim.yaml", "spikes.csv"})
    write_file(d / "s" / f, "old\n");
  auto r = run_bathyslam("import " + q(src) + " --out " + q(d / "s"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("output directory is not empty"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--force"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(d / "s" / "nav.csv"), "old\n");  // untouched
  r = run_bathyslam("import " + q(src) + " --out " + q(d / "s") + " --force");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"nav_truth.csv", "sim.yaml", "spikes.csv"})
    EXPECT_FALSE(fs::exists(d / "s" / f)) << f;
  EXPECT_NO_THROW(slam::read_survey_dir(d / "s"));
}

TEST(HostileImport, SecondCommandOnALockedOutputIsRefused) {
  const fs::path src = sample("kongsberg-all/em2040_snippet.all");
  REQUIRE_FILE(src);
  TempDir d;
  slam::OutputDir held(d / "s");  // another command is writing there
  const auto r = run_bathyslam("import " + q(src) + " --out " + q(d / "s"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("another bathyslam command (pid "), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(d / "s"));
}

// ---- optimize. --------------------------------------------------------------------------

TEST(HostileOptimize, OutEqualToInputIsRefusedAndTheInputKept) {
  TempDir d;
  const std::string g =
      "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
      "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\nFIX 0\n";
  write_file(d / "g.g2o", g);
  const auto r = run_bathyslam("optimize --g2o " + q(d / "g.g2o") + " --out " + q(d / "g.g2o"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--out is the input file"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(d / "g.g2o"), g);
}

TEST(HostileOptimize, CrossTermsAreRepairedWithAWarning) {
  TempDir d;
  write_file(d / "g.g2o",
             "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1.2 0 0 0 0 0 1\n"
             "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 100 0 0 30 0 0 100 0 0 30 0 100 0 0 30 1 0 0 1 0 1\n"
             "FIX 0\n");
  const auto r = run_bathyslam("optimize --g2o " + q(d / "g.g2o") + " --out " + q(d / "o.g2o"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: " + (d / "g.g2o").string() +
                          ": 1 edge(s) with an information matrix that is not positive definite "
                          "(first at line 3)"),
            std::string::npos)
      << r.output;
  const slam::PoseGraph out = slam::read_g2o((d / "o.g2o").string());
  EXPECT_NEAR(out.nodes[1].T_world_node.translation().x(), 1.0, 1e-6);
}

// ---- run: a failed run leaves --out as it was; hostile values do not crash. -----------------

class HostileRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    const auto r = run_bathyslam("simulate --scene pockmarks --seed 4 --out " + q(*dir_ / "s"));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  /// The simulated survey with pings.csv row `row` (1-based, after the header) given `across`.
  static fs::path damaged(const std::string& name, int row, const std::string& across) {
    const fs::path out = *dir_ / name;
    fs::create_directories(out);
    for (const auto& e : fs::directory_iterator(*dir_ / "s"))
      if (e.path().filename() != "pings.csv") fs::copy_file(e.path(), out / e.path().filename());
    std::istringstream in(read_file(*dir_ / "s" / "pings.csv"));
    std::ostringstream o;
    int n = 0;
    for (std::string line; std::getline(in, line); ++n) {
      if (n == row) {  // ping,time,beam,along,across,depth,flag
        std::vector<std::string> f;
        std::stringstream ss(line);
        for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
        f[4] = across;
        line = f[0];
        for (std::size_t i = 1; i < f.size(); ++i) line += "," + f[i];
      }
      o << line << "\n";
    }
    write_file(out / "pings.csv", o.str());
    return out;
  }
  /// The simulated survey with `file` replaced by edit(its text).
  static fs::path edited(const std::string& name, const std::string& file,
                         const std::function<std::string(const std::string&)>& edit) {
    const fs::path out = *dir_ / name;
    fs::create_directories(out);
    for (const auto& e : fs::directory_iterator(*dir_ / "s"))
      if (e.path().filename() != file) fs::copy_file(e.path(), out / e.path().filename());
    write_file(out / file, edit(read_file(*dir_ / "s" / file)));
    return out;
  }
  static TempDir* dir_;
};
TempDir* HostileRun::dir_ = nullptr;

TEST_F(HostileRun, FailedRunLeavesNoOutputDirectory) {
  const fs::path s = damaged("huge_dem", 100, "-3.5");
  const auto r = run_bathyslam("run --survey " + q(s) +
                               " --set output.dem_cell_size=0.0001 --out " + q(*dir_ / "out_fail"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("dem.tif: DEM of"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(*dir_ / "out_fail"));
  for (const auto& e : fs::directory_iterator(dir_->path()))
    EXPECT_EQ(e.path().filename().string().find("bathyslam-tmp"), std::string::npos) << e.path();
}

TEST_F(HostileRun, HugeAcrossDistanceIsGatedAndTheRunCompletes) {
  const fs::path s = damaged("huge_across", 100, "1e300");
  const auto r = run_bathyslam("run --survey " + q(s) + " --out " + q(*dir_ / "out_across"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("pings.csv: 1 implausible value(s) rejected (beam value out of range: "
                          "1); first at line 101"),
            std::string::npos)
      << r.output;
  for (const char* f : {"nav_corrected.csv", "dem.tif", "metrics.json"})
    EXPECT_TRUE(fs::exists(*dir_ / "out_across" / f)) << f;
  slam::GeoReference geo;
  EXPECT_NO_THROW(slam::read_nav_csv(*dir_ / "out_across" / "nav_corrected.csv", geo));
}

TEST_F(HostileRun, TruncatedGroundTruthIsRefusedByRunAndEvaluate) {
  const fs::path s = damaged("short_truth", 1, "-3.5");
  const std::string truth = read_file(s / "nav_truth.csv");
  std::size_t cut = 0;
  for (int i = 0; i < 50; ++i) cut = truth.find('\n', cut) + 1;
  write_file(s / "nav_truth.csv", truth.substr(0, cut));
  for (const std::string& cmd : {"run --out " + q(*dir_ / "out_truth"), std::string("evaluate")}) {
    const auto r = run_bathyslam(cmd + " --survey " + q(s));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("nav_truth.csv: covers times"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(*dir_ / "out_truth"));
}

TEST_F(HostileRun, HugeNavCoordinateIsGatedAndNavCorrectedStaysWhole) {
  // The cut row: x = 1e300 overflowed a 256-byte buffer in nav_corrected.csv.
  const fs::path s = edited("huge_nav", "nav.csv", [](const std::string& text) {
    std::size_t at = 0;
    for (int i = 0; i < 60; ++i) at = text.find('\n', at) + 1;  // row 60 (line 61)
    const std::size_t x = text.find(',', at) + 1, end = text.find(',', x);
    return text.substr(0, x) + "1e300" + text.substr(end);
  });
  const auto r = run_bathyslam("run --survey " + q(s) + " --out " + q(*dir_ / "out_nav"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("nav.csv: 1 implausible value(s) rejected (position out of range: 1); "
                          "first at line 61"),
            std::string::npos)
      << r.output;
  slam::GeoReference geo;
  std::vector<slam::NavSample> nav;
  ASSERT_NO_THROW(nav = slam::read_nav_csv(*dir_ / "out_nav" / "nav_corrected.csv", geo));
  EXPECT_EQ(nav.size(), 16304u);  // 16,305 rows, one rejected
}

TEST_F(HostileRun, ByteOrderMarkedCsvFilesAreRead) {
  auto bom = [](const std::string& text) { return "\xEF\xBB\xBF" + text; };
  const fs::path s = edited("bom", "pings.csv", bom);
  write_file(s / "nav.csv", bom(read_file(s / "nav.csv")));
  const auto r = run_bathyslam("evaluate --survey " + q(s));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("| dead reckoning |"), std::string::npos) << r.output;
}

TEST_F(HostileRun, BinaryPingsCsvIsNamedNotEchoedWhole) {
  const fs::path s = edited("binary", "pings.csv", [](const std::string&) {
    // 100 KB of bytes >= 0x80: no line break, comma or NUL, so all of it is one "header".
    std::string junk(100000, '\0');
    for (std::size_t i = 0; i < junk.size(); ++i)
      junk[i] = static_cast<char>(0x80 + (i * 7919) % 128);
    return junk;
  });
  const auto r = run_bathyslam("run --survey " + q(s) + " --out " + q(*dir_ / "out_binary"));
  EXPECT_EQ(r.exit_code, 2) << r.output.substr(0, 2000);
  EXPECT_NE(r.output.find("pings.csv"), std::string::npos) << r.output.substr(0, 2000);
  EXPECT_LT(r.output.size(), 1000u);
  EXPECT_FALSE(fs::exists(*dir_ / "out_binary"));
}

TEST(HostileOptimize, NotConvergedWritesNothing) {
  const fs::path g = slam_test::data_dir() / "posegraph" / "smallGrid3D.g2o";
  REQUIRE_FILE(g);
  TempDir d;
  write_file(d / "c.yaml", "graph:\n  max_iterations: 1\n");
  const auto r = run_bathyslam("optimize --g2o " + q(g) + " --init none --config " +
                               q(d / "c.yaml") + " --out " + q(d / "o.g2o"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("not written  " + (d / "o.g2o").string() + " (did not converge)"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(d / "o.g2o"));
}

TEST(HostileVendor, RunOnAKmallWithAHugeAcrossDistanceCompletes) {
  // The silent wrong result: one flipped bit gave a sounding 4.5e19 m across track and
  // `run` died with "cannot create std::vector larger than max_size()", naming nothing.
  const fs::path src = sample("kongsberg-kmall/em2042_ostend.kmall");
  REQUIRE_FILE(src);
  const slam::VendorFile clean = slam::read_vendor_file(src);
  Bytes b = read_file(src);
  put_f32(b, kmall_first_sounding(b, clean.pings[2].offset) + 100, 4.5e19f, false);
  TempDir d;
  write_file(d / "flip.kmall", b);
  const auto r = run_bathyslam("run --survey " + q(d / "flip.kmall") + " --out " + q(d / "o"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("flip.kmall: 1 implausible value(s) rejected"), std::string::npos)
      << r.output;
  for (const char* f : {"nav_corrected.csv", "dem.tif", "metrics.json"})
    EXPECT_TRUE(fs::exists(d / "o" / f)) << f;
}

// ---- Round trip: no command exits 0 after writing a file its own reader rejects. ---------

TEST(HostileRoundTrip, ImportRunEvaluateReadTheirOwnFiles) {
  const fs::path src = sample("kongsberg-all/em2040_snippet.all");
  REQUIRE_FILE(src);
  TempDir d;
  auto r = run_bathyslam("import " + q(src) + " --out " + q(d / "s"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  slam::Survey s;
  ASSERT_NO_THROW(s = slam::read_survey_dir(d / "s"));
  r = run_bathyslam("run --survey " + q(d / "s") + " --out " + q(d / "o"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<slam::NavSample> nav;
  slam::GeoReference geo = s.geo;
  ASSERT_NO_THROW(nav = slam::read_nav_csv(d / "o" / "nav_corrected.csv", geo));
  EXPECT_EQ(nav.size(), s.nav.size());
  const std::string metrics = read_file(d / "o" / "metrics.json");
  for (const char* bad : {": nan", ": -nan", ": inf", ": -inf"})
    EXPECT_EQ(metrics.find(bad), std::string::npos) << metrics;
  r = run_bathyslam("evaluate --survey " + q(d / "s") + " --nav " +
                    q(d / "o" / "nav_corrected.csv"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // run's resolved configuration is a configuration run accepts.
  r = run_bathyslam("run --survey " + q(d / "s") + " --config " + q(d / "o" / "config.yaml") +
                    " --out " + q(d / "o2"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
