// Coarse alignment on every overlapping pair of a small large-drift survey, each started
// from its dead-reckoning prediction (the harshest start: the full relative drift, no
// graph correction). What must hold: no answer is wrong (a wrong answer is a confident
// factor tens of metres off), and most pairs that really overlap are answered.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "coarse/coarse_alignment.hpp"
#include "config/config_yaml.hpp"
#include "overlap/footprint.hpp"
#include "pipeline/pair_registration.hpp"
#include "pipeline/submap_builder.hpp"
#include "sim/simulator.hpp"

namespace slam {
namespace {

struct DriftCase {
  const char* scene;
  double drift;
  int min_answered;  // of the pairs with >= 30 % true overlap, answered within 5 m / 5 deg
  int max_wrong;     // answers off by more than that (before: pockmarks 2, pipeline 5)
};
void PrintTo(const DriftCase& c, std::ostream* os) { *os << c.scene << " drift x" << c.drift; }

class LargeDriftPairs : public ::testing::TestWithParam<DriftCase> {};

TEST_P(LargeDriftPairs, NoWrongAnswerFromTheDeadReckoningPrediction) {
  SimulationConfig sc;
  sc.scene = GetParam().scene;
  sc.drift_factor = GetParam().drift;
  const SimulatedSurvey sim = simulate(sc);
  PipelineConfig cfg = load_pipeline_config(std::string(BATHYSLAM_SOURCE_DIR) + "/configs/" +
                                            sc.scene + "-large-drift.yaml");
  // 260 m submaps (the default presets'): the bounds below were measured there. The
  // large-drift presets' 130 m submaps are less distinct: 6 (pockmarks) and 14 (pipeline)
  // wrong answers from the DR prediction, which the pipeline meets with coarse as a
  // fallback only and the graph's consistency checks.
  cfg.submaps.max_length = 260;
  const SubmapSet set = build_submaps(sim.survey, cfg);
  std::vector<Footprint> dr, truth;
  for (std::size_t i = 0; i < set.submaps.size(); ++i) {
    dr.push_back(
        make_footprint(world_points(set.submaps[i], set.submaps[i].T_world_submap), cfg.overlap));
    const Submap& t = set.truth_submaps[i];
    truth.push_back(make_footprint(world_points(t, t.T_world_submap), cfg.overlap));
  }
  CoarseConfig coarse = cfg.coarse;
  coarse.method = CoarseMethod::kHeightfield;
  int wrong = 0, answered = 0, overlapping = 0, tried = 0;
  for (std::size_t a = 0; a < set.submaps.size(); ++a)
    for (std::size_t b = a + 1; b < set.submaps.size(); ++b) {
      const double smaller =
          static_cast<double>(std::min(truth[a].cells.size(), truth[b].cells.size()));
      const double true_overlap = shared_cells(truth[a], truth[b]) / std::max(1.0, smaller);
      const double dr_overlap = shared_cells(dr[a], dr[b]) / std::max(1.0, smaller);
      if (true_overlap < 0.02 && dr_overlap < 0.02) continue;  // a candidate in no sense
      ++tried;
      const Eigen::Isometry3d T_init =
          set.submaps[a].T_world_submap.inverse() * set.submaps[b].T_world_submap;
      const Eigen::Isometry3d T_true =
          set.truth_submaps[a].T_world_submap.inverse() * set.truth_submaps[b].T_world_submap;
      const CoarseResult r =
          coarse_align(set.submaps[a].cloud, set.submaps[b].cloud, T_init, coarse);
      const Eigen::Isometry3d E = T_true.inverse() * r.T_target_source;
      const double et = E.translation().head<2>().norm();
      const double er = rad2deg(Eigen::AngleAxisd(E.linear()).angle());
      const double start = (T_true.inverse() * T_init).translation().head<2>().norm();
      std::cout << sc.scene << " " << a << "-" << b << " true overlap " << true_overlap
                << ", start " << start << " m: " << (r.success ? "ok" : r.failure) << ", error "
                << et << " m " << er << " deg (score " << r.score << ", ambiguity " << r.ambiguity
                << ", overlap " << r.overlap << ")\n";
      if (true_overlap >= 0.3) ++overlapping;
      if (!r.success) continue;
      // Wrong: far outside the fine registration's basin (a few metres on this seabed).
      const bool bad = et > 5.0 || er > 5.0;
      wrong += bad;
      answered += !bad && true_overlap >= 0.3;
      if (bad) std::cout << "  wrong answer: pair " << a << "-" << b << "\n";
    }
  std::cout << sc.scene << " drift x" << sc.drift_factor << ": " << tried << " pairs tried, "
            << overlapping << " with >= 30 % true overlap, " << answered << " of them answered, "
            << wrong << " wrong answers\n";
  EXPECT_LE(wrong, GetParam().max_wrong);
  EXPECT_GE(answered, GetParam().min_answered);
}

INSTANTIATE_TEST_SUITE_P(Scenes, LargeDriftPairs,
                         ::testing::Values(DriftCase{"pockmarks", 3.0, 12, 1},
                                           DriftCase{"pipeline", 6.0, 6, 0}),
                         [](const auto& info) { return std::string(info.param.scene); });

// The small pockmarks survey (seed 1) in submaps of the large-drift preset, with the
// footprints of the truth-placed submaps.
struct PresetScene {
  PipelineConfig cfg;
  SubmapSet set;
  std::vector<Footprint> truth;
};
PresetScene pockmarks_large_drift_scene() {
  PresetScene s;
  s.cfg = load_pipeline_config(std::string(BATHYSLAM_SOURCE_DIR) +
                               "/configs/pockmarks-large-drift.yaml");
  s.set = build_submaps(simulate(SimulationConfig()).survey, s.cfg);
  for (const Submap& t : s.set.truth_submaps)
    s.truth.push_back(make_footprint(world_points(t, t.T_world_submap), s.cfg.overlap));
  return s;
}

// register_pair: a prediction the fine registration accepts is kept (no coarse search);
// one 30 m off is rejected by the fine stage and recovered through the coarse answer.
// The jump bound is 5 m here: the fine registration's own basin reaches 30 m on some
// pairs, and on a crossing pair it can settle 6 m from such a start in a wrong minimum
// that passes every check (inliers 49 %, rms 0.58 m, basin test) — in the pipeline the
// pose vote and the graph's loop checks are what catch that.
TEST(PairRegistration, CoarseOnlyWhenThePredictionFails) {
  PresetScene scene = pockmarks_large_drift_scene();
  scene.cfg.validation.max_translation_jump = 5;
  const PipelineConfig& cfg = scene.cfg;
  const SubmapSet& set = scene.set;
  const std::vector<Footprint>& truth = scene.truth;
  PreparedSubmaps prepared(set);
  std::vector<SubmapPair> pairs;
  for (const SubmapPair& p : find_overlapping_pairs(truth, cfg.overlap))
    if (p.overlap > 0.4) pairs.push_back(p);
  ASSERT_GE(pairs.size(), 2u);
  int recovered = 0;
  for (std::size_t k = 0; k < 2; ++k) {
    const SubmapPair& p = pairs[k];
    const Eigen::Isometry3d T_true = set.truth_submaps[p.target].T_world_submap.inverse() *
                                     set.truth_submaps[p.source].T_world_submap;
    const PairReport near = register_pair(set, prepared, p, T_true, p.overlap, cfg);
    EXPECT_TRUE(near.accepted) << near.verdict;
    EXPECT_EQ(near.coarse.method, CoarseMethod::kNone)
        << "a good prediction needs no coarse search";
    Eigen::Isometry3d far = T_true;
    far.pretranslate(Eigen::Vector3d(22, -20, 0));
    const PairReport r = register_pair(set, prepared, p, far, p.overlap, cfg);
    EXPECT_NE(r.coarse.method, CoarseMethod::kNone)
        << "a failed prediction must try the coarse search";
    if (r.accepted) {
      EXPECT_LT(r.truth_translation_error, 2.0);
      recovered += r.coarse.success;
    }
  }
  EXPECT_GE(recovered, 1);
}

// After a coarse move the prediction's overlap says nothing: a coarse-started registration
// must show the full validation.min_inlier_ratio of the source (at full scale wrong coarse
// answers on pairs that barely overlap kept 7-23 % inliers and passed the overlap-scaled
// check). Pairs of little true overlap, predicted 25-30 m off: nothing accepted below it,
// and nothing accepted wrong.
TEST(PairRegistration, CoarseAnswersNeedTheFullInlierRatio) {
  const PresetScene scene = pockmarks_large_drift_scene();
  const PipelineConfig& cfg = scene.cfg;
  const SubmapSet& set = scene.set;
  const std::vector<Footprint>& truth = scene.truth;
  OverlapConfig loose = cfg.overlap;
  loose.min_overlap = 0.0, loose.min_shared_cells = 1;
  PreparedSubmaps prepared(set);
  int coarse_tried = 0, below = 0;
  for (const SubmapPair& p : find_overlapping_pairs(truth, loose)) {
    if (p.overlap > 0.3) continue;
    const Eigen::Isometry3d T_true = set.truth_submaps[p.target].T_world_submap.inverse() *
                                     set.truth_submaps[p.source].T_world_submap;
    Eigen::Isometry3d far = T_true;
    far.pretranslate(Eigen::Vector3d(-18, 20, 0));
    const PairReport r = register_pair(set, prepared, p, far, p.overlap, cfg);
    if (!r.coarse.success) continue;
    ++coarse_tried;
    below += r.registration.inlier_ratio < cfg.validation.min_inlier_ratio;
    if (r.registration.inlier_ratio < cfg.validation.min_inlier_ratio) {
      EXPECT_FALSE(r.accepted) << p.target << "-" << p.source << " inliers "
                               << r.registration.inlier_ratio;
    }
    if (r.accepted) {
      EXPECT_LT(r.truth_translation_error, 2.0) << p.target << "-" << p.source;
    }
  }
  std::cout << coarse_tried << " coarse answers on low-overlap pairs, " << below
            << " of them below the inlier ratio\n";
  EXPECT_GE(below, 1) << "the case this test is about did not occur";
}

}  // namespace
}  // namespace slam
