#include "pipeline/submap_builder.hpp"

#include <cassert>
#include <string>

#include "core/error.hpp"
#include "core/free_memory.hpp"
#include "core/progress.hpp"

namespace slam {

bool wants_point_covariances(const PipelineConfig& cfg) {
  return cfg.point_noise.attach == CovarianceAttach::kAlways ||
         (cfg.point_noise.attach == CovarianceAttach::kAuto &&
          method_uses_point_covariances(cfg.registration.method));
}

SubmapSet build_submaps(const Survey& survey, const PipelineConfig& cfg, CloudStore* truth_store,
                        Survey* release) {
  assert(!release || release == &survey);
  SubmapSet out;
  const std::vector<SubmapSpan> spans = split_into_submaps(survey, survey.nav, cfg.submaps);
  const auto use_beam = beam_selector(cfg.filters);  // the gates, per ping stream
  const bool covariances = wants_point_covariances(cfg);
  Progress progress("submaps and filters", spans.size(), "submaps");
  for (const SubmapSpan& span : spans) {
    progress.advance();
    Submap m = make_submap(survey, span, survey.nav, use_beam);
    if (static_cast<int>(m.cloud.size()) < cfg.submaps.min_points) continue;
    std::size_t beams = 0;
    for (std::size_t i = span.first_ping; i <= span.last_ping; ++i)
      beams += survey.pings[i].beams.size();
    const std::size_t gated = beams - m.cloud.size();
    // The cloud stages in the configured order; the truth copy loses the same points.
    Submap t;
    if (survey.nav_truth) t = make_submap(survey, span, *survey.nav_truth, use_beam);
    out.filters +=
        filter_submap(m, survey.nav_truth ? &t : nullptr, cfg.filters, gated, cfg.num_threads);
    if (covariances) attach_point_covariances(m, survey, survey.nav, cfg.point_noise);
    m.cloud.points.shrink_to_fit();  // the gates and filters dropped some: held all run long
    m.ping_of_point.shrink_to_fit();
    m.span.id = t.span.id = static_cast<int>(out.submaps.size());
    // This span's beams are in its clouds now (spans do not overlap): held once, not twice.
    if (release) release->release_beams(span.first_ping, span.last_ping + 1);
    if (release && out.submaps.size() % 16 == 0) return_free_memory();
    if (survey.nav_truth && truth_store) truth_store->put(m.span.id, t);  // its cloud to disk
    if (survey.nav_truth) out.truth_submaps.push_back(std::move(t));
    out.submaps.push_back(std::move(m));
  }
  if (release) release->release_beams();  // the pings outside every span, and the pages
  out.spikes_removed = out.filters.removed("spike");
  if (out.submaps.empty())
    throw InputError(survey.name + ": no submap has " + std::to_string(cfg.submaps.min_points) +
                     " valid soundings (submaps.min_points); nothing to map");
  return out;
}

}  // namespace slam
