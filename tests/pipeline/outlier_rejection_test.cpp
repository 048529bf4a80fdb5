// Issue 5, loop-closure outlier rejection: 20 % deliberately wrong loop closures injected into
// the pockmarks graph (small scene, seed 3) change the optimised ATE by less than 10 %, and
// the injected edges are the ones rejected. The same run without the pairwise consistency
// check (robust loss and chi2 switch-off only) is printed beside it.
#include <gtest/gtest.h>

#include <cmath>

#include "config/config_yaml.hpp"
#include "pipeline/pipeline.hpp"
#include "sim/simulator.hpp"

namespace slam {
namespace {

struct Outcome {
  double ate = 0;
  int injected = 0, injected_rejected = 0, real_rejected_by_consistency = 0;
};

Outcome run(const SimulatedSurvey& sim, const std::vector<std::string>& overrides) {
  const PipelineConfig cfg = load_pipeline_config(
      std::string(BATHYSLAM_SOURCE_DIR) + "/configs/pockmarks.yaml", overrides);
  const PipelineResult r = run_pipeline(sim.survey, cfg, nullptr);
  Outcome o;
  o.ate = r.metrics_optimized.submap_ate.ate_rms;
  o.injected = static_cast<int>(r.injected_loops.size());
  for (const InjectedLoop& i : r.injected_loops) o.injected_rejected += i.rejected;
  for (const PairReport& p : r.pairs)
    o.real_rejected_by_consistency += p.outcome == Verdict::kPairwiseInconsistent;
  return o;
}

TEST(OutlierRejection, TwentyPercentWrongLoopsChangeAteByLessThanTenPercent) {
  SimulationConfig sc;
  sc.scene = "pockmarks";
  sc.scale = "small";
  sc.seed = 3;
  const SimulatedSurvey sim = simulate(sc);
  const Outcome clean = run(sim, {});
  const Outcome injected = run(sim, {"validation.inject_wrong_loops=0.2"});
  const Outcome no_pcm =
      run(sim, {"validation.inject_wrong_loops=0.2", "validation.loop_consistency=false"});
  const Outcome clean_no_pcm = run(sim, {"validation.loop_consistency=false"});

  const double change = std::abs(injected.ate - clean.ate) / clean.ate;
  const double change_no_pcm = std::abs(no_pcm.ate - clean_no_pcm.ate) / clean_no_pcm.ate;
  std::printf(
      "clean ATE %.4f m (%d real loops rejected as pairwise inconsistent); with %d injected: "
      "%.4f m (%+.1f %%), %d of them rejected (recall %.2f)\n"
      "without the consistency check: clean %.4f m, injected %.4f m (%+.1f %%), %d rejected\n",
      clean.ate, clean.real_rejected_by_consistency, injected.injected, injected.ate, 100 * change,
      injected.injected_rejected,
      double(injected.injected_rejected) / std::max(1, injected.injected), clean_no_pcm.ate,
      no_pcm.ate, 100 * change_no_pcm, no_pcm.injected_rejected);
  ASSERT_GE(injected.injected, 2) << "the scene must have enough loops for 20 %";
  EXPECT_LT(change, 0.10);
  EXPECT_EQ(injected.injected_rejected, injected.injected) << "recall of the rejection";
  // Precision: the injection must not make real loops look inconsistent.
  EXPECT_LE(injected.real_rejected_by_consistency, clean.real_rejected_by_consistency);
}

}  // namespace
}  // namespace slam
