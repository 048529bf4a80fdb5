// metrics.json from a PipelineResult built by hand: the document parses as JSON (GDAL's
// reader), carries the counts, the factor NEES summary, every submap correction and the maps'
// figures, writes a non-finite figure as null and names its key, and escapes the warnings.
#include <cpl_json.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pipeline/run_outputs.hpp"

namespace slam {
namespace {

PipelineResult small_result() {
  PipelineResult r;
  r.submaps.resize(3);
  for (int i = 0; i < 3; ++i) {
    r.submaps[i].span.id = i;
    r.submaps[i].T_world_submap = make_pose(100.0 * i, 0, -20, 0, 0, 0);
  }
  r.T_world_submap_opt = {r.submaps[0].T_world_submap,
                          make_pose(100.5, -0.25, -20.125, 0, 0, deg2rad(0.5)),
                          make_pose(199.0, 1.0, -20, 0, 0, deg2rad(-1.0))};
  r.pairs.resize(3);
  r.pairs[0].accepted = true, r.pairs[0].truth_nees = 2.0;
  r.pairs[1].accepted = true, r.pairs[1].truth_nees = 6.5;
  r.pairs[2].accepted = false, r.pairs[2].truth_nees = 100;  // rejected: not in the NEES
  r.metrics_dr.valid = r.metrics_optimized.valid = true;
  r.metrics_dr.consistency.rms = 0.42;
  r.metrics_optimized.consistency.rms = std::numeric_limits<double>::quiet_NaN();
  r.metrics_optimized.has_truth = true;
  r.metrics_optimized.nav_ate.ate_rms = 0.125;
  r.warnings = {"a \"quoted\" warning\nover two lines"};
  return r;
}

CPLJSONObject parse(const std::string& text) {
  CPLJSONDocument doc;
  EXPECT_TRUE(doc.LoadMemory(text)) << text.substr(0, 400);
  return doc.GetRoot();
}

TEST(MetricsJson, CountsNeesCorrectionsAndMapsParse) {
  const MetricsJson m = metrics_json_document(small_result());
  const CPLJSONObject root = parse(m.text);
  EXPECT_EQ(root.GetInteger("submaps"), 3);
  EXPECT_EQ(root.GetInteger("pairs"), 3);
  EXPECT_EQ(root.GetInteger("pairs_accepted"), 2);
  EXPECT_EQ(root.GetInteger("factor_nees/pairs"), 2);
  EXPECT_NEAR(root.GetDouble("factor_nees/mean"), 4.25, 1e-9);
  const CPLJSONArray shifts = root.GetArray("submap_corrections");
  ASSERT_EQ(shifts.Size(), 3);
  EXPECT_EQ(shifts[1].GetInteger("id"), 1);
  EXPECT_NEAR(shifts[1].GetDouble("dx"), 0.5, 1e-6);
  EXPECT_NEAR(shifts[1].GetDouble("dy"), -0.25, 1e-6);
  EXPECT_NEAR(shifts[1].GetDouble("dz"), -0.125, 1e-6);
  EXPECT_NEAR(shifts[1].GetDouble("dyaw_deg"), 0.5, 1e-6);
  EXPECT_NEAR(shifts[2].GetDouble("dyaw_deg"), -1.0, 1e-6);
  EXPECT_NEAR(root.GetDouble("maps/dead_reckoning/consistency_rms"), 0.42, 1e-9);
  EXPECT_NEAR(root.GetDouble("maps/optimized/nav_ate_rms"), 0.125, 1e-9);
  EXPECT_FALSE(root.GetObj("maps/dead_reckoning/nav_ate_rms").IsValid()) << "no truth: no ATE key";
  EXPECT_FALSE(root.GetBool("refinement/ran", true));
  const CPLJSONArray warnings = root.GetArray("warnings");
  ASSERT_EQ(warnings.Size(), 1);
  EXPECT_EQ(warnings[0].ToString(), "a \"quoted\" warning\nover two lines");
}

TEST(MetricsJson, NonFiniteFigureIsNullAndNamed) {
  const MetricsJson m = metrics_json_document(small_result());
  EXPECT_EQ(m.text.find("nan"), std::string::npos);
  const CPLJSONObject root = parse(m.text);
  const CPLJSONObject v = root.GetObj("maps/optimized/consistency_rms");
  ASSERT_TRUE(v.IsValid());
  EXPECT_EQ(v.GetType(), CPLJSONObject::Type::Null);
  ASSERT_EQ(m.null_keys.size(), 1u);
  EXPECT_NE(m.null_keys[0].find("consistency_rms"), std::string::npos) << m.null_keys[0];
}

}  // namespace
}  // namespace slam
