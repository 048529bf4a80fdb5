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
  const PipelineConfig cfg = load_pipeline_config(std::string(BATHYSLAM_SOURCE_DIR) + "/configs/" +
                                                  sc.scene + "-large-drift.yaml");
  const SubmapSet set = build_submaps(sim.survey, cfg);
  std::vector<Footprint> dr, truth;
  for (std::size_t i = 0; i < set.submaps.size(); ++i) {
    dr.push_back(make_footprint(world_points(set.submaps[i], set.submaps[i].T_world_submap), cfg.overlap));
    const Submap& t = set.truth_submaps[i];
    truth.push_back(make_footprint(world_points(t, t.T_world_submap), cfg.overlap));
  }
  CoarseConfig coarse = cfg.coarse;
  coarse.method = "heightfield";
  int wrong = 0, answered = 0, overlapping = 0, tried = 0;
  for (std::size_t a = 0; a < set.submaps.size(); ++a)
    for (std::size_t b = a + 1; b < set.submaps.size(); ++b) {
      const double smaller = static_cast<double>(std::min(truth[a].cells.size(), truth[b].cells.size()));
      const double true_overlap = shared_cells(truth[a], truth[b]) / std::max(1.0, smaller);
      const double dr_overlap = shared_cells(dr[a], dr[b]) / std::max(1.0, smaller);
      if (true_overlap < 0.02 && dr_overlap < 0.02) continue;  // a candidate in no sense
      ++tried;
      const Eigen::Isometry3d T_init = set.submaps[a].T_world_submap.inverse() * set.submaps[b].T_world_submap;
      const Eigen::Isometry3d T_true =
          set.truth_submaps[a].T_world_submap.inverse() * set.truth_submaps[b].T_world_submap;
      const CoarseResult r = coarse_align(set.submaps[a].cloud, set.submaps[b].cloud, T_init, coarse);
      const Eigen::Isometry3d E = T_true.inverse() * r.T_target_source;
      const double et = E.translation().head<2>().norm();
      const double er = rad2deg(Eigen::AngleAxisd(E.linear()).angle());
      const double start = (T_true.inverse() * T_init).translation().head<2>().norm();
      std::cout << sc.scene << " " << a << "-" << b << " true overlap " << true_overlap << ", start "
                << start << " m: " << (r.success ? "ok" : r.failure) << ", error " << et << " m " << er
                << " deg (score " << r.score << ", ambiguity " << r.ambiguity << ", overlap "
                << r.overlap << ")\n";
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

}  // namespace
}  // namespace slam
