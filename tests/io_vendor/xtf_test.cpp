// The XTF reader against the real QINSy / R2Sonic 2026 line (facts from
// ../shared/data/README.md, an independent reading), damaged copies of it, and the CLI.
#include "io/xtf.hpp"

#include <GeographicLib/Geodesic.hpp>
#include <algorithm>

#include "core/error.hpp"
#include "core/pose.hpp"
#include "io/survey_csv.hpp"
#include "io/vendor.hpp"
#include "io/vendor_summary.hpp"
#include "io_vendor/mbes_data.hpp"

namespace {
using namespace slam;
using io_vendor_test::CliResult;
using io_vendor_test::run_cli;
using io_vendor_test::slurp;
using io_vendor_test::TempDir;

const char* kLine = "xtf/r2sonic2026_qinsy_line.xtf";

/// Packet framing walked independently of the reader: offset, size and type of each.
struct Packet {
  std::size_t offset, size;
  int type;
};
std::vector<Packet> packets(const std::vector<std::uint8_t>& d) {
  std::vector<Packet> out;
  for (std::size_t o = 1024; o + 14 <= d.size();) {
    const std::size_t n =
        d[o + 10] | d[o + 11] << 8 | d[o + 12] << 16 | static_cast<std::size_t>(d[o + 13]) << 24;
    out.push_back({o, n, d[o + 2]});
    o += n;
  }
  return out;
}

TEST(Xtf, SampleLineMatchesIndependentReading) {
  REQUIRE_SAMPLE(path, kLine);
  EXPECT_EQ(vendor_format(path), VendorFormat::kXtf);
  const VendorFile f = read_vendor_file(path);
  const VendorSummary s = summarize(f);
  EXPECT_TRUE(f.skipped.empty()) << f.skipped.front().why;
  EXPECT_EQ(f.format, "xtf");
  EXPECT_EQ(s.sonar, "R2Sonic 2026");
  EXPECT_EQ(s.pings, 923);  // README: 923 bathymetry packets
  EXPECT_EQ(s.max_beams, 256);
  EXPECT_EQ(f.records.at("QinsyR2SonicBathy(65)"), 923);
  EXPECT_EQ(f.records.at("Attitude(3)"), s.attitude_samples);
  EXPECT_EQ(f.records.at("PosRawNavigation(107)"), s.fixes);
  EXPECT_GT(s.fixes, 900);
  // 48 s, about 30 m of straight line, about 10 m deep, swath about +-20 m.
  EXPECT_NEAR(s.last_time - s.first_time, 48.0, 1.0);
  EXPECT_NEAR(s.track_length_m, 30.0, 5.0);
  ASSERT_FALSE(s.depth_valid.empty);
  EXPECT_GT(s.depth_valid.min, 7.0);
  EXPECT_LT(s.depth_valid.max, 13.0);
  EXPECT_LT(s.across_valid.min, -17.0);
  EXPECT_GT(s.across_valid.min, -24.0);
  EXPECT_GT(s.across_valid.max, 17.0);
  EXPECT_LT(s.across_valid.max, 24.0);
  // Nadir beams (|across| < 1 m) sit near the line's 10 m.
  std::vector<double> nadir;
  for (const VendorPing& p : f.pings)
    for (const Beam& b : p.beams)
      if (b.flag == 0 && std::abs(b.across) < 1.0) nadir.push_back(b.depth);
  ASSERT_FALSE(nadir.empty());
  std::nth_element(nadir.begin(), nadir.begin() + nadir.size() / 2, nadir.end());
  EXPECT_NEAR(nadir[nadir.size() / 2], 10.0, 1.5);
  // 2015-07-08, San Francisco Bay.
  EXPECT_NEAR(s.first_time, 1436399535.9, 60.0);
  EXPECT_NEAR(s.first_lat, 37.757, 0.01);
  EXPECT_NEAR(s.first_lon, -122.38, 0.01);
}

TEST(Xtf, SampleLineGeoreferencesIntoOneStraightSurvey) {
  REQUIRE_SAMPLE(path, kLine);
  VendorReadReport report;
  const Survey s = read_vendor_files({path}, &report);
  ASSERT_EQ(s.pings.size(), 923u);
  EXPECT_EQ(s.geo.utm_zone, 10);
  EXPECT_TRUE(s.geo.north);
  ASSERT_EQ(s.nav.size(), 923u);
  const NavSample &a = s.nav.front(), &b = s.nav.back();
  EXPECT_NEAR(std::hypot(b.x - a.x, b.y - a.y), 30.0, 5.0);  // straight: chord ~ track
  // The track's direction agrees with the heading (about 251 deg) within 10 deg.
  const double course = std::fmod(rad2deg(std::atan2(b.x - a.x, b.y - a.y)) + 360.0, 360.0);
  EXPECT_NEAR(course, a.heading_deg, 10.0);
  EXPECT_EQ(report.files.at(0).pings, 923);
}

TEST(Xtf, TruncatedFileKeepsEveryWholePacketAndNamesTheCut) {
  REQUIRE_SAMPLE(path, kLine);
  std::vector<std::uint8_t> d = slurp(path);
  const std::vector<Packet> all = packets(d);
  std::size_t cut_ping = 0;  // a bathymetry packet near the middle, cut in half
  for (std::size_t k = all.size() / 2; k < all.size(); ++k)
    if (all[k].type == 65) {
      cut_ping = k;
      break;
    }
  d.resize(all[cut_ping].offset + all[cut_ping].size / 2);
  long pings_before = 0;
  for (std::size_t k = 0; k < cut_ping; ++k) pings_before += all[k].type == 65;
  const VendorFile f = parse_xtf(d.data(), d.size(), "cut.xtf");
  EXPECT_EQ(static_cast<long>(f.pings.size()), pings_before);
  ASSERT_EQ(f.skipped.size(), 1u);
  EXPECT_EQ(f.skipped[0].offset, all[cut_ping].offset);
  EXPECT_NE(f.skipped[0].why.find("past the end of the file"), std::string::npos)
      << f.skipped[0].why;
}

TEST(Xtf, GarbledPacketsAreSkippedWithTheirOffsetAndTheRestIsRead) {
  REQUIRE_SAMPLE(path, kLine);
  std::vector<std::uint8_t> d = slurp(path);
  const std::vector<Packet> all = packets(d);
  std::vector<std::size_t> pings;
  for (std::size_t k = 0; k < all.size(); ++k)
    if (all[k].type == 65) pings.push_back(k);
  ASSERT_GT(pings.size(), 300u);
  // 1. A broken magic: the packet is lost, the reader resynchronises on the next one.
  const Packet bad_magic = all[pings[100]];
  d[bad_magic.offset] = 0x00;
  // 2. A BTH0 section whose size runs past the packet: that ping is skipped.
  const Packet bad_section = all[pings[200]];
  const std::size_t h0_size = bad_section.offset + 256 + 12 + 2;
  d[h0_size] = 0xFF, d[h0_size + 1] = 0xF0;
  // 3. An impossible date in an attitude packet.
  std::size_t att = 0;
  for (std::size_t k = pings[250]; k < all.size(); ++k)
    if (all[k].type == 3) {
      att = k;
      break;
    }
  d[all[att].offset + 56] = 13;  // month
  const VendorFile f = parse_xtf(d.data(), d.size(), "garbled.xtf");
  EXPECT_EQ(f.pings.size(), pings.size() - 2);
  ASSERT_EQ(f.skipped.size(), 3u);
  EXPECT_EQ(f.skipped[0].offset, bad_magic.offset);
  EXPECT_NE(f.skipped[0].why.find("0xFACE"), std::string::npos) << f.skipped[0].why;
  EXPECT_NE(f.skipped[0].why.find("skipped " + std::to_string(bad_magic.size) + " bytes"),
            std::string::npos)
      << f.skipped[0].why;
  EXPECT_EQ(f.skipped[1].offset, bad_section.offset);
  EXPECT_NE(f.skipped[1].why.find("QinsyR2SonicBathy(65) packet: BTH0 section 'H0'"),
            std::string::npos)
      << f.skipped[1].why;
  EXPECT_EQ(f.skipped[2].offset, all[att].offset);
  EXPECT_NE(f.skipped[2].why.find("invalid date/time"), std::string::npos) << f.skipped[2].why;
}

TEST(Xtf, FlippedBytesNeverCrashOrLoseMoreThanTheirPacket) {
  REQUIRE_SAMPLE(path, kLine);
  const std::vector<std::uint8_t> clean = slurp(path);
  const std::vector<Packet> all = packets(clean);
  for (std::size_t k = 0; k < all.size(); k += 97) {
    std::vector<std::uint8_t> d = clean;
    for (std::size_t o = all[k].offset; o < all[k].offset + all[k].size; o += 7) d[o] ^= 0x5A;
    const VendorFile f = parse_xtf(d.data(), d.size(), "flipped.xtf");
    EXPECT_GE(f.pings.size(), 923u - 1u) << "packet " << k;
    EXPECT_FALSE(f.skipped.empty()) << "packet " << k;
    for (const SkippedRecord& r : f.skipped) EXPECT_LT(r.offset, d.size());
  }
}

TEST(Xtf, NotAnXtfFileIsAnInputErrorNamingTheFile) {
  std::vector<std::uint8_t> d(600, 0);
  d[0] = 123;
  try {
    parse_xtf(d.data(), d.size(), "short.xtf");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("short.xtf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not an XTF file"), std::string::npos) << e.what();
  }
}

TEST(XtfCli, InfoPrintsSonarPingsTimeSpanAndPacketCounts) {
  REQUIRE_SAMPLE(path, kLine);
  const CliResult r = run_cli("info " + path.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("R2Sonic 2026"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("923 (up to 256 beams)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("QinsyR2SonicBathy(65) 923"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2015-07-08T23:52"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("skipped (damaged)      0"), std::string::npos) << r.out;
}

TEST(XtfCli, ImportWritesASurveyThatReadsBack) {
  REQUIRE_SAMPLE(path, kLine);
  TempDir dir;
  const auto out = dir.path / "survey";
  const CliResult r = run_cli("import " + path.string() + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  const Survey s = read_survey_dir(out);
  EXPECT_EQ(s.pings.size(), 923u);
  EXPECT_EQ(s.geo.utm_zone, 10);
}

}  // namespace
