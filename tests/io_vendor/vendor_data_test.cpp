// The readers against the real sample files: counts, positions and ranges listed in
// ../shared/data/README.md (an independent reading of each file), then plausibility of
// the georeferenced survey (zones, time order, soundings near their ping, track length).
#include <GeographicLib/Geodesic.hpp>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "core/georef.hpp"
#include "core/pose.hpp"
#include "io/vendor.hpp"
#include "io/vendor_summary.hpp"
#include "io_vendor/mbes_data.hpp"

namespace {
using namespace slam;

struct Expected {
  std::string file, sonar;
  long pings, beams, soundings, valid, fixes;           // fixes < 0: not checked
  double lat, lon;                                      // first fix (.all) or first ping
  double depth_min, depth_max, across_min, across_max;  // README, rounded to 0.1 m
  int zone;
  bool north;
};

// Values from ../shared/data/README.md.
const Expected kFiles[] = {
    {"kongsberg-all/investigator_em710_fremantle.all", "EM710", 158, 400, 63200, 62936, 14,
     -32.153721, 115.7650557, 3.4, 7.9, -21.2, 8.1, 50, false},
    {"kongsberg-all/belgica_em2040.all", "EM2040", 9, 256, 2304, 2304, 8, 51.36846585, 3.1392915,
     9.5, 10.2, -19.6, 16.6, 31, true},
    {"kongsberg-all/em2040_snippet.all", "EM2040", 8, 256, 2048, 2048, 11, 51.5765585, 2.5897407,
     25.0, 26.4, -47.0, 43.6, 31, true},
    {"kongsberg-kmall/em2040_tampa_bay.kmall", "EM2040", 25, 512, 12800, 11473, -1, 27.583009,
     -82.754522, 2.9, 3.9, -3.5, 3.4, 17, true},
    {"kongsberg-kmall/em2042_ostend.kmall", "EM2042", 6, 512, 2960, 2294, 3, 51.239613, 2.922188,
     4.5, 8.2, -6.1, 8.9, 31, true},
    {"gsf/ex1811_em302_line.gsf", "EM302", 50, 432, 21600, -1, 50, 17.847152, -64.597074, 1165.6,
     2316.7, -2707.0, 1750.4, 20, true},
};

class SampleFile : public ::testing::TestWithParam<Expected> {};

std::string test_name(const ::testing::TestParamInfo<Expected>& info) {
  std::string n = std::filesystem::path(info.param.file).stem().string();
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}

TEST_P(SampleFile, MatchesIndependentReading) {
  const Expected& e = GetParam();
  REQUIRE_SAMPLE(path, e.file);
  const VendorFile f = read_vendor_file(path);
  const VendorSummary s = summarize(f);
  EXPECT_TRUE(f.skipped.empty()) << f.skipped.front().why;
  EXPECT_EQ(s.sonar, e.sonar);
  EXPECT_EQ(s.pings, e.pings);
  EXPECT_EQ(s.max_beams, e.beams);
  EXPECT_EQ(s.soundings, e.soundings);
  if (e.valid >= 0) {
    EXPECT_EQ(s.valid_soundings, e.valid);
  }
  if (e.fixes >= 0) {
    EXPECT_EQ(s.fixes, e.fixes);
  }
  const bool ping_pos = s.has_ping_position;
  EXPECT_NEAR(ping_pos ? s.first_ping_lat : s.first_lat, e.lat, 6e-7);
  EXPECT_NEAR(ping_pos ? s.first_ping_lon : s.first_lon, e.lon, 6e-7);
  // README ranges are rounded to 0.1 m; the "as stored" datum is what it lists.
  EXPECT_NEAR(s.depth_stored.min, e.depth_min, 0.051);
  EXPECT_NEAR(s.depth_stored.max, e.depth_max, 0.051);
  EXPECT_NEAR(s.across_all.min, e.across_min, 0.051);
  EXPECT_NEAR(s.across_all.max, e.across_max, 0.051);
}

TEST_P(SampleFile, GeoreferencedSurveyIsPlausible) {
  const Expected& e = GetParam();
  REQUIRE_SAMPLE(path, e.file);
  VendorReadReport report;
  const Survey sv = read_vendor_files({path}, &report);
  ASSERT_EQ(report.files.size(), 1u);
  EXPECT_TRUE(report.skipped.empty());
  ASSERT_TRUE(sv.geo.valid);
  EXPECT_EQ(sv.geo.utm_zone, e.zone);
  EXPECT_EQ(sv.geo.north, e.north);
  EXPECT_EQ(static_cast<long>(sv.pings.size()), e.pings);
  EXPECT_EQ(static_cast<long>(sv.sounding_count(false)), e.soundings);
  ASSERT_GE(sv.nav.size(), 2u);
  for (std::size_t i = 1; i < sv.nav.size(); ++i) ASSERT_GT(sv.nav[i].time, sv.nav[i - 1].time);
  for (std::size_t i = 1; i < sv.pings.size(); ++i) {
    ASSERT_GE(sv.pings[i].time, sv.pings[i - 1].time);
    ASSERT_GE(sv.pings[i].id, sv.pings[i - 1].id);
  }
  // Every ping lies inside the navigation span; its soundings lie under the swath.
  for (const Ping& p : sv.pings) {
    ASSERT_GE(p.time, sv.nav.front().time);
    ASSERT_LE(p.time, sv.nav.back().time);
    for (const Beam& b : p.beams) {
      if (b.flag) continue;
      ASSERT_GT(b.depth, 0.f) << "ping " << p.id << " beam " << b.beam;
      ASSERT_LT(std::hypot(b.along, b.across), 5.0 * b.depth + 20.0) << "ping " << p.id;
    }
  }
  // The survey starts at its own origin (within the first seconds of motion).
  EXPECT_LT(std::hypot(sv.nav.front().x, sv.nav.front().y), 3.0);
  // Local x, y round-trip to the file's own positions.
  const Eigen::Vector2d ll = local_to_latlon(sv.geo, sv.nav.front().x, sv.nav.front().y);
  EXPECT_NEAR(ll.x(), e.lat, 5e-5);
  EXPECT_NEAR(ll.y(), e.lon, 5e-5);
}

INSTANTIATE_TEST_SUITE_P(Mbes, SampleFile, ::testing::ValuesIn(kFiles), test_name);

double utc(int y, int mo, int d, int h, int mi, double s) {
  std::tm tm{};
  tm.tm_year = y - 1900, tm.tm_mon = mo - 1, tm.tm_mday = d, tm.tm_hour = h, tm.tm_min = mi;
  return static_cast<double>(timegm(&tm)) + s;
}

TEST(Gsf, Ex1811LineTimesPositionsAndRecords) {
  REQUIRE_SAMPLE(path, "gsf/ex1811_em302_line.gsf");
  const VendorFile f = read_vendor_file(path);
  const VendorSummary s = summarize(f);
  EXPECT_EQ(f.version, "GSF-v03.07");
  EXPECT_EQ(f.records.at("Attitude"), 73695);
  EXPECT_EQ(f.records.at("SoundVelocityProfile"), 1);
  EXPECT_EQ(f.records.at("ProcessingParameters"), 1);
  EXPECT_NEAR(s.first_time, utc(2018, 11, 2, 21, 21, 44.56), 0.006);
  EXPECT_NEAR(s.last_time, utc(2018, 11, 2, 21, 26, 43.07), 0.006);
  EXPECT_NEAR(s.last_ping_lat, 17.837854, 6e-7);
  EXPECT_NEAR(s.last_ping_lon, -64.590510, 6e-7);
  EXPECT_NEAR(s.heading.min, 133.0, 0.051);
  EXPECT_NEAR(s.heading.max, 143.5, 0.051);

  // Projected track: first-to-last distance equals the geodesic between the listed
  // positions; pings advance along the line.
  const Survey sv = read_vendor_files({path});
  double truth = 0;
  GeographicLib::Geodesic::WGS84().Inverse(17.847152, -64.597074, 17.837854, -64.590510, truth);
  const NavSample &a = sv.nav.front(), &b = sv.nav.back();
  EXPECT_NEAR(std::hypot(b.x - a.x, b.y - a.y), truth, 1.0);
  const Eigen::Vector2d dir = Eigen::Vector2d(b.x - a.x, b.y - a.y).normalized();
  // The line runs along the ship's heading (133-143 deg): bearing of the track, clockwise
  // from north, from the projected positions.
  const double bearing = std::fmod(rad2deg(std::atan2(dir.x(), dir.y())) + 360.0, 360.0);
  EXPECT_NEAR(bearing, 0.5 * (s.heading.min + s.heading.max), 10.0);
  double prev = -1e9;
  for (const NavSample& n : sv.nav) {
    const double along = dir.dot(Eigen::Vector2d(n.x - a.x, n.y - a.y));
    EXPECT_GT(along, prev - 1.0);
    prev = along;
  }
}

TEST(Gsf, GsfpyTestDataReadsEveryRecord) {
  REQUIRE_SAMPLE(path, "gsf/gsfpy_test_data.gsf");
  const VendorFile f = read_vendor_file(path);
  const VendorSummary s = summarize(f);
  EXPECT_TRUE(f.skipped.empty());
  EXPECT_EQ(f.version, "GSF-v03.06");
  EXPECT_EQ(s.pings, 4);
  EXPECT_EQ(s.max_beams, 432);
  EXPECT_EQ(f.records.at("Attitude"), 34);
  EXPECT_EQ(f.records.at("SwathBathySummary"), 1);
  EXPECT_GE(f.records.at("Comment"), 1);
  EXPECT_EQ(f.records.at("History"), 1);
  EXPECT_NEAR(s.first_time, utc(2015, 3, 22, 23, 26, 33.17), 0.006);
  EXPECT_NEAR(s.first_ping_lat, 18.740326, 6e-7);
  EXPECT_NEAR(s.first_ping_lon, -67.618357, 6e-7);
}

TEST(Kmall, RecordTypesListedInReadme) {
  REQUIRE_SAMPLE(path, "kongsberg-kmall/em2042_ostend.kmall");
  const VendorFile f = read_vendor_file(path);
  EXPECT_EQ(f.records.at("SPO"), 3);
  EXPECT_EQ(f.records.at("CPO"), 3);
  EXPECT_EQ(f.records.at("SKM"), 2);
  EXPECT_EQ(f.records.at("IIP"), 1);
  EXPECT_EQ(f.records.at("IOP"), 1);
  EXPECT_EQ(f.records.at("SVP"), 1);
  EXPECT_FALSE(f.installation.empty());
  REQUIRE_SAMPLE(tampa, "kongsberg-kmall/em2040_tampa_bay.kmall");
  const VendorFile t = read_vendor_file(tampa);
  for (const char* type : {"SPO", "SKM", "IIP", "IOP", "SVP"}) EXPECT_GT(t.records.count(type), 0u);
  EXPECT_FALSE(t.attitude.empty());
}

TEST(Kmall, DetectionUncertaintiesOfTheSoundingsAreRead) {
  // #MRZ soundings carry detectionUncertaintyVer_m / Hor_m (1 sigma, from the quality
  // factor): every valid beam of the Tampa Bay file has them, and they are centimetres in
  // 3-4 m of water.
  REQUIRE_SAMPLE(tampa, "kongsberg-kmall/em2040_tampa_bay.kmall");
  const VendorFile f = read_vendor_file(tampa);
  long valid = 0, with = 0;
  std::vector<float> v;
  for (const VendorPing& p : f.pings)
    for (const Beam& b : p.beams) {
      if (b.flag != 0) continue;
      ++valid;
      if (b.sigma_vertical > 0) ++with, v.push_back(b.sigma_vertical);
      EXPECT_GE(b.sigma_horizontal, 0.0f);
    }
  EXPECT_EQ(valid, 11473);
  EXPECT_EQ(with, valid);
  std::sort(v.begin(), v.end());
  ASSERT_FALSE(v.empty());
  EXPECT_GT(v[v.size() / 2], 0.001f);
  EXPECT_LT(v[v.size() / 2], 0.2f);
}

TEST(KongsbergAll, InvestigatorDatagramsListedInReadme) {
  REQUIRE_SAMPLE(path, "kongsberg-all/investigator_em710_fremantle.all");
  const VendorFile f = read_vendor_file(path);
  EXPECT_EQ(f.records.at("Attitude"), 14);
  EXPECT_EQ(f.records.at("NetworkAttitude"), 71);
  EXPECT_EQ(f.records.at("SoundSpeedProfile"), 1);
  EXPECT_GT(f.records.count("RawRangeAngle78"), 0u);
  EXPECT_GT(f.records.count("SeabedImage89"), 0u);
  EXPECT_EQ(f.svp_profiles, 1);
  // Installation parameters: transducer 1 offsets and the water line.
  EXPECT_EQ(f.installation.at("S1Z"), "7.740");
  EXPECT_EQ(f.installation.at("WLZ"), "0.339");
  // Two positioning systems alternate; only the active one (7 fixes) drives the track.
  EXPECT_EQ(summarize(f).active_fixes, 7);
}

TEST(Merge, SeveralFilesInTimeOrderInOneZone) {
  REQUIRE_SAMPLE(snippet, "kongsberg-all/em2040_snippet.all");
  REQUIRE_SAMPLE(belgica, "kongsberg-all/belgica_em2040.all");
  VendorReadReport report;
  const Survey sv = read_vendor_files({snippet, belgica}, &report);
  ASSERT_EQ(report.files.size(), 2u);
  EXPECT_EQ(sv.pings.size(), 17u);
  EXPECT_EQ(sv.sounding_count(true), 2048u + 2304u);
  for (std::size_t i = 1; i < sv.pings.size(); ++i)
    ASSERT_GE(sv.pings[i].time, sv.pings[i - 1].time);
  // Belgica (2022) comes first and sets the origin; the snippet lies ~47 km north-west.
  EXPECT_NEAR(sv.geo.origin_lat, 51.3684658, 1e-6);
  const Eigen::Vector2d far = latlon_to_local(sv.geo, 51.5765585, 2.5897407);
  EXPECT_NEAR(std::hypot(sv.nav.back().x - far.x(), sv.nav.back().y - far.y()), 0.0, 20.0);
  // A forced zone is honoured.
  const Survey z32 = read_vendor_files({belgica}, VendorReadOptions{32});
  EXPECT_EQ(z32.geo.utm_zone, 32);
  EXPECT_EQ(z32.geo.epsg(), 32632);
}

}  // namespace

