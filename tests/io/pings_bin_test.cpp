// pings.bin (io/pings_bin.hpp): the binary form gives exactly the survey the CSV gives, and a
// damaged file is refused naming the file and the byte offset, by the library and the CLI.
#include "io/pings_bin.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "core/error.hpp"
#include "io/load_survey.hpp"
#include "io/survey_csv.hpp"
#include "sim/simulator.hpp"
#include "support/test_util.hpp"

namespace slam {
namespace {
namespace fs = std::filesystem;
using slam_test::read_file;
using slam_test::TempDir;
using slam_test::write_file;

// Equal pings; `time_tolerance` [s] for a survey that was not read from a CSV (pings.bin
// keeps the ping time at the CSV's 0.1 ms).
void expect_same_pings(const std::vector<Ping>& a, const std::vector<Ping>& b,
                       double time_tolerance = 0) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].id, b[i].id);
    if (time_tolerance == 0) {
      ASSERT_EQ(a[i].time, b[i].time);
    } else {
      ASSERT_NEAR(a[i].time, b[i].time, time_tolerance);
    }
    ASSERT_EQ(a[i].beams.size(), b[i].beams.size()) << "ping " << a[i].id;
    for (std::size_t j = 0; j < a[i].beams.size(); ++j) {
      const Beam &x = a[i].beams[j], &y = b[i].beams[j];
      ASSERT_EQ(x.beam, y.beam);
      ASSERT_EQ(x.flag, y.flag);
      ASSERT_EQ(x.along, y.along);
      ASSERT_EQ(x.across, y.across);
      ASSERT_EQ(x.depth, y.depth);
      ASSERT_EQ(x.sigma_vertical, y.sigma_vertical);
      ASSERT_EQ(x.sigma_horizontal, y.sigma_horizontal);
    }
  }
}

// A small simulated survey written as CSV, read back: the reference.
Survey csv_survey(const TempDir& d) {
  SimulationConfig c;
  c.scene = "pipeline";
  c.seed = 5;
  simulate_to_dir(c, d / "csv", PingsFormat::kCsv);
  return read_survey_dir(d / "csv");
}

TEST(PingsBin, RoundTripEqualsTheCsvSurveyExactly) {
  TempDir d;
  const Survey a = csv_survey(d);
  write_survey_dir(a, d / "bin", PingsFormat::kBinary);
  EXPECT_FALSE(fs::exists(d / "bin" / "pings.csv"));
  const Survey b = read_survey_dir(d / "bin");
  expect_same_pings(a.pings, b.pings);
  ASSERT_EQ(a.nav.size(), b.nav.size());
  for (std::size_t i = 0; i < a.nav.size(); ++i) ASSERT_EQ(a.nav[i].x, b.nav[i].x);
  // 20 bytes a ping, 16 a beam, 32 of header.
  EXPECT_EQ(fs::file_size(d / "bin" / "pings.bin"),
            32 + 20 * a.pings.size() + 16 * a.sounding_count(false));
}

TEST(PingsBin, SimulatedStraightToBinaryEqualsTheInMemorySurvey) {
  TempDir d;
  SimulationConfig c;
  c.scene = "pockmarks";
  c.seed = 9;
  simulate_to_dir(c, d.path(), PingsFormat::kBinary);
  expect_same_pings(simulate(c).survey.pings, read_survey_dir(d.path()).pings, 5e-5);
}

TEST(PingsBin, SigmasAreStoredWhenAnyBeamHasThem) {
  TempDir d;
  std::vector<Ping> pings = {{3, 10.5, {{0, 1, -2, 30, 0, 0.1f, 0.2f}, {7, 1, 2, 31, 4, 0, 0}}},
                             {4, 11.5, {}},
                             {9, 11.5, {{65535, -1, 0, 20, -3, 0.05f, 0.5f}}}};
  write_pings_bin(d / "p.bin", pings);
  PingsBinReader r(d / "p.bin");
  EXPECT_TRUE(r.has_sigmas());
  EXPECT_EQ(r.ping_count(), 3u);
  EXPECT_EQ(r.beam_count(), 3u);
  EXPECT_EQ(fs::file_size(d / "p.bin"), 32u + 3 * 20 + 3 * 24);
  expect_same_pings(pings, read_pings_bin(d / "p.bin"));
}

// Writes a small pings.bin and returns its bytes.
std::string small_file(const TempDir& d) {
  const std::vector<Ping> pings = {{1, 100.5, {{0, 0, -10, 20, 0}, {1, 0, 10, 20, 0}}},
                                   {2, 101.5, {{0, 0, -10, 21, 1}}}};
  write_pings_bin(d / "pings.bin", pings);
  return read_file(d / "pings.bin");
}

