// bathyslam run --survey DIR --config FILE --out DIR [--set key=value ...]
#include <cmath>
#include <filesystem>
#include <iostream>

#include "command.hpp"
#include "config/config_yaml.hpp"
#include "core/output_dir.hpp"
#include "core/pose.hpp"
#include "core/progress.hpp"
#include "io/load_survey.hpp"
#include "pipeline/run_outputs.hpp"
#include "pipeline/survey_defaults.hpp"
#include "pipeline/uncertainty_outputs.hpp"
#include "report/report.hpp"
#include "sim/simulator.hpp"

namespace bathyslam_app {
namespace {

// The simulated dead-reckoning errors of a simulated survey (metrics.json, beside the
// refinement's estimates); empty for other surveys. heading_bias_mean_deg is the mean of the
// DR heading minus the true heading minus the deviation terms: the compass bias the
// refinement's heading_bias_deg estimates (up to its gauge, see refine/).
std::vector<std::pair<std::string, double>> dead_reckoning_truth(const std::string& dir,
                                                                 const slam::Survey& survey) {
  slam::DeadReckoningConfig d;
  if (!slam::simulated_dead_reckoning(dir, d)) return {};
  std::vector<std::pair<std::string, double>> t{
      {"dvl_scale_error", d.speed_scale_error},
      {"heading_bias_start_deg", d.heading_bias},
      {"heading_bias_walk_deg_sqrt_s", d.heading_bias_walk},
      {"deviation_cos_deg", d.deviation_cos},
      {"deviation_sin_deg", d.deviation_sin},
      {"velocity_random_walk_m_s_sqrt_s", d.velocity_random_walk},
      {"depth_offset", 0.0}};
  if (survey.nav_truth && survey.nav_truth->size() == survey.nav.size() && !survey.nav.empty()) {
    double sum = 0;
    for (std::size_t i = 0; i < survey.nav.size(); ++i) {
      const double h = (*survey.nav_truth)[i].heading_deg;
      const double e =
          slam::rad2deg(slam::wrap_angle(slam::deg2rad(survey.nav[i].heading_deg - h)));
      sum += e - d.deviation_cos * std::cos(slam::deg2rad(h)) -
             d.deviation_sin * std::sin(slam::deg2rad(h));
    }
    t.emplace_back("heading_bias_mean_deg", sum / static_cast<double>(survey.nav.size()));
  }
  return t;
}

struct RunArgs {
  std::string survey, config, out;
  std::vector<std::string> set;
  bool quiet = false;
};

// Shell-quoted if needed, so the line in the report can be pasted back.
std::string quoted(const std::string& s) {
  if (!s.empty() && s.find_first_of(" \t'\"\\$`;&|<>()*?") == std::string::npos) return s;
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

slam::RunInfo run_info(const RunArgs& a) {
  slam::RunInfo info;
  info.survey_path = a.survey;
  info.command_line = "bathyslam run --survey " + quoted(a.survey);
  if (!a.config.empty()) info.command_line += " --config " + quoted(a.config);
  info.command_line += " --out " + quoted(a.out);
  for (const std::string& s : a.set) info.command_line += " --set " + quoted(s);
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
        slam::PipelineConfig cfg;
        if (!a->config.empty())
          cfg = slam::load_pipeline_config(a->config, a->set);
        else
          slam::load_pipeline_config("", a->set);  // --set errors before the (slow) read
        slam::OutputDir out(
            a->out);  // before any work; locked; --out untouched unless the run succeeds
        slam::set_progress_style(slam::progress_style_for_stderr(a->quiet));
        const slam::Survey survey = slam::load_survey(a->survey);
        std::cerr << "survey " << survey.name << ": " << survey.pings.size() << " pings, "
                  << survey.sounding_count() << " valid soundings, " << survey.nav.size()
                  << " nav samples" << (survey.nav_truth ? " (with ground truth)" : "") << "\n";
        std::string config_comment;
        if (a->config.empty()) {
          const slam::SurveyGeometry g = slam::measure_survey(survey);
          const std::vector<slam::DerivedSetting> derived = slam::derive_settings(g);
          std::vector<std::string> overrides = slam::as_overrides(derived);
          overrides.insert(overrides.end(), a->set.begin(), a->set.end());
          cfg = slam::load_pipeline_config("", overrides);
          config_comment = slam::as_comment(g, derived);
          if (!a->quiet) std::cerr << config_comment;
        }
        const std::function<double(double, double)> seabed = slam::simulated_seabed(a->survey);
        const bool quiet = a->quiet;
        slam::PipelineResult r = slam::run_pipeline(
            survey, cfg,
            [quiet](const std::string& s) {
              if (!quiet) slam::progress_message(s);
            },
            seabed);
        r.dead_reckoning_truth = dead_reckoning_truth(a->survey, survey);
        const std::vector<std::string> output_warnings =
            slam::write_run_outputs(out.staging(), survey, cfg, r, config_comment);
        const slam::ReportSummary report =
            slam::write_run_report(out.staging(), survey, cfg, r, run_info(*a));
        out.commit();
        for (const std::string& w : r.warnings) std::cout << "warning: " << w << "\n";
        for (const std::string& w : output_warnings) std::cout << "warning: " << w << "\n";
        int accepted = 0;
        for (const auto& p : r.pairs) accepted += p.accepted;
        std::cout << r.submaps.size() << " submaps, " << r.pairs.size() << " overlapping pairs, "
                  << accepted << " registrations accepted, " << r.times.total << " s\n\n"
                  << slam::summary_table(r) << "\n"
                  << slam::vertical_offsets_text(r) << "\n"
                  << (r.uncertainty.computed ? slam::s44_table(r.uncertainty) + "\n" : "")
                  << "outputs in " << a->out << ": nav_corrected.csv submaps.csv pairs.csv"
                  << (cfg.output.write_map ? " map.ply" : "") << " dem.tif metrics.json config.yaml"
                  << (r.uncertainty.computed
                          ? std::string(cfg.uncertainty.write_soundings ? " soundings.csv" : "") +
                                " dem_uncertainty.tif" +
                                (cfg.uncertainty.write_bag && survey.geo.valid ? " dem.bag" : "")
                          : std::string())
                  << "\n"
                  << "QC report: "
                  << (std::filesystem::path(a->out) / report.file.filename()).string()
                  << " (open it in a web browser; drawn in " << report.seconds << " s)\n";
        return 0;
      };
    });

}  // namespace
}  // namespace bathyslam_app
