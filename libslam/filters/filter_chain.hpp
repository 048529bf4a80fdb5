#pragma once
// The configured sequence of sonar noise filters. `gates` acts on beams while a
// submap's cloud is built (per ping stream) and must come first; every other stage
// acts on a submap's cloud in the configured order. Each stage reports what it did.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "filters/beam_gates.hpp"
#include "filters/mls_smoothing.hpp"
#include "filters/spike_filter.hpp"
#include "filters/statistical_outlier.hpp"
#include "filters/subsampling.hpp"
#include "filters/time_filter.hpp"
#include "submap/submap.hpp"

namespace slam {

struct FiltersConfig {
  /// Stages in order: gates, spike, sor, time, mls, voxel, uniform (each at most once).
  std::vector<std::string> order = {"gates", "spike"};
  BeamGateConfig gates;
  SpikeFilterConfig spike;  ///< the "spike" stage
  StatisticalOutlierConfig sor;
  TimeFilterConfig time;
  MlsConfig mls;
  VoxelSubsampleConfig voxel;
  UniformSubsampleConfig uniform;
};

struct FilterStageReport {
  std::string stage;
  std::size_t removed = 0;  ///< points removed (beams, for gates)
  std::size_t moved = 0;    ///< points moved (mls)
  double seconds = 0;       ///< [s] wall time summed over submaps
};

struct FilterReport {
  std::vector<FilterStageReport> stages;                ///< in the configured order
  FilterReport& operator+=(const FilterReport& other);  ///< stage-wise sums
  std::size_t removed(const std::string& stage) const;  ///< 0 if the stage did not run
  std::size_t total_removed() const;
};

/// Throws ConfigError naming filters.<key> for an unknown, repeated or misplaced stage
/// or a bad setting of a configured stage.
void validate(const FiltersConfig& config);

/// Which beams become soundings: the gates if configured, else every beam with a value.
std::function<bool(const Beam&)> beam_selector(const FiltersConfig& config);

/// Runs the cloud stages on `submap`. `truth` (optional: the same soundings placed with
/// another navigation, one-to-one with submap's points) loses exactly the same points;
/// smoothing (mls) is computed on `submap` and each point's shift applied to `truth` too.
/// `gated_beams` is reported as the gates' count when gates are configured.
FilterReport filter_submap(Submap& submap, Submap* truth, const FiltersConfig& config,
                           std::size_t gated_beams, int num_threads = 1);

}  // namespace slam
