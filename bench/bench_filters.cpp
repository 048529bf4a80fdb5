// Noise filters on full-scale simulated surveys: each filter's time over the whole
// submap set, its precision and recall against the injected (labelled) spikes and
// clutter, and in the same run the whole pipeline's time with the default filters and
// with the noisy-data chain (configs/noisy.yaml).
//
//   bench_filters [--scene pockmarks|pipeline] [--scale full|small] [--threads N]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "config/config_yaml.hpp"
#include "filters/filter_chain.hpp"
#include "pipeline/pipeline.hpp"
#include "sim/simulator.hpp"

namespace {

using namespace slam;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Submaps of the survey (every beam with a value) with each point's label.
struct Labelled {
  Submap submap;
  std::vector<char> label;
};

std::vector<Labelled> labelled_submaps(const SimulatedSurvey& sim) {
  std::vector<Labelled> out;
  const Survey& s = sim.survey;
  for (const SubmapSpan& span : split_into_submaps(s, s.nav, SubmapConfig{})) {
    Labelled l;
    l.submap = make_submap(s, span, s.nav, [](const Beam& b) { return beam_has_value(b); });
    for (std::size_t i = span.first_ping; i <= span.last_ping; ++i)
      for (std::size_t j = 0; j < s.pings[i].beams.size(); ++j)
        if (beam_has_value(s.pings[i].beams[j])) l.label.push_back(sim.spike_truth[i][j]);
    out.push_back(std::move(l));
  }
  return out;
}

// The chain on a copy of `base` (gates on its beams, as the submap builder applies
// them, then the cloud stages); `idx` (optional) loses the same points. Returns seconds.
double apply(const Survey& s, const Submap& base, const FiltersConfig& cfg, int threads, Submap* idx) {
  Submap m = base;
  const auto t0 = Clock::now();
  FiltersConfig stages = cfg;
  std::size_t gated = 0;
  if (!cfg.order.empty() && cfg.order.front() == "gates") {
    std::vector<bool> pass;
    for (std::size_t i = m.span.first_ping; i <= m.span.last_ping; ++i)
      for (const Beam& b : s.pings[i].beams)
        if (beam_has_value(b)) pass.push_back(beam_passes_gates(b, cfg.gates));
    gated = apply_mask(pass, m.cloud, &m.ping_of_point);
    if (idx) apply_mask(pass, idx->cloud, &idx->ping_of_point);
    stages.order.erase(stages.order.begin());
  }
  filter_submap(m, idx, stages, SpikeFilterConfig{}, gated, threads);
  return since(t0);
}

void run(const std::string& scene, const std::string& scale, const std::string& noise, int threads) {
  SimulationConfig sc;
  sc.scene = scene, sc.scale = scale, sc.noise = noise;
  const SimulatedSurvey sim = simulate(sc);
  const std::vector<Labelled> submaps = labelled_submaps(sim);
  std::size_t points = 0, outliers = 0;
  for (const Labelled& l : submaps) {
    points += l.submap.cloud.size();
    for (char c : l.label) outliers += c != 0;
  }
  std::printf("\n%s %s, %s noise: %zu submaps, %zu soundings, %zu injected outliers, %d threads\n",
              scene.c_str(), scale.c_str(), noise.c_str(), submaps.size(), points, outliers, threads);
  std::printf("| stage | time [s] | removed | precision | recall |\n|---|---|---|---|---|\n");
  const std::vector<std::vector<std::string>> chains = {
      {"gates"}, {"spike"}, {"sor"}, {"time"}, {"mls"}, {"voxel"}, {"uniform"},
      {"gates", "spike", "sor", "time"}, {"gates", "spike", "sor", "time", "mls"}};
  for (const auto& order : chains) {
    FiltersConfig cfg;
    cfg.order = order;
    const bool moves_only = order == std::vector<std::string>{"mls"};
    std::size_t removed = 0, true_removed = 0;
    double seconds = 0;
    for (const Labelled& l : submaps) {
      seconds += apply(sim.survey, l.submap, cfg, threads, nullptr);
      if (moves_only) continue;
      // Scored outside the timing: a copy whose ping_of_point is the point index.
      Submap idx = l.submap;
      for (std::size_t i = 0; i < idx.ping_of_point.size(); ++i)
        idx.ping_of_point[i] = static_cast<std::uint32_t>(i);
      apply(sim.survey, l.submap, cfg, threads, &idx);
      std::vector<bool> keep(l.label.size(), false);
      for (std::uint32_t i : idx.ping_of_point) keep[i] = true;
      for (std::size_t i = 0; i < keep.size(); ++i)
        if (!keep[i]) ++removed, true_removed += l.label[i] != 0;
    }
    std::string name;
    for (const auto& s : order) name += (name.empty() ? "" : ",") + s;
    if (moves_only)
      std::printf("| %s | %.3f | 0 (moves points) | – | – |\n", name.c_str(), seconds);
    else
      std::printf("| %s | %.3f | %zu | %.4f | %.4f |\n", name.c_str(), seconds, removed,
                  removed ? static_cast<double>(true_removed) / removed : 1.0,
                  static_cast<double>(true_removed) / outliers);
  }
  for (const char* preset : {"pockmarks.yaml", "noisy.yaml"}) {
    PipelineConfig cfg = load_pipeline_config(std::string(BATHYSLAM_SOURCE_DIR) + "/configs/" + preset,
                                              {"num_threads=" + std::to_string(threads)});
    const PipelineResult r = run_pipeline(sim.survey, cfg, nullptr);
    double filter_s = 0;
    for (const FilterStageReport& f : r.filters.stages) filter_s += f.seconds;
    std::printf("pipeline with configs/%s: total %.2f s (submaps %.2f s, of which filters %.2f s), "
                "%zu removed; optimized consistency %.4f m, submap ATE %.3f m\n",
                preset, r.times.total, r.times.submaps, filter_s, r.filters.total_removed(),
                r.metrics_optimized.consistency.rms, r.metrics_optimized.submap_ate.ate_rms);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene = "pockmarks", scale = "full";
  int threads = 2;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--scene")) scene = argv[i + 1];
    else if (!std::strcmp(argv[i], "--scale")) scale = argv[i + 1];
    else if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    else {
      std::fprintf(stderr, "usage: bench_filters [--scene S] [--scale full|small] [--threads N]\n");
      return 2;
    }
  }
  for (const char* noise : {"default", "noisy"}) run(scene, scale, noise, threads);
  return 0;
}