namespace {
TEST(LoadVendorSurvey, FileOrDirectoryOfFiles) {
  REQUIRE_SAMPLE(belgica, "kongsberg-all/belgica_em2040.all");
  REQUIRE_SAMPLE(snippet, "kongsberg-all/em2040_snippet.all");
  io_vendor_test::TempDir dir;  // two North Sea files (zone 31N), linked, not copied
  std::filesystem::create_symlink(belgica, dir.path / "a.all");
  std::filesystem::create_symlink(snippet, dir.path / "b.all");
  io_vendor_test::spit(dir.path / "README.txt", {'x'});
  EXPECT_EQ(slam::vendor_files_in(dir.path).size(), 2u);
  std::ostringstream log;
  const slam::Survey s = slam::load_vendor_survey(dir.path, {}, &log);
  EXPECT_EQ(s.pings.size(), 9u + 8u);
  EXPECT_TRUE(log.str().empty()) << log.str();
  EXPECT_EQ(slam::load_vendor_survey(snippet).pings.size(), 8u);
  EXPECT_THROW(slam::load_vendor_survey(std::filesystem::path(BATHYSLAM_SOURCE_DIR) / "docs"),
               slam::InputError);
}

TEST(LoadVendorSurvey, FilesFarApartAreRejectedWithTheReason) {
  REQUIRE_SAMPLE(dir, "kongsberg-all");  // Fremantle (50S) and the North Sea (31N)
  try {
    slam::load_vendor_survey(dir);
    ADD_FAILURE() << "accepted files 14000 km apart in one UTM zone";
  } catch (const slam::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot be projected into UTM zone 50S"),
              std::string::npos)
        << e.what();
  }
}
}  // namespace
