#pragma once
// Pipeline step 1: the survey cut into submaps built with dead reckoning (and, for
// simulated surveys, the same soundings placed with the true navigation), cleaned.
#include <cstddef>
#include <vector>

#include "config/pipeline_config.hpp"
#include "core/survey.hpp"
#include "filters/filter_chain.hpp"
#include "submap/cloud_store.hpp"

namespace slam {

struct SubmapSet {
  std::vector<Submap> submaps;  ///< built with the survey's (DR) navigation
  /// Same spans and points with nav_truth; empty if unknown. Their clouds may be in a
  /// CloudStore instead (build_submaps' truth_store): then only spans and poses are here.
  std::vector<Submap> truth_submaps;
  FilterReport filters;            ///< per stage, summed over the submaps
  std::size_t spikes_removed = 0;  ///< filters.removed("spike")
};

/// Whether build_submaps attaches per-point covariances (submap/point_noise.hpp):
/// point_noise.attach "always", or "auto" with a registration method that uses them.
bool wants_point_covariances(const PipelineConfig& config);

/// Splits, builds and cleans every submap; drops those below submaps.min_points and
/// renumbers the rest 0..n-1. The DR submaps carry
/// per-point covariances when wants_point_covariances(config). Throws InputError if none is left.
/// With `truth_store`, each truth submap's cloud is written to it (entry = submap id) as soon
/// as it is built and freed in memory: truth_submaps then hold spans and poses only.
/// With `release` (the survey itself, writable), each span's beams are released
/// (Survey::release_beams) once its clouds are built, so the soundings are held once, not
/// twice, while the submaps are built; the rest at the end.
SubmapSet build_submaps(const Survey& survey, const PipelineConfig& config,
                        CloudStore* truth_store = nullptr, Survey* release = nullptr);

}  // namespace slam
