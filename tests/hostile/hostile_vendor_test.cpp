// Hostile input in the vendor readers (issue 15): implausible sound speeds and unknown datagram
// versions rejected and counted with byte offsets, rejected position fixes and attitude samples
// reported with the offset of their record, pings repeated across files dropped with a count,
// and damaged beam values that never reach a written survey. Every damaged file is made here at
// run time from the shared samples.
#include <gtest/gtest.h>

#include "hostile/hostile_util.hpp"
#include "io/survey_csv.hpp"
#include "io/vendor.hpp"
#include "support/test_util.hpp"

namespace {

using namespace hostile_test;
using slam_test::read_file;
using slam_test::run_bathyslam;
using slam_test::TempDir;
using slam_test::write_file;

/// `bathyslam info` of `bytes` written as d/name (exit status 0 asserted by the caller).
slam_test::CommandResult info_of(const TempDir& d, const std::string& name, const Bytes& bytes) {
  write_file(d / name, bytes);
  return run_bathyslam("info " + q(d / name));
}

const char* const kSoundSpeed = "sound speed at the transducer outside 1400-1600 m/s";

// ---- Kongsberg .all: datagrams walked here, independently of the reader. ------------------

struct AllFile {
  Bytes b;
  bool be = false;  // byte order of the file
  std::uint32_t length(std::size_t at) const { return get_u32(b, at, be); }
  /// Offsets of the datagrams of `type`, in file order.
  std::vector<std::size_t> datagrams(char type) const {
    std::vector<std::size_t> out;
    for (std::size_t o = 0; o + 8 <= b.size(); o += length(o) + 4)
      if (b[o + 5] == type) out.push_back(o);
    return out;
  }
  /// Recomputes the checksum of the datagram at `at`, so only its content is wrong.
  void fix_checksum(std::size_t at) {
    const std::size_t len = length(at);
    unsigned sum = 0;
    for (std::size_t i = at + 5; i < at + 4 + len - 3; ++i) sum += static_cast<unsigned char>(b[i]);
    put_u16(b, at + 4 + len - 2, sum & 0xFFFF, be);
  }
};

AllFile load_all(const fs::path& p) {
  AllFile f{read_file(p)};
  f.be = get_u32(f.b, 0, false) > f.b.size();
  return f;
}

TEST(HostileVendorGates, AllSoundSpeedOutOfRangeRejectsThePingWithItsOffset) {
  const fs::path src = sample("kongsberg-all/em2040_snippet.all");
  REQUIRE_FILE(src);
  AllFile f = load_all(src);
  const auto pings = f.datagrams('X');
  ASSERT_EQ(pings.size(), 8u);
  put_u16(f.b, pings[2] + 22, 9000, f.be);  // 900.0 m/s
  put_u16(f.b, pings[5] + 22, 0, f.be);     // 0 m/s
  f.fix_checksum(pings[2]), f.fix_checksum(pings[5]);
  TempDir d;
  const auto r = info_of(d, "ss.all", f.b);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (std::size_t k : {2, 5}) EXPECT_TRUE(names_offset(r.output, pings[k], kSoundSpeed));
  EXPECT_NE(r.output.find("(sound speed at the transducer outside 1400-1600 m/s: 2)"),
            std::string::npos)
      << r.output;
  const slam::VendorFile gated = slam::read_vendor_file(d / "ss.all");
  EXPECT_EQ(gated.pings.size(), 6u);
  for (const slam::VendorPing& p : gated.pings)
    EXPECT_TRUE(p.offset != pings[2] && p.offset != pings[5]);
}

TEST(HostileVendorGates, AllBeamValueOf3e38IsGatedAndImportWritesASurveyItsReaderTakes) {
  // The corrupt-output case: a beam of 3.4e38 m wrote NUL bytes into pings.csv.
  const fs::path src = sample("kongsberg-all/em2040_snippet.all");
  REQUIRE_FILE(src);
  AllFile f = load_all(src);
  const auto pings = f.datagrams('X');
  ASSERT_EQ(pings.size(), 8u);
  put_f32(f.b, pings[3] + 40 + 20 * 5, 3.4e38f, f.be);   // beam 5 depth
  put_f32(f.b, pings[4] + 40 + 20 * 7 + 4, 1e6f, f.be);  // beam 7 across: 1,000 km
  f.fix_checksum(pings[3]), f.fix_checksum(pings[4]);
  TempDir d;
  write_file(d / "beam.all", f.b);
  const auto r = run_bathyslam("import " + q(d / "beam.all") + " --out " + q(d / "s"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("byte " + std::to_string(pings[3]) + " (ping "), std::string::npos)
      << r.output;
  const std::string text = read_file(d / "s" / "pings.csv");
  EXPECT_EQ(text.find('\0'), std::string::npos);
  slam::Survey s;
  ASSERT_NO_THROW(s = slam::read_survey_dir(d / "s"));
  EXPECT_EQ(s.pings.size(), 4u);  // 8 XYZ 88 datagrams: 4 pings of two heads
  EXPECT_EQ(s.sounding_count(false), 8u * 256u - 2u);
}

// ---- Kongsberg .kmall. ---------------------------------------------------------------------

TEST(HostileVendorGates, KmallSoundSpeedAndUnknownMrzVersionAreRejectedWithOffsets) {
  const fs::path src = sample("kongsberg-kmall/em2042_ostend.kmall");
  REQUIRE_FILE(src);
  const slam::VendorFile clean = slam::read_vendor_file(src);
  ASSERT_EQ(clean.pings.size(), 6u);
  Bytes b = read_file(src);
  // #MRZ: dgmVersion (u8) at +8; pingInfo at body (+24) + u16 @ body; sound speed at info +100.
  const std::size_t p1 = clean.pings[1].offset, p3 = clean.pings[3].offset;
  const std::size_t info = get_u16(b, p1 + 24, false);
  put_f32(b, p1 + 24 + info + 100, 15000.f, false);
  b[p3 + 8] = 99;
  TempDir d;
  const auto r = info_of(d, "v.kmall", b);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(names_offset(r.output, p1, kSoundSpeed));
  EXPECT_TRUE(names_offset(r.output, p3, "#MRZ datagram version 99 not known (read: 0 to 3)"));
  const slam::VendorFile gated = slam::read_vendor_file(d / "v.kmall");
  EXPECT_EQ(gated.pings.size(), 4u);
  EXPECT_EQ(gated.gates.rejected.at("#MRZ datagram version 99 not known (read: 0 to 3)"), 1);
}

TEST(HostileVendorGates, KmallPositionOfAnUnknownVersionIsNotRead) {
  const fs::path src = sample("kongsberg-kmall/em2042_ostend.kmall");
  REQUIRE_FILE(src);
  const slam::VendorFile clean = slam::read_vendor_file(src);
  Bytes b = read_file(src);
  std::vector<std::size_t> spo;
  for (std::size_t o = 0; o + 8 <= b.size(); o += get_u32(b, o, false))
    if (b.compare(o + 4, 4, "#SPO") == 0) spo.push_back(o);
  ASSERT_EQ(spo.size(), 3u);
  b[spo[0] + 8] = 4;
  TempDir d;
  write_file(d / "spo.kmall", b);
  const slam::VendorFile gated = slam::read_vendor_file(d / "spo.kmall");
  EXPECT_EQ(gated.fixes.size() + 1, clean.fixes.size());
  EXPECT_NE(gated.gates.summary().find("byte " + std::to_string(spo[0]) +
                                       ": #SPO datagram version 4 not known (read: 0)"),
            std::string::npos)
      << gated.gates.summary();
}

TEST(HostileVendorGates, KmallFixAndAttitudeOutOfRangeAreReportedWithTheirRecordsOffset) {
  const fs::path src = sample("kongsberg-kmall/em2042_ostend.kmall");
  REQUIRE_FILE(src);
  const slam::VendorFile clean = slam::read_vendor_file(src);
  Bytes b = read_file(src);
  std::vector<std::size_t> spo, skm;
  for (std::size_t o = 0; o + 8 <= b.size(); o += get_u32(b, o, false)) {
    if (b.compare(o + 4, 4, "#SPO") == 0) spo.push_back(o);
    if (b.compare(o + 4, 4, "#SKM") == 0) skm.push_back(o);
  }
  ASSERT_EQ(spo.size(), 3u);
  ASSERT_EQ(skm.size(), 2u);
  put_u32(b, spo[1] + 12, 100, false);  // header time_sec: 1970-01-01T00:01:40Z
  // #SKM: info at +20 (u16 size), samples after it; roll (f32) at +40 in the first sample.
  const std::size_t sample0 = skm[1] + 20 + get_u16(b, skm[1] + 20, false);
  put_f32(b, sample0 + 40, 1e10f, false);
  TempDir d;
  const auto r = info_of(d, "nav.kmall", b);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(names_offset(r.output, spo[1], "position fix time or coordinates out of range"));
  EXPECT_TRUE(names_offset(r.output, skm[1], "attitude sample out of range"));
  const slam::VendorFile gated = slam::read_vendor_file(d / "nav.kmall");
  EXPECT_EQ(gated.fixes.size() + 1, clean.fixes.size());
  EXPECT_EQ(gated.attitude.size() + 1, clean.attitude.size());
  EXPECT_EQ(gated.pings.size(), clean.pings.size());  // the pings keep the other fixes
}

// ---- GSF. -------------------------------------------------------------------------------------

/// Offset of the first subrecord `id` of the GSF ping record at `at` (no checksum in the
/// samples: 8-byte record header, 56-byte v3 ping header), or 0.
std::size_t gsf_subrecord(const Bytes& b, std::size_t at, int id) {
  const std::size_t size = get_u32(b, at, true), end = at + 8 + size;
  for (std::size_t o = at + 8 + 56; o + 4 <= end;) {
    const std::uint32_t w = get_u32(b, o, true);
    if (static_cast<int>(w >> 24) == id) return o;
    if (w == 0) break;
    o += 4 + (w & 0xFFFFFF);
  }
  return 0;
}

TEST(HostileVendorGates, GsfSurfaceSoundSpeedOutOfRangeRejectsThePing) {
  const fs::path src = sample("gsf/ex1811_em302_line.gsf");
  REQUIRE_FILE(src);
  const slam::VendorFile clean = slam::read_vendor_file(src);
  ASSERT_EQ(clean.pings.size(), 50u);
  Bytes b = read_file(src);
  const std::size_t at = clean.pings[10].offset, em4 = gsf_subrecord(b, at, 134);
  ASSERT_NE(em4, 0u);
  EXPECT_EQ(get_u16(b, em4 + 4 + 6, true), 15430);  // 1543.0 m/s, as the sample holds
  put_u16(b, em4 + 4 + 6, 20000, true);             // 2000.0 m/s
  TempDir d;
  const auto r = info_of(d, "ss.gsf", b);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(names_offset(r.output, at, kSoundSpeed));
  EXPECT_EQ(slam::read_vendor_file(d / "ss.gsf").pings.size(), 49u);
}

TEST(HostileVendorGates, GsfOfAnUnknownVersionIsCountedNotReadAndImportNamesTheFile) {
  const fs::path src = sample("gsf/gsfpy_test_data.gsf");
  REQUIRE_FILE(src);
  Bytes b = read_file(src);
  ASSERT_EQ(b.compare(8, 10, "GSF-v03.06"), 0);
  b.replace(8, 10, "GSF-v09.00");
  TempDir d;
  write_file(d / "v9.gsf", b);
  const slam::VendorFile f = slam::read_vendor_file(d / "v9.gsf");
  EXPECT_TRUE(f.pings.empty());
  EXPECT_EQ(f.gates.rejected.at("GSF version 'GSF-v09.00' not known (read: v01 to v03)"), 1);
  EXPECT_EQ(f.gates.rejected.at("SwathBathymetryPing record of an unknown GSF version"), 4);
  const auto r = run_bathyslam("import " + q(d / "v9.gsf") + " --out " + q(d / "s"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no readable pings in " + (d / "v9.gsf").string()), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("byte 0: GSF version 'GSF-v09.00' not known"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(d / "s"));
}

// ---- XTF. -------------------------------------------------------------------------------------

TEST(HostileVendorGates, XtfSoundSpeedAndUnknownBathymetryVersionAreRejectedWithOffsets) {
  const fs::path src = sample("xtf/r2sonic2026_qinsy_line.xtf");
  REQUIRE_FILE(src);
  const slam::VendorFile clean = slam::read_vendor_file(src);
  ASSERT_EQ(clean.pings.size(), 923u);
  Bytes b = read_file(src);
  // Ping 100: both sound speeds zeroed (ping header f32 @ +32; BTH0 section H0 f32 @ +44,
  // big-endian). Ping 200: "BTH0" -> "BTH7".
  const std::size_t p100 = clean.pings[100].offset, p200 = clean.pings[200].offset;
  put_f32(b, p100 + 32, 0.f, false);
  const std::size_t bth = p100 + 256, bth_size = get_u32(b, bth + 4, true);
  bool h0 = false;
  for (std::size_t i = 12; i + 4 <= bth_size; i += get_u16(b, bth + i + 2, true))
    if (b.compare(bth + i, 2, "H0") == 0) put_f32(b, bth + i + 44, 0.f, true), h0 = true;
  ASSERT_TRUE(h0);
  b[p200 + 256 + 3] = '7';
  TempDir d;
  const auto r = info_of(d, "v.xtf", b);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(names_offset(r.output, p100, kSoundSpeed));
  EXPECT_TRUE(
      names_offset(r.output, p200, "R2Sonic bathymetry version 'BTH7' not known (read: BTH0)"));
  EXPECT_EQ(slam::read_vendor_file(d / "v.xtf").pings.size(), 921u);
}

// ---- Pings repeated across files. ------------------------------------------------------------

TEST(HostileVendorDuplicates, SameFileImportedTwiceGivesEachPingOnceWithACount) {
  const fs::path src = sample("kongsberg-all/em2040_snippet.all");
  REQUIRE_FILE(src);
  TempDir d;
  fs::copy_file(src, d / "copy.all");
  const auto r =
      run_bathyslam("import " + q(src) + " " + q(d / "copy.all") + " --out " + q(d / "s"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("8 duplicate ping(s) across files dropped; first: "), std::string::npos)
      << r.output;
  const slam::VendorFile one = slam::read_vendor_file(src);
  EXPECT_NE(r.output.find(" (ping " + std::to_string(one.pings[0].id) + ") repeats "),
            std::string::npos)
      << r.output;
  const slam::Survey s = slam::read_survey_dir(d / "s");
  EXPECT_EQ(s.pings.size(), 4u);  // 8 XYZ 88 datagrams: 4 pings of two heads
  EXPECT_EQ(s.sounding_count(false), 8u * 256u);
  // info sees the same merge.
  const auto info = run_bathyslam("info " + q(src) + " " + q(d / "copy.all"));
  EXPECT_NE(info.output.find("merged survey: 8 pings"), std::string::npos) << info.output;
  EXPECT_NE(info.output.find("8 duplicate ping(s) across files dropped"), std::string::npos)
      << info.output;
}

TEST(HostileVendorDuplicates, TwoFilesOverlappingInTimeGiveTheOverlapOnce) {
  const fs::path src = sample("kongsberg-kmall/em2040_tampa_bay.kmall");
  REQUIRE_FILE(src);
  const slam::VendorFile whole = slam::read_vendor_file(src);
  ASSERT_EQ(whole.pings.size(), 25u);
  const Bytes b = read_file(src);
  // File a: everything up to ping 15; file b: from ping 10 on (pings 10-14 in both).
  const std::size_t cut_a = whole.pings[15].offset, cut_b = whole.pings[10].offset;
  TempDir d;
  write_file(d / "a.kmall", b.substr(0, cut_a));
  write_file(d / "b.kmall", b.substr(0, whole.pings[0].offset) + b.substr(cut_b));
  slam::VendorReadReport report;
  const slam::Survey s = slam::read_vendor_files({d / "a.kmall", d / "b.kmall"}, &report);
  EXPECT_EQ(s.pings.size(), 25u);
  EXPECT_EQ(report.duplicates.dropped, 5);
  ASSERT_FALSE(report.duplicates.first.empty());
  EXPECT_EQ(report.duplicates.first[0].rfind((d / "b.kmall").string() + ": byte ", 0), 0u)
      << report.duplicates.first[0];
  EXPECT_EQ(s.sounding_count(false), 25u * whole.pings[0].beams.size());
}

TEST(HostileVendorDuplicates, SameTimeWithOtherSoundingsOrElsewhereIsKept) {
  const fs::path src = sample("kongsberg-all/em2040_snippet.all");
  REQUIRE_FILE(src);
  const slam::VendorFile one = slam::read_vendor_file(src);
  // A second head: same times and positions, other soundings.
  slam::VendorFile head = one;
  head.path = "head2.all";
  for (slam::VendorPing& p : head.pings)
    for (slam::Beam& x : p.beams) x.across += 0.5f;
  // Another vessel: same times and soundings, 50 m north.
  slam::VendorFile vessel = one;
  vessel.path = "vessel2.all";
  for (slam::GeoFix& g : vessel.fixes) g.lat += 50.0 / 111000.0;
  for (slam::VendorPing& p : vessel.pings) p.lat += 50.0 / 111000.0;
  slam::DuplicatePingReport dup;
  const slam::Survey s = slam::georeference_vendor_files({one, head, vessel}, {}, &dup);
  EXPECT_EQ(s.pings.size(), 3 * one.pings.size());
  EXPECT_EQ(dup.dropped, 0);
  // The same file twice: each ping once.
  const slam::Survey twice = slam::georeference_vendor_files({one, one}, {}, &dup);
  EXPECT_EQ(twice.pings.size(), one.pings.size());
  EXPECT_EQ(dup.dropped, static_cast<long>(one.pings.size()));
}

}  // namespace
