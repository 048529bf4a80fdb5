// bathyslam plan --survey S [--config C] [--set key=value ...] --work W
#include <iostream>

#include "command.hpp"
#include "core/progress.hpp"
#include "run_common.hpp"
#include "staged/stages.hpp"

namespace bathyslam_app {
namespace {

struct PlanArgs {
  std::string survey, config, work;
  std::vector<std::string> set;
  bool quiet = false;
};

RegisterCommand reg(
    "plan",
    "Staged run, step 1: build and store the submaps and write round 0's registration manifest "
    "into a work directory (then register-pairs, solve)",
    [](CLI::App& sub) {
      auto a = std::make_shared<PlanArgs>();
      sub.add_option("--survey", a->survey, "interchange directory or vendor file(s)")->required();
      sub.add_option("--config", a->config,
                     "YAML configuration; without it the settings are derived from the survey, "
                     "as run derives them");
      sub.add_option("--set", a->set, "override a configuration key: section.key=value");
      sub.add_option("--work", a->work, "work directory to create (must not exist or be empty)")
          ->required();
      sub.add_flag("--quiet", a->quiet, "print only the summary");
      return [a]() {
        const slam::PipelineConfig checked = check_config(a->config, a->set);
        slam::set_progress_style(slam::progress_style_for_stderr(a->quiet));
        const slam::Survey survey = load_and_describe(a->survey);
        const ResolvedConfig cfg = resolve_config(a->config, a->set, checked, survey, a->quiet);
        const slam::PlanOutcome o = slam::plan_stage(a->survey, survey, cfg.config, cfg.comment,
                                                     a->work, pipeline_log(a->quiet));
        std::cout << "planned " << o.plan.submaps << " submaps in " << a->work
                  << "; round 0: " << o.requests
                  << " registrations (bathyslam register-pairs --work " << shell_quoted(a->work)
                  << " --shard i/N, then bathyslam solve)\n";
        return 0;
      };
    });

}  // namespace
}  // namespace bathyslam_app
