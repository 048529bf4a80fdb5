#include "filters/filter_chain.hpp"

#include <algorithm>
#include <chrono>

#include "core/error.hpp"

namespace slam {
namespace {

const std::vector<std::string> kStages = {"gates", "spike", "sor",    "time",
                                          "mls",   "voxel", "uniform"};

bool has_gates(const FiltersConfig& c) {
  return std::find(c.order.begin(), c.order.end(), "gates") != c.order.end();
}

}  // namespace

FilterReport& FilterReport::operator+=(const FilterReport& o) {
  for (const FilterStageReport& s : o.stages) {
    auto it = std::find_if(stages.begin(), stages.end(),
                           [&](const FilterStageReport& t) { return t.stage == s.stage; });
    if (it == stages.end()) {
      stages.push_back(s);
      continue;
    }
    it->removed += s.removed, it->moved += s.moved, it->seconds += s.seconds;
  }
  return *this;
}

std::size_t FilterReport::removed(const std::string& stage) const {
  for (const FilterStageReport& s : stages)
    if (s.stage == stage) return s.removed;
  return 0;
}

std::size_t FilterReport::total_removed() const {
  std::size_t n = 0;
  for (const FilterStageReport& s : stages) n += s.removed;
  return n;
}

void validate(const FiltersConfig& c) {
  for (std::size_t i = 0; i < c.order.size(); ++i) {
    const std::string& s = c.order[i];
    if (std::find(kStages.begin(), kStages.end(), s) == kStages.end())
      throw ConfigError(
          "filters.order",
          "unknown stage '" + s + "' (expected gates, spike, sor, time, mls, voxel, uniform)");
    if (std::find(c.order.begin(), c.order.begin() + i, s) != c.order.begin() + i)
      throw ConfigError("filters.order", "stage '" + s + "' listed twice");
    if (s == "gates" && i != 0)
      throw ConfigError("filters.order",
                        "gates act on beams before the cloud is built: list them first");
  }
  validate(c.gates, "filters.gates.");
  validate(c.sor, "filters.sor.");
  validate(c.time, "filters.time.");
  validate(c.mls, "filters.mls.");
  validate(c.voxel, "filters.voxel.");
  validate(c.uniform, "filters.uniform.");
}

std::function<bool(const Beam&)> beam_selector(const FiltersConfig& c) {
  if (!has_gates(c)) return [](const Beam& b) { return beam_has_value(b); };
  const BeamGateConfig gates = c.gates;
  return [gates](const Beam& b) { return beam_passes_gates(b, gates); };
}

FilterReport filter_submap(Submap& m, Submap* truth, const FiltersConfig& c,
                           std::size_t gated_beams, int threads) {
  using Clock = std::chrono::steady_clock;
  FilterReport report;
  for (const std::string& stage : c.order) {
    FilterStageReport r;
    r.stage = stage;
    const auto t0 = Clock::now();
    std::vector<bool> keep;
    if (stage == "gates") {
      r.removed = gated_beams;
    } else if (stage == "spike") {
      keep = spike_mask(m.cloud, c.spike);
    } else if (stage == "sor") {
      keep = statistical_outlier_mask(m.cloud, c.sor, threads);
    } else if (stage == "time") {
      keep = time_filter_mask(m.cloud, m.ping_of_point, c.time, threads);
    } else if (stage == "voxel") {
      keep = voxel_subsample_mask(m.cloud, c.voxel);
    } else if (stage == "uniform") {
      keep = uniform_subsample_mask(m.cloud, c.uniform);
    } else if (stage == "mls") {
      // The truth copy gets the same corrections: each point's shift, computed once on
      // the submap, moved over to the truth copy's frame unchanged (the two frames differ
      // by the navigation's error, a rotation of a degree or so: < 2 mm on a 0.1 m shift).
      std::vector<Eigen::Vector3d> before;
      if (truth) before = m.cloud.points;
      r.moved = mls_smooth(m.cloud, c.mls, threads).moved;
      if (truth)
        for (std::size_t i = 0; i < before.size(); ++i)
          truth->cloud.points[i] += m.cloud.points[i] - before[i];
    }
    if (!keep.empty()) {
      if (truth) apply_mask(keep, truth->cloud, &truth->ping_of_point);
      r.removed = apply_mask(keep, m.cloud, &m.ping_of_point);
    }
    r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    report.stages.push_back(r);
  }
  return report;
}

}  // namespace slam
