// bathyslam solve --work W --out OUT [--survey S]
#include <iostream>

#include "command.hpp"
#include "core/output_dir.hpp"
#include "core/progress.hpp"
#include "run_common.hpp"
#include "sim/simulator.hpp"
#include "staged/stages.hpp"

namespace bathyslam_app {
namespace {

struct SolveArgs {
  std::string work, out, survey;
  bool quiet = false;
};

RegisterCommand reg(
    "solve",
    "Staged run, step 3: merge every round's shard files and optimise; export what run exports, "
    "or write the next round's manifest when the schedule needs more registrations",
    [](CLI::App& sub) {
      auto a = std::make_shared<SolveArgs>();
      sub.add_option("--work", a->work, "work directory written by plan")->required();
      sub.add_option("--out", a->out, "output directory (written once the last round is in)")
          ->required();
      sub.add_option("--survey", a->survey,
                     "the planned survey, if it moved since plan (default: the path plan "
                     "recorded)");
      sub.add_flag("--quiet", a->quiet, "print only the summary");
      return [a]() {
        const slam::PlanRecord plan = slam::read_plan(a->work);  // fail fast: no work directory
        const slam::WorkConfig cfg = slam::read_work_config(a->work);
        const std::string survey_path = a->survey.empty() ? plan.survey : a->survey;
        slam::OutputDir out(a->out);  // locked; --out untouched unless the last round is in
        slam::set_progress_style(slam::progress_style_for_stderr(a->quiet));
        const slam::Survey survey = load_and_describe(survey_path);
        slam::SolveOutcome o =
            slam::solve_stage(a->work, survey, cfg.config, pipeline_log(a->quiet),
                              slam::simulated_seabed(survey_path));
        if (!o.finished) {
          std::cout << "round " << o.next_round << ": " << o.requests
                    << " registrations depend on the graph solved so far; manifest written to "
                    << (slam::manifest_file(a->work, o.next_round)).string()
                    << " (register-pairs --shard i/N, then solve again)\n";
          return 0;
        }
        slam::RunInfo info;
        info.survey_path = survey_path;
        info.command_line =
            "bathyslam solve --work " + shell_quoted(a->work) + " --out " + shell_quoted(a->out);
        if (!a->survey.empty()) info.command_line += " --survey " + shell_quoted(a->survey);
        if (a->quiet) info.command_line += " --quiet";
        std::cout << "solved " << a->work << " from " << o.results << " registrations\n";
        return export_run(out, survey_path, survey, cfg.config, cfg.comment, o.result, info);
      };
    });

}  // namespace
}  // namespace bathyslam_app
