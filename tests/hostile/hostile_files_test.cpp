// Hostile input, library level (issue 15): writers that cannot overflow, JSON that stays
// JSON, raster sizes checked before allocation, the CSV plausibility gates, the BOM, capped
// echoes, nav_truth coverage, the lock and the staging of --out, and g2o information repair.
// Every damaged file is made here at run time, none is committed.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "core/output_dir.hpp"
#include "io/survey_csv.hpp"
#include "mapping/map_writers.hpp"
#include "pipeline/run_outputs.hpp"
#include "posegraph/g2o_io.hpp"
#include "support/scenes.hpp"
#include "support/test_util.hpp"

namespace slam {
namespace {

using slam_test::read_file;
using slam_test::TempDir;
using slam_test::write_file;

const char* const kNav = slam_test::kTinyNav;
const char* const kPings = slam_test::kTinyPings;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

long count_lines(const std::string& s) { return std::count(s.begin(), s.end(), '\n'); }

// ---- Safe writers. -------------------------------------------------------------------

TEST(HostileWriters, PingRowsWithHugeValuesStayWholeAndReadBack) {
  Survey s;
  s.nav = {{100, 0, 0, 40, 90}, {102, 3, 0, 40, 90}};
  Ping p{1, 100.5, {}};
  for (int i = 0; i < 4; ++i) p.beams.push_back(Beam{i, 0, 5.0f * i, 20, 0});
  p.beams[1].across = 3.4e38f;  // the .all beam value that overflowed the 160-byte row
  p.beams[2].depth = -3.4e38f;
  s.pings.push_back(p);
  TempDir d;
  write_survey_dir(s, d.path());
  const std::string text = read_file(d / "pings.csv");
  EXPECT_EQ(text.find('\0'), std::string::npos);
  EXPECT_EQ(count_lines(text), 5);                // header + one line per beam, none merged
  const Survey back = read_survey_dir(d.path());  // its own reader takes it
  ASSERT_EQ(back.pings.size(), 1u);
  EXPECT_EQ(back.pings[0].beams.size(), 2u);  // the two impossible beams are gated out
}

TEST(HostileWriters, NavRowsWithHugeCoordinatesAreNotCut) {
  std::vector<NavSample> nav = {{100, 1e300, -1e300, 40, 90}, {101, 0, 0, 40, 90}};
  TempDir d;
  write_nav_csv(d / "nav.csv", nav, false, {});
  const std::string text = read_file(d / "nav.csv");
  EXPECT_EQ(count_lines(text), 3) << text.substr(0, 400);
  EXPECT_NE(text.find("\n101.0000,0.0000,0.0000,40.0000,90.00000,"), std::string::npos);
}

TEST(HostileWriters, MetricsJsonWritesNonFiniteAsNullAndSaysSo) {
  PipelineResult r;
  r.metrics_dr.has_truth = true;
  r.metrics_dr.submap_ate.ate_rms = std::numeric_limits<double>::quiet_NaN();
  r.metrics_optimized.consistency.rms = std::numeric_limits<double>::infinity();
  r.warnings = {"a \"quoted\"\nwarning"};
  const MetricsJson j = metrics_json_document(r);
  EXPECT_EQ(j.text.find("nan"), std::string::npos) << j.text;
  EXPECT_EQ(j.text.find("inf"), std::string::npos) << j.text;
  EXPECT_NE(j.text.find("\"submap_ate_rms\": null"), std::string::npos) << j.text;
  EXPECT_NE(j.text.find("a \\\"quoted\\\"\\nwarning"), std::string::npos) << j.text;
  ASSERT_EQ(j.null_keys.size(), 2u);
  EXPECT_EQ(j.null_keys[0], "maps.dead_reckoning.submap_ate_rms");
  EXPECT_EQ(j.null_keys[1], "maps.optimized.consistency_rms");
}

TEST(HostileWriters, OversizedDemIsRefusedBeforeAllocation) {
  TempDir d;
  const std::vector<std::vector<Eigen::Vector3d>> maps = {
      {Eigen::Vector3d(0, 0, -20), Eigen::Vector3d(1e300, 5, -20)}};
  const std::string e = error_of([&] { write_dem_geotiff(d / "dem.tif", maps, 1.0, {}); });
  EXPECT_NE(e.find("dem.tif: DEM of"), std::string::npos) << e;
  EXPECT_NE(e.find("exceeds the limit"), std::string::npos) << e;
  EXPECT_TRUE(std::filesystem::is_empty(d.path()));
}

// ---- The CSV loader: gates, BOM, echoes, ground truth. ---------------------------------

TEST(HostileCsv, ImplausibleBeamsAreDroppedWithTheirLineNotFatal) {
  TempDir d;
  write_file(d / "nav.csv", kNav);
  write_file(d / "pings.csv", std::string(kPings) +
                                  "3,101.7,0,0,1e300,20,0\n3,101.7,1,1e6,0,20,0\n"
                                  "3,101.7,2,0,1,1e30,0\n3,101.7,3,0,4,22,0\n");
  std::ostringstream log;
  const Survey s = read_survey_dir(d.path(), &log);
  ASSERT_EQ(s.pings.size(), 3u);
  EXPECT_EQ(s.pings[2].beams.size(), 1u);
  EXPECT_EQ(s.pings[2].beams[0].beam, 3);
  EXPECT_NE(log.str().find("pings.csv: 3 implausible value(s) rejected"), std::string::npos)
      << log.str();
  EXPECT_NE(log.str().find("line 5: "), std::string::npos) << log.str();
}

TEST(HostileCsv, ImplausibleNavRowsAreDropped) {
  TempDir d;
  write_file(d / "nav.csv", std::string(kNav) + "103.0,1e300,0,40,90\n104.0,6,0,40,90\n");
  write_file(d / "pings.csv", kPings);
  std::ostringstream log;
  const Survey s = read_survey_dir(d.path(), &log);
  EXPECT_EQ(s.nav.size(), 4u);
  EXPECT_NE(log.str().find("nav.csv: 1 implausible value(s) rejected (position out of range: 1); "
                           "first at line 5"),
            std::string::npos)
      << log.str();
}

TEST(HostileCsv, Utf8ByteOrderMarkIsAccepted) {
  TempDir d;
  write_file(d / "nav.csv", "\xEF\xBB\xBF" + std::string(kNav));
  write_file(d / "pings.csv", "\xEF\xBB\xBF" + std::string(kPings));
  const Survey s = read_survey_dir(d.path());
  EXPECT_EQ(s.nav.size(), 3u);
  EXPECT_EQ(s.pings.size(), 2u);
}

TEST(HostileCsv, BinaryFileIsNamedNotEchoed) {
  TempDir d;
  write_file(d / "nav.csv", kNav);
  std::string junk(100000, '\0');
  for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<char>((i * 7919) % 251);
  write_file(d / "pings.csv", junk);
  const std::string e = error_of([&] { read_survey_dir(d.path()); });
  EXPECT_NE(e.find("pings.csv"), std::string::npos) << e.substr(0, 300);
  EXPECT_LT(e.size(), 600u);
}

TEST(HostileCsv, LongTextFieldIsEchoedCapped) {
  TempDir d;
  write_file(d / "nav.csv", kNav);
  write_file(d / "pings.csv",
             std::string(kPings) + "3,101.7,0,0," + std::string(50000, 'x') + ",20,0\n");
  const std::string e = error_of([&] { read_survey_dir(d.path()); });
  EXPECT_NE(e.find("pings.csv:5: column 'across': not a number"), std::string::npos)
      << e.substr(0, 300);
  EXPECT_LT(e.size(), 600u);
}

TEST(HostileCsv, PositionOutsideTheSurveysUtmZoneNamesItsLine) {
  TempDir d;
  write_file(d / "nav.csv", "time,lat,lon,depth,heading\n100,51.1,2.9,0,0\n101,89.5,2.9,0,0\n");
  write_file(d / "pings.csv", kPings);
  const std::string e = error_of([&] { read_survey_dir(d.path()); });
  EXPECT_NE(e.find("nav.csv:3: lat, lon cannot be projected into UTM zone 31"), std::string::npos)
      << e;
}

TEST(HostileCsv, GroundTruthNotCoveringTheNavigationIsRefused) {
  TempDir d;
  write_file(d / "nav.csv", kNav);
  write_file(d / "pings.csv", kPings);
  write_file(d / "nav_truth.csv", "time,x,y,depth,heading\n100.0,0,0,40,90\n101.0,1.5,0,40,90\n");
  const std::string e = error_of([&] { read_survey_dir(d.path()); });
  EXPECT_NE(e.find("nav_truth.csv: covers times [100.000, 101.000] (2 rows), not the nav.csv "
                   "time span [100.000, 102.000]"),
            std::string::npos)
      << e;
}

// ---- --out: staged, locked. ------------------------------------------------------------

TEST(HostileOutput, UncommittedOutputLeavesNoDirectory) {
  TempDir d;
  {
    OutputDir out(d / "run");
    write_file(out.staging() / "a.csv", "x\n");
  }  // a failed command: never committed
  EXPECT_FALSE(std::filesystem::exists(d / "run"));
  EXPECT_TRUE(std::filesystem::is_empty(d.path()));
}

TEST(HostileOutput, CommitMovesFilesAndRemovesOwnedStaleOnes) {
  TempDir d;
  std::filesystem::create_directories(d / "run");
  write_file(d / "run" / "sim.yaml", "old\n");
  write_file(d / "run" / "mine.txt", "keep\n");
  {
    OutputDir out(d / "run");
    write_file(out.staging() / "nav.csv", "new\n");
    out.remove_on_commit("sim.yaml");
    out.remove_on_commit("nav.csv");
    out.commit();
  }
  EXPECT_EQ(read_file(d / "run" / "nav.csv"), "new\n");
  EXPECT_FALSE(std::filesystem::exists(d / "run" / "sim.yaml"));
  EXPECT_TRUE(std::filesystem::exists(d / "run" / "mine.txt"));
  const auto entries = std::distance(std::filesystem::directory_iterator(d.path()),
                                     std::filesystem::directory_iterator());
  EXPECT_EQ(entries, 1);  // no staging directory left
}

TEST(HostileOutput, SecondWriterOfOneDirectoryIsRefused) {
  TempDir d;
  OutputDir first(d / "run");
  const std::string e = error_of([&] { OutputDir second(d / "run/"); });
  EXPECT_NE(e.find("another bathyslam command (pid "), std::string::npos) << e;
  EXPECT_NE(e.find("is writing to this output directory"), std::string::npos) << e;
}

// ---- g2o. --------------------------------------------------------------------------------

const char* kVertices =
    "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n"
    "VERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n";

TEST(HostileG2o, IndefiniteCrossTermsWithDefiniteBlocksAreRepaired) {
  // Translation block 100 I, rotation block I, cross terms 30: the 6x6 is indefinite
  // (Schur complement 1 - 900/100 < 0), each block is positive definite.
  std::istringstream in(std::string(kVertices) +
                        "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 100 0 0 30 0 0 100 0 0 30 0 100 0 0 30 "
                        "1 0 0 1 0 1\n");
  G2oReadReport report;
  const PoseGraph g = parse_g2o(in, "cross.g2o", &report);
  EXPECT_EQ(report.repaired_information, 1);
  EXPECT_EQ(report.first_repaired_line, 3);
  ASSERT_EQ(g.edges.size(), 1u);
  EXPECT_EQ(g.edges[0].information(0, 3), 0.0);
  EXPECT_EQ(g.edges[0].information(0, 0), 100.0);
}

TEST(HostileG2o, IndefiniteBlockIsStillRefused) {
  std::istringstream in(
      std::string(kVertices) +
      "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 -1 0 0 1 0 1\n");
  const std::string e = error_of([&] { parse_g2o(in, "bad.g2o"); });
  EXPECT_NE(e.find("bad.g2o:3: information matrix is not positive definite, nor are its "
                   "translation and rotation blocks"),
            std::string::npos)
      << e;
}

TEST(HostileG2o, NonFiniteValueNamesItsLine) {
  std::istringstream in("VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 nan 0 0 0 0 0 1\n");
  const std::string e = error_of([&] { parse_g2o(in, "nan.g2o"); });
  EXPECT_NE(e.find("nan.g2o:2: field 2 'nan' is not a finite number"), std::string::npos) << e;
}

}  // namespace
}  // namespace slam
