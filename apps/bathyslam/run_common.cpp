#include "run_common.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>

#include "config/config_yaml.hpp"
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

}  // namespace

std::string shell_quoted(const std::string& s) {
  if (!s.empty() && s.find_first_of(" \t'\"\\$`;&|<>()*?") == std::string::npos) return s;
  std::string q = "'";
  for (const char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

slam::PipelineConfig check_config(const std::string& config, const std::vector<std::string>& set) {
  if (!config.empty()) return slam::load_pipeline_config(config, set);
  return slam::load_pipeline_config("", set);  // --set errors before the (slow) read
}

ResolvedConfig resolve_config(const std::string& config, const std::vector<std::string>& set,
                              const slam::PipelineConfig& checked, const slam::Survey& survey,
                              bool quiet) {
  ResolvedConfig r{checked, {}};
  if (!config.empty()) return r;
  const slam::SurveyGeometry g = slam::measure_survey(survey);
  const std::vector<slam::DerivedSetting> derived = slam::derive_settings(g);
  std::vector<std::string> overrides = slam::as_overrides(derived);
  overrides.insert(overrides.end(), set.begin(), set.end());
  r.config = slam::load_pipeline_config("", overrides);
  r.comment = slam::as_comment(g, derived);
  if (!quiet) std::cerr << r.comment;
  return r;
}

slam::Survey load_and_describe(const std::string& path) {
  slam::Survey survey = slam::load_survey(path);
  std::cerr << "survey " << survey.name << ": " << survey.pings.size() << " pings, "
            << survey.sounding_count() << " valid soundings, " << survey.nav.size()
            << " nav samples" << (survey.nav_truth ? " (with ground truth)" : "") << "\n";
  return survey;
}

slam::Log pipeline_log(bool quiet) {
  return [quiet](const std::string& s) {
    if (!quiet) slam::progress_message(s);
  };
}

int export_run(slam::OutputDir& out, const std::string& survey_path, const slam::Survey& survey,
               const slam::PipelineConfig& cfg, const std::string& config_comment,
               slam::PipelineResult& r, const slam::RunInfo& info) {
  r.dead_reckoning_truth = dead_reckoning_truth(survey_path, survey);
  const std::vector<std::string> output_warnings =
      slam::write_run_outputs(out.staging(), survey, cfg, r, config_comment);
  const slam::ReportSummary report = slam::write_run_report(out.staging(), survey, cfg, r, info);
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
            << "outputs in " << out.dir().string() << ": nav_corrected.csv submaps.csv pairs.csv"
            << (cfg.output.write_map ? " map.ply" : "") << " dem.tif metrics.json config.yaml"
            << (r.uncertainty.computed
                    ? std::string(cfg.uncertainty.write_soundings ? " soundings.csv" : "") +
                          " dem_uncertainty.tif" +
                          (cfg.uncertainty.write_bag && survey.geo.valid ? " dem.bag" : "")
                    : std::string())
            << "\n"
            << "QC report: " << (out.dir() / report.file.filename()).string()
            << " (open it in a web browser; drawn in " << report.seconds << " s)\n";
  return 0;
}

}  // namespace bathyslam_app
