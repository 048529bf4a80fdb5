// Noise filters on full-scale simulated surveys: each filter's time over the whole
// submap set and its precision and recall against the injected (labelled) spikes and
// clutter; the statistical, time and MLS filters side by side with their previous
// kd-tree implementation and (built with PCL) pcl::StatisticalOutlierRemoval and
// pcl::MovingLeastSquares on the same clouds; and in the same run the whole pipeline's
// time with the default filters and with the noisy-data chain (configs/noisy.yaml),
// with and without its MLS stage.
//
//   bench_filters [--scene pockmarks|pipeline] [--scale full|small] [--threads N]
//                 [--noise default|noisy|both] [--pipeline on|off]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <string>
#include <vector>

#include "baselines/pcl_filters.hpp"
#include "config/config_yaml.hpp"
#include "filters/filter_chain.hpp"
#include "pipeline/pipeline.hpp"
#include "sim/simulator.hpp"

namespace {

using namespace slam;
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Wall time and the process's CPU time (all threads): on a shared, loaded machine the CPU
// time says more about the work than the wall time does.
double cpu_now() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
struct Timing {
  double wall = 0, cpu = 0;
};
template <typename Fn>
void timed(Timing& t, Fn&& fn) {
  const auto t0 = Clock::now();
  const double c0 = cpu_now();
  fn();
  t.wall += since(t0), t.cpu += cpu_now() - c0;
}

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
double apply(const Survey& s, const Submap& base, const FiltersConfig& cfg, int threads,
             Submap* idx) {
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
  filter_submap(m, idx, stages, gated, threads);
  return since(t0);
}

// Removal counts against the labels, and how many verdicts differ from a reference.
struct Score {
  std::size_t removed = 0, true_removed = 0, differ = 0;
  Timing time;
  void add(const std::vector<char>& label, const std::vector<bool>& keep,
           const std::vector<bool>& ref) {
    for (std::size_t i = 0; i < keep.size(); ++i) {
      if (!keep[i]) ++removed, true_removed += label[i] != 0;
      differ += keep[i] != ref[i];
    }
  }
  void print(const char* filter, const char* impl, std::size_t outliers) const {
    std::printf("| %s | %s | %.3f | %.3f | %zu | %.4f | %.4f | %zu |\n", filter, impl, time.wall,
                time.cpu, removed, removed ? static_cast<double>(true_removed) / removed : 1.0,
                static_cast<double>(true_removed) / outliers, differ);
  }
};

// Moved points of a smoothing against the input, and against a reference result.
struct Smoothing {
  std::size_t moved = 0, points = 0;
  Timing time;
  double shift_sum = 0, max_diff = 0;
  void add(const std::vector<Eigen::Vector3d>& in, const std::vector<Eigen::Vector3d>& out,
           const std::vector<Eigen::Vector3d>& ref) {
    points += in.size();
    for (std::size_t i = 0; i < in.size(); ++i) {
      const double s = (out[i] - in[i]).norm();
      if (s > 1e-4) ++moved, shift_sum += s;  // above PCL's float rounding
      max_diff = std::max(max_diff, (out[i] - ref[i]).norm());
    }
  }
  void print(const char* impl) const {
    std::printf("| mls | %s | %.3f | %.3f | %zu of %zu | %.4f | %.4f |\n", impl, time.wall,
                time.cpu, moved, points, moved ? shift_sum / moved : 0.0, max_diff);
  }
};

void compare_implementations(const std::vector<Labelled>& submaps, std::size_t outliers,
                             int threads) {
  const bool pcl = bench::have_pcl();
  std::printf(
      "\nsame clouds, each filter alone (\"differ\": points whose verdict differs from ours)%s\n",
      pcl ? "" : "; built without PCL (BATHYSLAM_BENCH_PCL=OFF): no PCL rows");
  std::printf(
      "| filter | implementation | time [s] | cpu [s] | removed | precision | recall | differ |\n"
      "|---|---|---|---|---|---|---|---|\n");
  const StatisticalOutlierConfig sor;
  Score ours, kd, pcl_sor;
  for (const Labelled& l : submaps) {
    const PointCloud& c = l.submap.cloud;
    std::vector<bool> a, b, p;
    timed(ours.time, [&] { a = statistical_outlier_mask(c, sor, threads, NeighbourSearch::grid); });
    timed(kd.time, [&] { b = statistical_outlier_mask(c, sor, threads, NeighbourSearch::kdtree); });
    ours.add(l.label, a, a), kd.add(l.label, b, a);
    if (!pcl) continue;
    timed(pcl_sor.time, [&] { p = bench::pcl_sor_mask(c.points, sor.k, sor.n_sigma); });
    pcl_sor.add(l.label, p, a);
  }
  ours.print("sor", "ours (grid)", outliers);
  kd.print("sor", "ours, previous (kd-tree)", outliers);
  if (pcl) pcl_sor.print("sor", "pcl::StatisticalOutlierRemoval (k 8, 3 sigma)", outliers);
  const TimeFilterConfig tf;
  Score t_ours, t_kd;
  for (const Labelled& l : submaps) {
    std::vector<bool> a, b;
    timed(t_ours.time,
          [&] { a = time_filter_mask(l.submap.cloud, l.submap.ping_of_point, tf, threads); });
    timed(t_kd.time, [&] {
      b = time_filter_mask(l.submap.cloud, l.submap.ping_of_point, tf, threads,
                           NeighbourSearch::kdtree);
    });
    t_ours.add(l.label, a, a), t_kd.add(l.label, b, a);
  }
  t_ours.print("time", "ours (grid, ping-rank order)", outliers);
  t_kd.print("time", "ours, previous (kd-tree radius search)", outliers);
  std::printf(
      "\n| filter | implementation | time [s] | cpu [s] | moved | mean shift [m] | max distance "
      "from ours [m] |\n|---|---|---|---|---|---|---|\n");
  const MlsConfig mc;
  Smoothing m_ours, m_kd, m_pcl;
  for (const Labelled& l : submaps) {
    const std::vector<Eigen::Vector3d>& in = l.submap.cloud.points;
    PointCloud a = l.submap.cloud, b = l.submap.cloud;
    timed(m_ours.time, [&] { mls_smooth(a, mc, threads, NeighbourSearch::grid); });
    timed(m_kd.time, [&] { mls_smooth(b, mc, threads, NeighbourSearch::kdtree); });
    m_ours.add(in, a.points, a.points), m_kd.add(in, b.points, a.points);
    if (!pcl) continue;
    std::vector<Eigen::Vector3d> p;
    timed(m_pcl.time, [&] {
      p = bench::pcl_mls(in, mc.radius, mc.order, 0.25 * mc.radius * mc.radius, threads);
    });
    m_pcl.add(in, p, a.points);
  }
  m_ours.print("ours (grid, 24 nearest in 2 m, max shift 0.1 m)");
  m_kd.print("ours, previous (kd-tree)");
  if (pcl) m_pcl.print("pcl::MovingLeastSquares (2 m, order 2, no max shift)");
}

void run(const std::string& scene, const std::string& scale, const std::string& noise, int threads,
         bool pipeline) {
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
              scene.c_str(), scale.c_str(), noise.c_str(), submaps.size(), points, outliers,
              threads);
  std::printf("| stage | time [s] | removed | precision | recall |\n|---|---|---|---|---|\n");
  const std::vector<std::vector<std::string>> chains = {{"gates"},
                                                        {"spike"},
                                                        {"sor"},
                                                        {"time"},
                                                        {"mls"},
                                                        {"voxel"},
                                                        {"uniform"},
                                                        {"gates", "spike", "sor", "time"},
                                                        {"gates", "spike", "sor", "time", "mls"}};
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
  compare_implementations(submaps, outliers, threads);
  if (!pipeline) return;
  std::printf(
      "\n| pipeline | total [s] | submaps [s] | filters [s] | filters share | removed | "
      "consistency [m] | submap ATE [m] |\n|---|---|---|---|---|---|---|---|\n");
  const std::vector<std::pair<std::string, std::string>> presets = {
      {"pockmarks.yaml", ""},
      {"noisy.yaml", ""},
      {"noisy.yaml", "filters.order=[gates, spike, sor, time]"}};
  for (const auto& [preset, extra] : presets) {
    std::vector<std::string> sets = {"num_threads=" + std::to_string(threads)};
    if (!extra.empty()) sets.push_back(extra);
    PipelineConfig cfg =
        load_pipeline_config(std::string(BATHYSLAM_SOURCE_DIR) + "/configs/" + preset, sets);
    const PipelineResult r = run_pipeline(sim.survey, cfg, nullptr);
    double filter_s = 0;
    for (const FilterStageReport& f : r.filters.stages) filter_s += f.seconds;
    std::printf("| configs/%s%s | %.2f | %.2f | %.2f | %.1f %% | %zu | %.4f | %.3f |\n",
                preset.c_str(), extra.empty() ? "" : " without mls", r.times.total, r.times.submaps,
                filter_s, 100 * filter_s / r.times.total, r.filters.total_removed(),
                r.metrics_optimized.consistency.rms, r.metrics_optimized.submap_ate.ate_rms);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene = "pockmarks", scale = "full", noise = "both";
  int threads = 2;
  bool pipeline = true;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--scene"))
      scene = argv[i + 1];
    else if (!std::strcmp(argv[i], "--scale"))
      scale = argv[i + 1];
    else if (!std::strcmp(argv[i], "--threads"))
      threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--noise"))
      noise = argv[i + 1];
    else if (!std::strcmp(argv[i], "--pipeline"))
      pipeline = !std::strcmp(argv[i + 1], "on");
    else {
      std::fprintf(stderr,
                   "usage: bench_filters [--scene S] [--scale full|small] [--threads N] "
                   "[--noise default|noisy|both] [--pipeline on|off]\n");
      return 2;
    }
  }
  for (const char* n : {"default", "noisy"})
    if (noise == "both" || noise == n) run(scene, scale, n, threads, pipeline);
  return 0;
}
