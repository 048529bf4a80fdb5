#include "pipeline/submap_builder.hpp"

#include <string>

#include "core/error.hpp"

namespace slam {

SubmapSet build_submaps(const Survey& survey, const PipelineConfig& cfg) {
  SubmapSet out;
  const std::vector<SubmapSpan> spans = split_into_submaps(survey, survey.nav, cfg.submaps);
  for (const SubmapSpan& span : spans) {
    Submap m = make_submap(survey, span, survey.nav);
    if (static_cast<int>(m.cloud.size()) < cfg.submaps.min_points) continue;
    const std::vector<bool> keep = spike_mask(m.cloud, cfg.spike_filter);
    if (survey.nav_truth) {
      Submap t = make_submap(survey, span, *survey.nav_truth);
      apply_mask(keep, t.cloud, &t.ping_of_point);
      t.span.id = static_cast<int>(out.submaps.size());
      out.truth_submaps.push_back(std::move(t));
    }
    out.spikes_removed += apply_mask(keep, m.cloud, &m.ping_of_point);
    m.span.id = static_cast<int>(out.submaps.size());
    out.submaps.push_back(std::move(m));
  }
  if (out.submaps.empty())
    throw InputError(survey.name + ": no submap has " + std::to_string(cfg.submaps.min_points) +
                     " valid soundings (submaps.min_points); nothing to map");
  return out;
}

}  // namespace slam