std::string error_reading(const fs::path& file) {
  try {
    read_pings_bin(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PingsBin, EveryTruncationIsRefusedWithFileAndOffset) {
  TempDir d;
  const std::string bytes = small_file(d);
  ASSERT_EQ(bytes.size(), 32u + 2 * 20 + 3 * 16);
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    write_file(d / "cut.bin", bytes.substr(0, cut));
    const std::string e = error_reading(d / "cut.bin");
    ASSERT_NE(e.find((d / "cut.bin").string() + ": byte "), std::string::npos)
        << "cut at " << cut << ": " << e;
    if (cut >= 32) {
      EXPECT_NE(e.find("truncated"), std::string::npos) << e;
    }
  }
}

TEST(PingsBin, DamagedHeadersAndRecordsAreNamed) {
  TempDir d;
  const std::string good = small_file(d);
  struct Case {
    std::size_t offset;
    std::string bytes, expect;
  };
  const std::uint32_t v2 = 2, bad_flags = 6, many = 1u << 30;
  const std::uint64_t beams4 = 4, pings1 = 1;
  const std::int64_t id0 = 0;
  const double t_back = 99.0;
  auto raw = [](const auto& v) { return std::string(reinterpret_cast<const char*>(&v), sizeof v); };
  const std::vector<Case> cases = {
      {0, "XSLMPNGS", "byte 0: not a pings.bin file"},
      {8, raw(v2), "byte 8: version 2"},
      {12, raw(bad_flags), "byte 12: unknown flags"},
      {24, raw(beams4), "truncated: the header announces 2 pings and 4 beams"},
      {16, raw(pings1), "bytes after the last ping"},
      {32 + 16, raw(many), "byte 48: ping 1 announces 1073741824 beams"},
      {32 + 20 + 32, raw(id0), "byte 84: ping 0 after ping 1 (ping numbers must increase)"},
      {32 + 20 + 32 + 8, raw(t_back), "byte 92: ping 2: ping time goes backwards"},
  };
  for (const Case& c : cases) {
    std::string bytes = good;
    bytes.replace(c.offset, c.bytes.size(), c.bytes);
    write_file(d / "bad.bin", bytes);
    const std::string e = error_reading(d / "bad.bin");
    EXPECT_NE(e.find(c.expect), std::string::npos) << "expected '" << c.expect << "', got " << e;
    EXPECT_EQ(e.rfind((d / "bad.bin").string(), 0), 0u) << e;
  }
  // A ping announcing more beams than the whole file holds.
  std::string bytes = good;
  const std::uint32_t four = 4;
  bytes.replace(32 + 16, 4, raw(four));
  write_file(d / "bad.bin", bytes);
  EXPECT_NE(error_reading(d / "bad.bin").find("more beams than the header announces"),
            std::string::npos)
      << error_reading(d / "bad.bin");
}

TEST(PingsBin, ABeamThatCannotBeStoredLeavesNothingWritten) {
  TempDir d;
  const std::vector<Ping> pings = {{1, 1, {{70000, 0, 0, 20, 0}}}};
  try {
    write_pings_bin(d / "pings.bin", pings);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("beam numbers 0..65535"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(d.path()));  // neither pings.bin nor its temporary
}

TEST(PingsBin, ADirectoryWithBothPingFilesIsRefused) {
  TempDir d;
  const Survey a = csv_survey(d);
  write_survey_dir(a, d / "csv", PingsFormat::kBinary);  // beside the pings.csv
  try {
    read_survey_dir(d / "csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("holds both pings.csv and pings.bin"), std::string::npos);
  }
}

TEST(PingsBin, TheCliRefusesADamagedFileAndWritesNothing) {
  TempDir d;
  const Survey a = csv_survey(d);
  write_survey_dir(a, d / "bin", PingsFormat::kBinary);
  const fs::path file = d / "bin" / "pings.bin";
  const std::string bytes = read_file(file);
  write_file(file, bytes.substr(0, bytes.size() - 5));
  for (const std::string& args :
       {"run --survey " + (d / "bin").string() + " --out " + (d / "out").string(),
        "info " + (d / "bin").string(), "info " + file.string()}) {
    const auto r = slam_test::run_bathyslam(args);
    EXPECT_NE(r.exit_code, 0) << args;
    EXPECT_NE(r.output.find(file.string() + ": byte "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(d / "out"));
}

TEST(PingsBin, ImportWritesItWithTheKmallSigmas) {
  const fs::path kmall = slam_test::data_dir() / "mbes/kongsberg-kmall/em2042_ostend.kmall";
  if (!fs::exists(kmall)) GTEST_SKIP() << "no sample data at " << kmall;
  TempDir d;
  const auto r = slam_test::run_bathyslam("import " + kmall.string() + " --format bin --out " +
                                          (d / "s").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(d / "s" / "pings.csv"));
  EXPECT_TRUE(PingsBinReader(d / "s" / "pings.bin").has_sigmas());
  expect_same_pings(load_survey(kmall).pings, read_survey_dir(d / "s").pings, 5e-5);
}

TEST(PingsBin, InfoCountsTheSurvey) {
  TempDir d;
  const Survey a = csv_survey(d);
  write_survey_dir(a, d / "bin", PingsFormat::kBinary);
  const auto r = slam_test::run_bathyslam("info " + (d / "bin").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("pings        " + std::to_string(a.pings.size())), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("soundings    " + std::to_string(a.sounding_count(false))),
            std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace slam
