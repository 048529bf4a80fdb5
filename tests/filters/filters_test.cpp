// Noise filters on simulated surveys whose injected spikes and clutter are labelled:
// precision and recall of the removal, and the true seabed (pipeline crest, pockmark
// rims) is not eaten.
#include <gtest/gtest.h>

#include <map>

#include "filters/filter_chain.hpp"
#include "labelled_cloud.hpp"

namespace slam {
namespace {

using test::LabelledCloud;
using test::Score;

struct Scene {
  SimulatedSurvey sim;
  std::vector<LabelledCloud> submaps;
};

const Scene& scene(const std::string& name, const std::string& noise) {
  static std::map<std::string, Scene> cache;
  const std::string key = name + "/" + noise;
  auto it = cache.find(key);
  if (it == cache.end()) {
    SimulationConfig sc;
    sc.scene = name;
    sc.noise = noise;
    Scene s;
    s.sim = simulate(sc);
    s.submaps = test::labelled_submaps(s.sim);
    it = cache.emplace(key, std::move(s)).first;
  }
  return it->second;
}

// One cloud stage (or the whole chain) as a keep-mask over a labelled submap.
using MaskFn = std::function<std::vector<bool>(const LabelledCloud&)>;

std::vector<bool> chain_mask(const LabelledCloud& c, const FiltersConfig& cfg) {
  // Run the chain on a copy whose "ping_of_point" carries the point index, to map back.
  Submap m;
  m.cloud = c.cloud;
  m.ping_of_point = c.ping;
  std::vector<std::uint32_t> index(c.cloud.size());
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = static_cast<std::uint32_t>(i);
  Submap idx;  // the "truth" copy: same points, its ping_of_point is the index
  idx.cloud = c.cloud;
  idx.ping_of_point = index;
  std::vector<bool> keep(c.cloud.size(), false);
  FiltersConfig no_gates = cfg;
  std::size_t gated = 0;
  if (!no_gates.order.empty() && no_gates.order.front() == "gates") {
    // The gates act on beams: applied here the same way the submap builder does.
    no_gates.order.erase(no_gates.order.begin());
    std::vector<bool> pass(c.cloud.size());
    for (std::size_t i = 0; i < pass.size(); ++i)
      pass[i] = beam_passes_gates(*c.beam[i], cfg.gates);
    gated = apply_mask(pass, m.cloud, &m.ping_of_point);
    apply_mask(pass, idx.cloud, &idx.ping_of_point);
  }
  filter_submap(m, &idx, no_gates, gated);
  EXPECT_EQ(m.ping_of_point.size(), idx.ping_of_point.size());
  for (std::uint32_t i : idx.ping_of_point) keep[i] = true;
  return keep;
}

FiltersConfig chain(const std::vector<std::string>& order) {
  FiltersConfig f;
  f.order = order;
  return f;
}

Score evaluate(const Scene& s, const MaskFn& mask) {
  Score score;
  for (const LabelledCloud& c : s.submaps) score.add(c.label, mask(c));
  return score;
}

struct Case {
  std::string name;
  MaskFn mask;
  double min_precision, min_recall_default, min_recall_noisy;
};

// Lower bounds a little under what the default settings reach on the small scenes
// (docs/results.md has the measured table). The gates see only the sonar's flags (30 %
// of the spikes, no clutter); the spike filter's 1 m floor leaves small spikes to the
// others; the statistical filter's threshold widens with 3 % spikes around.
std::vector<Case> cases() {
  return {
      {"gates (sonar flags)",
       [](const LabelledCloud& c) { return chain_mask(c, chain({"gates"})); }, 0.99, 0.15, 0.15},
      {"spike (median/MAD)",
       [](const LabelledCloud& c) { return spike_mask(c.cloud, SpikeFilterConfig{}); }, 0.95, 0.4,
       0.4},
      {"sor",
       [](const LabelledCloud& c) {
         return statistical_outlier_mask(c.cloud, StatisticalOutlierConfig{}, 2);
       },
       0.95, 0.8, 0.3},
      {"time",
       [](const LabelledCloud& c) {
         return time_filter_mask(c.cloud, c.ping, TimeFilterConfig{}, 2);
       },
       0.85, 0.95, 0.95},
      {"chain gates,spike,sor,time",
       [](const LabelledCloud& c) {
         return chain_mask(c, chain({"gates", "spike", "sor", "time"}));
       },
       0.85, 0.99, 0.99},
  };
}

class SpikeRemoval : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(SpikeRemoval, PrecisionAndRecallAgainstTheLabels) {
  const auto& [name, noise] = GetParam();
  const Scene& s = scene(name, noise);
  std::printf("%s, %s noise:\n| filter | outliers | removed | precision | recall | seabed lost |\n",
              name.c_str(), noise.c_str());
  for (const Case& k : cases()) {
    const Score score = evaluate(s, k.mask);
    score.print(k.name);
    EXPECT_GT(score.outliers, 100u);
    EXPECT_GE(score.precision(), k.min_precision) << k.name;
    EXPECT_GE(score.recall(), noise == "noisy" ? k.min_recall_noisy : k.min_recall_default)
        << k.name;
    EXPECT_LE(score.seabed_loss(), 0.01) << k.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, SpikeRemoval,
                         ::testing::Combine(::testing::Values("pockmarks", "pipeline"),
                                            ::testing::Values("default", "noisy")),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + std::get<1>(info.param);
                         });

// The true seabed near relief is not eaten: seabed soundings within 2 m of a pipeline
// axis or a pockmark rim are removed no more often than elsewhere (plus a small margin).
TEST_P(SpikeRemoval, TheChainDoesNotEatPipelinesOrPockmarkRims) {
  const auto& [name, noise] = GetParam();
  const Scene& s = scene(name, noise);
  const FiltersConfig cfg = chain({"gates", "spike", "sor", "time"});
  std::size_t near = 0, near_removed = 0;
  for (const LabelledCloud& c : s.submaps) {
    const std::vector<bool> keep = chain_mask(c, cfg);
    for (std::size_t i = 0; i < keep.size(); ++i) {
      if (c.label[i]) continue;
      const Eigen::Vector3d w = c.T_world_submap * c.cloud.points[i];
      if (test::distance_to_feature(s.sim.terrain, w.x(), w.y()) > 2.0) continue;
      ++near, near_removed += !keep[i];
    }
  }
  const double loss = static_cast<double>(near_removed) / near;
  std::printf("%s, %s: %zu seabed soundings within 2 m of features, %.4f %% removed\n",
              name.c_str(), noise.c_str(), near, 100 * loss);
  EXPECT_GT(near, 1000u);
  EXPECT_LT(loss, 0.01);
}

}  // namespace
}  // namespace slam
