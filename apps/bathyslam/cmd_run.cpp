// bathyslam run --survey DIR --config FILE --out DIR [--set key=value ...]
#include "command.hpp"
#include "core/output_dir.hpp"
#include "core/progress.hpp"
#include "run_common.hpp"
#include "sim/simulator.hpp"

namespace bathyslam_app {
namespace {

struct RunArgs {
  std::string survey, config, out;
  std::vector<std::string> set;
  bool quiet = false;
};

slam::RunInfo run_info(const RunArgs& a) {
  slam::RunInfo info;
  info.survey_path = a.survey;
  info.command_line = "bathyslam run --survey " + shell_quoted(a.survey);
  if (!a.config.empty()) info.command_line += " --config " + shell_quoted(a.config);
  info.command_line += " --out " + shell_quoted(a.out);
  for (const std::string& s : a.set) info.command_line += " --set " + shell_quoted(s);
  if (a.quiet) info.command_line += " --quiet";
  return info;
}

RegisterCommand reg(
    "run", "Run the whole pipeline on a survey and export the corrected map", [](CLI::App& sub) {
      auto a = std::make_shared<RunArgs>();
      sub.add_option("--survey", a->survey, "interchange directory or vendor file(s)")->required();
      sub.add_option(
          "--config", a->config,
          "YAML configuration (configs/*.yaml); without it the settings are derived from "
          "the survey (swath width, sounding spacing, depth noise) and recorded in config.yaml");
      sub.add_option("--out", a->out, "output directory")->required();
      sub.add_option("--set", a->set, "override a configuration key: section.key=value");
      sub.add_flag("--quiet", a->quiet, "print only the summary");
      return [a]() {
        // A configuration file is checked before the survey is read (fail fast); without one,
        // the survey is read first and the settings derived from it.
        const slam::PipelineConfig checked = check_config(a->config, a->set);
        slam::OutputDir out(
            a->out);  // before any work; locked; --out untouched unless the run succeeds
        slam::set_progress_style(slam::progress_style_for_stderr(a->quiet));
        slam::Survey survey = load_and_describe(a->survey);
        const ResolvedConfig cfg = resolve_config(a->config, a->set, checked, survey, a->quiet);
        // Scratch files (the truth clouds' store) inside the staging directory of --out: gone
        // before the outputs are moved in, and with the staging directory on a failure.
        slam::PipelineResult r =
            slam::run_pipeline_releasing(survey, cfg.config, pipeline_log(a->quiet),
                                         slam::simulated_seabed(a->survey), out.staging());
        return export_run(out, a->survey, survey, cfg.config, cfg.comment, r, run_info(*a));
      };
    });

}  // namespace
}  // namespace bathyslam_app
