// bathyslam evaluate --survey DIR [--nav FILE] [--config FILE] [--set k=v]
// Scores a navigation solution (default: the survey's own nav.csv) by the map it
// produces: soundings are re-georeferenced with it submap by submap, and the
// consistency metric, ATE and height error (when the truth is known) are printed
// side by side with dead reckoning and ground truth.
#include <iostream>

#include "command.hpp"
#include "config/config_yaml.hpp"
#include "core/error.hpp"
#include "eval/map_metrics.hpp"
#include "filters/filter_chain.hpp"
#include "io/load_survey.hpp"
#include "io/survey_csv.hpp"
#include "pipeline/run_outputs.hpp"
#include "sim/simulator.hpp"

namespace bathyslam_app {
namespace {

struct EvalArgs {
  std::string survey, nav, config;
  std::vector<std::string> set;
};

RegisterCommand reg(
    "evaluate", "Score a navigation solution by the consistency of its map", [](CLI::App& sub) {
      auto a = std::make_shared<EvalArgs>();
      sub.add_option("--survey", a->survey, "survey (interchange directory or vendor files)")
          ->required();
      sub.add_option("--nav", a->nav,
                     "navigation to score (nav.csv columns; default: the survey's)");
      sub.add_option("--config", a->config, "YAML configuration (submaps, filters, evaluation)");
      sub.add_option("--set", a->set, "override a configuration key: section.key=value");
      return [a]() {
        using namespace slam;
        const PipelineConfig cfg = load_pipeline_config(a->config, a->set);
        Survey survey = load_survey(a->survey);
        std::vector<NavSample> nav = survey.nav;
        if (!a->nav.empty()) {
          nav = read_nav_csv(a->nav, survey.geo);
          if (nav.size() != survey.nav.size())
            throw InputError::in_file(a->nav, "has " + std::to_string(nav.size()) +
                                                  " rows, the survey's nav.csv " +
                                                  std::to_string(survey.nav.size()));
        }
        const std::function<double(double, double)> seabed = simulated_seabed(a->survey);
        // The same submaps for every map: cut with dead reckoning and cleaned once by the
        // configured filters (filters.order), the same soundings removed from every map.
        const std::vector<SubmapSpan> spans = split_into_submaps(survey, survey.nav, cfg.submaps);
        const auto use_beam = beam_selector(cfg.filters);
        MapPlacement dr, est, truth;
        dr.nav = &survey.nav;
        est.nav = &nav;
        if (survey.nav_truth) truth.nav = &*survey.nav_truth;
        auto add = [&](MapPlacement& m, const Submap& sm) {
          m.points.push_back(world_points(sm, sm.T_world_submap));
          m.anchors.push_back(sm.T_world_submap.translation());
        };
        for (const SubmapSpan& s : spans) {
          Submap base = make_submap(survey, s, survey.nav, use_beam);
          if (static_cast<int>(base.cloud.size()) < cfg.submaps.min_points) continue;
          Submap evaluated = make_submap(survey, s, nav, use_beam);
          if (survey.nav_truth) {
            // The filters are deterministic: a second pass over a copy of the DR submap
            // removes the same soundings from the truth map.
            Submap base_copy = base, t = make_submap(survey, s, *survey.nav_truth, use_beam);
            filter_submap(base_copy, &t, cfg.filters, 0, cfg.num_threads);
            add(truth, t);
          }
          filter_submap(base, &evaluated, cfg.filters, 0, cfg.num_threads);
          add(est, evaluated);
          add(dr, base);
        }
        const bool nt = survey.nav_truth.has_value();
        const SurveyMapMetrics m =
            evaluate_survey_maps(dr, est, nt ? &truth : nullptr, cfg.evaluation, seabed);
        PipelineResult r;  // only the metrics are filled: summary_table prints them
        r.metrics_dr = m.dr;
        r.metrics_optimized = m.evaluated;
        r.metrics_truth = m.truth;
        std::cout << spans.size()
                  << " submaps; rows: the survey's nav.csv, the navigation evaluated"
                  << (a->nav.empty() ? " (the same)" : " (" + a->nav + ")")
                  << (nt ? ", the true navigation" : "") << "\n\n"
                  << summary_table(r, a->nav.empty() ? "nav.csv" : "evaluated");
        return 0;
      };
    });

}  // namespace
}  // namespace bathyslam_app
