#include "io/survey_csv.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"
#include "support/scenes.hpp"
#include "support/test_util.hpp"

namespace slam {
namespace {

using slam_test::TempDir;
using slam_test::write_file;

const char* kNav =
    "# comment line\n"
    "time,x,y,depth,heading\n"
    "100.0,0,0,40,90\n"
    "101.0,1.5,0,40,90\n"
    "102.0,3.0,0,40,90\n";
const char* const kPings = slam_test::kTinyPings;

void make_survey(const TempDir& d, const std::string& nav = kNav,
                 const std::string& pings = kPings) {
  write_file(d / "nav.csv", nav);
  write_file(d / "pings.csv", pings);
}

std::string error_of(const TempDir& d) {
  try {
    read_survey_dir(d.path());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SurveyCsv, ReadsColumnsByNameInAnyOrder) {
  TempDir d;
  make_survey(d, "heading,depth,time,y,x\n90,40,100,0,0\n90,40,102,0,3\n",
              "depth,across,along,beam,time,ping\n20,-10,0,0,101,7\n");
  const Survey s = read_survey_dir(d.path());
  ASSERT_EQ(s.nav.size(), 2u);
  EXPECT_DOUBLE_EQ(s.nav[1].x, 3);
  ASSERT_EQ(s.pings.size(), 1u);
  EXPECT_EQ(s.pings[0].id, 7);
  EXPECT_FLOAT_EQ(s.pings[0].beams[0].across, -10);
}

TEST(SurveyCsv, RoundTripKeepsEverything) {
  TempDir d, out;
  make_survey(d);
  const Survey a = read_survey_dir(d.path());
  write_survey_dir(a, out.path());
  const Survey b = read_survey_dir(out.path());
  ASSERT_EQ(a.nav.size(), b.nav.size());
  ASSERT_EQ(a.pings.size(), b.pings.size());
  for (std::size_t i = 0; i < a.pings.size(); ++i) {
    ASSERT_EQ(a.pings[i].beams.size(), b.pings[i].beams.size());
    EXPECT_EQ(a.pings[i].beams.back().flag, b.pings[i].beams.back().flag);
    EXPECT_NEAR(a.pings[i].beams.back().depth, b.pings[i].beams.back().depth, 1e-3);
  }
  EXPECT_EQ(a.sounding_count(), 2u);
  EXPECT_EQ(a.sounding_count(false), 3u);
}

TEST(SurveyCsv, LatLonIsProjectedToUtmAndWrittenBack) {
  TempDir d, out;
  make_survey(d, "time,lat,lon,depth,heading\n0,51.368,3.139,0,0\n10,51.369,3.139,0,0\n",
              "ping,time,beam,along,across,depth\n0,5,0,0,0,10\n");
  const Survey s = read_survey_dir(d.path());
  ASSERT_TRUE(s.geo.valid);
  EXPECT_EQ(s.geo.utm_zone, 31);
  EXPECT_NEAR(s.nav[0].x, 0, 1e-6);
  EXPECT_NEAR(s.nav[1].y, 111.2, 0.5);  // 0.001 deg of latitude
  write_survey_dir(s, out.path());
  const Survey r = read_survey_dir(out.path());
  EXPECT_NEAR(r.nav[1].y, s.nav[1].y, 1e-3);
}

struct BadCase {
  const char* name;
  std::string nav, pings;
  std::string expect;  ///< substring of the message
};

class SurveyCsvBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(SurveyCsvBadInput, NamesFileAndLine) {
  TempDir d;
  make_survey(d, GetParam().nav, GetParam().pings);
  const std::string msg = error_of(d);
  EXPECT_NE(msg.find(GetParam().expect), std::string::npos) << "message: " << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SurveyCsvBadInput,
    ::testing::Values(
        BadCase{"MissingColumn", "time,x,y,heading\n1,0,0,0\n2,0,0,0\n", kPings,
                "nav.csv: missing required column 'depth'"},
        BadCase{"MisspeltColumn", "time,x,y,depht,heading\n1,0,0,0,0\n2,0,0,0,0\n", kPings,
                "missing required column 'depth' (header has: time,x,y,depht,heading)"},
        BadCase{"NonNumeric", "time,x,y,depth,heading\n100,0,0,40,90\n101,abc,0,40,90\n", kPings,
                "nav.csv:3: column 'x': not a number: 'abc'"},
        BadCase{"NaN", "time,x,y,depth,heading\n100,0,0,40,90\n101,nan,0,40,90\n", kPings,
                "nav.csv:3: column 'x': not finite"},
        BadCase{"TimeBackwards", "time,x,y,depth,heading\n100,0,0,40,90\n99,1,0,40,90\n", kPings,
                "nav.csv:3: time 99.000000 does not increase"},
        BadCase{"EmptyNav", "", kPings, "nav.csv: empty file"},
        BadCase{"EmptyPings", kNav, "ping,time,beam,along,across,depth\n", "pings.csv: no pings"},
        BadCase{"FieldCount", kNav, "ping,time,beam,along,across,depth\n1,100.5,0,0,1\n",
                "pings.csv:2: expected 6 fields, found 5"},
        BadCase{"PingOutsideNav", kNav, "ping,time,beam,along,across,depth\n1,150,0,0,1,20\n",
                "pings.csv: ping 1 at time 150.000000 is outside the nav.csv time span"},
        BadCase{"PingDecreases", kNav,
                "ping,time,beam,along,across,depth\n5,100.5,0,0,1,20\n4,101,0,0,1,20\n",
                "pings.csv:3: ping 4 after ping 5"},
        BadCase{"BeamTimesDiffer", kNav,
                "ping,time,beam,along,across,depth\n5,100.5,0,0,1,20\n5,100.6,1,0,1,20\n",
                "pings.csv:3: beams of ping 5 have different times"},
        BadCase{"BadInteger", kNav, "ping,time,beam,along,across,depth\n1.5,100.5,0,0,1,20\n",
                "pings.csv:2: column 'ping': not an integer"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(SurveyCsv, MissingDirectoryAndSurveyYamlErrors) {
  TempDir d;
  EXPECT_NE(error_of(d).find("nav.csv: cannot open"), std::string::npos);
  make_survey(d);
  write_file(d / "survey.yaml", "origin_lat: 51\norigin_lng: 3\n");
  EXPECT_NE(error_of(d).find("survey.yaml:2: unknown key 'origin_lng'"), std::string::npos)
      << error_of(d);
}

}  // namespace
}  // namespace slam
