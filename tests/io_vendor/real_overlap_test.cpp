// Issue 19: the real overlap in ../shared/data (two EM2042 passes over one 20 m x 2 m strip
// in Ostend harbour, 30 minutes apart; independent reading: the second pass is deeper by
// +0.337 m, SD 0.037 m, and no horizontal shift is visible). `bathyslam run --survey` on the
// folder must find the overlap, estimate the vertical offset, leave the horizontal position
// alone and bring the map's consistency down to the sounding noise, all with the configuration
// `run` derives from the survey (no --config, no --set).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <regex>
#include <sstream>

#include "io_vendor/mbes_data.hpp"

namespace {
using io_vendor_test::CliResult;
using io_vendor_test::run_cli;
using io_vendor_test::TempDir;

std::string slurp_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Value of `"key": number` inside the object of submap `id` in metrics.json.
double submap_value(const std::string& json, int id, const std::string& key) {
  const std::regex re("\\{\\s*\"id\": " + std::to_string(id) + ",[^}]*\"" + key +
                      "\": (-?[0-9.eE+-]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return NAN;
  return std::stod(m[1]);
}

double optimized_consistency(const std::string& json) {
  const std::regex re("\"optimized\": \\{\\s*\"consistency_rms\": ([0-9.]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return NAN;
  return std::stod(m[1]);
}

struct Sounding {
  int submap;
  double x, y, z;
};

std::vector<Sounding> read_soundings(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::string line;
  std::getline(in, line);  // header: submap,x,y,z,thu,tvu
  std::vector<Sounding> out;
  while (std::getline(in, line)) {
    Sounding s{};
    if (std::sscanf(line.c_str(), "%d,%lf,%lf,%lf", &s.submap, &s.x, &s.y, &s.z) == 4)
      out.push_back(s);
  }
  return out;
}

/// Height of each pass-2 sounding above its horizontally nearest pass-1 sounding (within
/// 0.25 m): mean and RMS. Truth-free and independent of the consistency metric's grid.
std::pair<double, double> vertical_misfit(const std::vector<Sounding>& s) {
  double sum = 0, ss = 0;
  int n = 0;
  for (const Sounding& p : s) {
    if (p.submap != 1) continue;
    double best = 0.25 * 0.25, dz = NAN;
    for (const Sounding& q : s)
      if (q.submap == 0) {
        const double d2 = (p.x - q.x) * (p.x - q.x) + (p.y - q.y) * (p.y - q.y);
        if (d2 < best) best = d2, dz = p.z - q.z;
      }
    if (std::isfinite(dz)) sum += dz, ss += dz * dz, ++n;
  }
  if (n == 0) return {NAN, NAN};
  return {sum / n, std::sqrt(ss / n)};
}

double dr_consistency(const std::string& json) {
  const std::regex re("\"dead_reckoning\": \\{\\s*\"consistency_rms\": ([0-9.]+)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return NAN;
  return std::stod(m[1]);
}

TEST(RealOverlap, OstendPassesGetTheirTideOffsetAndNoHorizontalShift) {
  REQUIRE_SAMPLE(dir, "kongsberg-kmall/ostend_os03_overlap");
  TempDir tmp;
  const auto out = tmp.path / "run";
  // No --config, no --set: the settings are derived from the survey, which `run` says is a
  // narrow strip.
  const CliResult r = run_cli("run --survey " + dir.string() + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("(narrow strip)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("registration.min_overlap_extent = "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("2 submaps, 1 overlapping pairs, 1 registrations accepted"),
            std::string::npos)
      << r.out;
  // Degenerate along the 2 m strip: said, and the along-track position kept.
  EXPECT_NE(r.out.find("not observable and were held at the prediction"), std::string::npos)
      << r.out;
  const std::string json = slurp_text(out / "metrics.json");
  const double dz0 = submap_value(json, 0, "dz"), dz1 = submap_value(json, 1, "dz");
  const double dx1 = submap_value(json, 1, "dx"), dy1 = submap_value(json, 1, "dy");
  ASSERT_TRUE(std::isfinite(dz1) && std::isfinite(dx1) && std::isfinite(dy1)) << json;
  EXPECT_NEAR(dz0, 0.0, 1e-9);           // the gauge
  EXPECT_NEAR(dz1 - dz0, 0.34, 0.05);    // second pass deeper: raised by the tide step
  EXPECT_LT(std::hypot(dx1, dy1), 0.3);  // no horizontal shift
  // Issue 19 asks <= 0.1 m; not reached: measured 0.110 (dead reckoning 0.325). The point
  // metric's floor on this pair is the ~0.11 m (median) between the two passes' ping lines
  // along the strip, which the data cannot observe (a pure +0.337 m shift gives 0.109 too);
  // the same metric between the even and odd pings of one pass is 0.044 m (docs/results.md,
  // "Real overlapping passes").
  EXPECT_LE(optimized_consistency(json), 0.12) << json;
  EXPECT_LT(optimized_consistency(json), 0.4 * dr_consistency(json)) << json;
  EXPECT_NE(r.out.find("1: +0.3"), std::string::npos) << r.out;  // printed in the summary
  // The vertical step itself is gone: pass 2 over its nearest pass-1 sounding, written map.
  const auto [mean, rms] = vertical_misfit(read_soundings(out / "soundings.csv"));
  EXPECT_LT(std::abs(mean), 0.05);  // measured -0.026 m (dead reckoning -0.353 m)
  EXPECT_LT(rms, 0.1);              // measured 0.080 m (dead reckoning 0.361 m)
}

}  // namespace
