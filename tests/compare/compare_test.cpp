// `bathyslam compare` against known truth: on a small simulated pockmarks survey every
// row of the table must be what the per-pair results say, and a good method must beat
// dead reckoning on the truth and on consistency.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "compare/method_comparison.hpp"
#include "config/config_yaml.hpp"
#include "core/error.hpp"
#include "sim/simulator.hpp"
#include "support/scenes.hpp"
#include "support/test_util.hpp"

namespace slam {
namespace {

const SimulatedSurvey& pockmarks() { return slam_test::cached_survey("pockmarks", 3); }

PipelineConfig pockmarks_config() {
  return load_pipeline_config(std::string(BATHYSLAM_SOURCE_DIR) + "/configs/pockmarks.yaml");
}

const MethodSummary& row(const ComparisonResult& r, const std::string& method) {
  const auto it = std::find_if(r.table.begin(), r.table.end(),
                               [&](const MethodSummary& s) { return s.method == method; });
  EXPECT_NE(it, r.table.end()) << method;
  return *it;
}

TEST(Compare, GicpBeatsDeadReckoningOnTruthAndConsistency) {
  const ComparisonResult r = compare_methods(pockmarks().survey, pockmarks_config(), {"gicp"});
  ASSERT_TRUE(r.has_truth);
  ASSERT_GE(r.pairs.size(), 20u);
  ASSERT_EQ(r.table.size(), 3u);  // DR, gicp, truth
  const MethodSummary& dr = row(r, "initial (DR)");
  const MethodSummary& gicp = row(r, "gicp");
  const MethodSummary& truth = row(r, "ground truth");
  std::cout << comparison_markdown(r);
  EXPECT_EQ(gicp.pairs, static_cast<int>(r.pairs.size()));
  // The simulated drift is metres; a registration that works lands within decimetres.
  EXPECT_GT(dr.median_translation_error, 1.0);
  EXPECT_LT(gicp.median_translation_error, 0.3);
  EXPECT_GE(gicp.correct, static_cast<int>(0.7 * r.pairs.size()));
  EXPECT_GE(gicp.accepted, static_cast<int>(0.7 * r.pairs.size()));
  EXPECT_LT(gicp.consistency_rms_without_worst, dr.consistency_rms_without_worst);
  EXPECT_LE(gicp.consistency_rms_without_worst, gicp.consistency_rms_all);
  EXPECT_EQ(truth.median_translation_error, 0.0);
  EXPECT_GT(gicp.median_time_s, 0.0);
  EXPECT_EQ(gicp.nees_dof, 4);
  EXPECT_GT(gicp.median_nees_factor, 0.0);
  // The factor covariance the graph receives is calibrated: mean NEES in [0.5, 2] x DOF.
  EXPECT_GE(gicp.mean_nees_factor, 0.5 * 4);
  EXPECT_LE(gicp.mean_nees_factor, 2.0 * 4);
  // Every table cell is the aggregate of the per-pair rows.
  double sum = 0, worst = 0, nees_sum = 0;
  int n = 0, accepted = 0;
  for (const PairMethodResult& p : r.rows) {
    if (p.method != "gicp") continue;
    sum += p.consistency_rms * p.consistency_rms;
    worst = std::max(worst, p.consistency_rms * p.consistency_rms);
    accepted += p.accepted;
    if (p.nees_factor >= 0) nees_sum += p.nees_factor;
    ++n;
    // The signed error is the same transform as the norms: its translation has their length,
    // and its yaw is part of the rotation angle.
    EXPECT_NEAR(p.error.norm(), p.translation_error, 1e-9);
    EXPECT_LE(std::abs(p.error_yaw_deg), p.rotation_error + 1e-9);
  }
  // Dead reckoning's signed errors are those of the pair as navigated, not zero.
  double dr_error = 0;
  for (const PairMethodResult& p : r.rows)
    if (p.method == "initial (DR)") dr_error = std::max(dr_error, p.error.head<2>().norm());
  EXPECT_GT(dr_error, 1.0);
  EXPECT_NEAR(gicp.mean_nees_factor, nees_sum / accepted, 1e-9);
  EXPECT_NEAR(gicp.consistency_rms_all, std::sqrt(sum / n), 1e-12);
  EXPECT_NEAR(gicp.consistency_rms_without_worst, std::sqrt((sum - worst) / (n - 1)), 1e-12);
  EXPECT_EQ(gicp.accepted, accepted);
  // CSV has one line per table row plus the header, and one per pair x row kind.
  const std::string csv = comparison_csv(r);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 4);
  const std::string pairs = comparison_pairs_csv(r);
  EXPECT_EQ(std::count(pairs.begin(), pairs.end(), '\n'),
            1 + 3 * static_cast<long>(r.pairs.size()));
}

TEST(Compare, UnknownMethodIsAConfigErrorNamingIt) {
  try {
    compare_methods(pockmarks().survey, pockmarks_config(), {"gicp", "sift-icp"});
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'sift-icp'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_method_names({}), ConfigError);
}

TEST(Compare, CommandWritesTheTablesOrNothing) {
  slam_test::TempDir d;
  SimulationConfig sc;
  sc.scene = "pipeline";
  sc.scale = "small";
  sc.seed = 4;
  write_simulation(simulate(sc), sc, d / "survey");
  const std::string base = "compare --survey " + (d / "survey").string() + " --config " +
                           BATHYSLAM_SOURCE_DIR + "/configs/pipeline.yaml --quiet --out ";
  const auto bad = slam_test::run_bathyslam(base + (d / "bad").string() + " --methods gicp,nope");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_NE(bad.output.find("'nope'"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(d / "bad"));
  const auto ok = slam_test::run_bathyslam(
      base + (d / "ok").string() + " --methods point-to-plane --set validation.basin_offset=0");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("| point-to-plane |"), std::string::npos) << ok.output;
  for (const char* f : {"compare.md", "compare.csv", "compare_pairs.csv"})
    EXPECT_TRUE(std::filesystem::is_regular_file(d / "ok" / f)) << f;
  EXPECT_NE(slam_test::read_file(d / "ok" / "compare.md").find("| initial (DR) |"),
            std::string::npos);
}

}  // namespace
}  // namespace slam
