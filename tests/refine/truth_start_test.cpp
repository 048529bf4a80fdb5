// The refinement started at the simulated truth: the minimum of its residuals should be at
// the truth, so the solution must stay within the noise of it. A development survey runs
// through the submap graph (refinement off) for its submaps and accepted pairs; the
// refinement then starts from the true navigation and the distance it moves is measured.
//
// TruthStart.Ablation (disabled; run with --gtest_also_run_disabled_tests) prints that
// distance for variants of the residuals and the error model on several development
// surveys (random seeds >= 100, pockmarks/pipeline 11-12), for docs/results.md.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <sstream>

#include "config/config_yaml.hpp"
#include "eval/trajectory_error.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/survey_defaults.hpp"
#include "refine/trajectory_refinement.hpp"
#include "sim/dead_reckoning.hpp"
#include "sim/mbes_model.hpp"
#include "sim/simulator.hpp"

namespace slam {
namespace {

struct DevSurvey {
  SimulatedSurvey sim;
  PipelineConfig cfg;
  PipelineResult graph;  ///< refinement off
  std::vector<std::pair<int, int>> overlaps;
};

// `noise_free`: the pings simulated again at their times with a noise-free sonar.
// `dr_exact`: the dead reckoning made again with only its systematic errors (scale, initial
// compass bias, deviation, velocity-bias walk if any): no white velocity, heading or depth
// noise and no heading-bias walk, so the truth with the true error states zeroes every DR
// factor but the velocity-bias walk.
DevSurvey dev_survey(const std::string& scene, std::uint64_t seed, bool noise_free = false,
                     bool dr_exact = false) {
  DevSurvey d;
  SimulationConfig sc;
  sc.scene = scene;
  sc.seed = seed;
  d.sim = simulate(sc);
  if (std::getenv("TRUTH_START_SMOOTH")) {  // no relief shorter than a few metres
    d.sim.terrain.ripples.clear();
    d.sim.terrain.boulders.clear();
    d.sim.terrain.index();
  }
  if (dr_exact) {
    DeadReckoningConfig& c = d.sim.dead_reckoning;
    c.velocity_noise = c.heading_noise = c.depth_noise = c.heading_bias_walk = 0;
    if (std::getenv("TRUTH_START_DR_NO_VRW")) c.velocity_random_walk = 0;
    if (std::getenv("TRUTH_START_DR_NO_DEVIATION")) c.deviation_cos = c.deviation_sin = 0;
    d.sim.survey.nav = dead_reckon(*d.sim.survey.nav_truth, c, seed);
  }
  if (noise_free) {
    MbesConfig m = d.sim.mbes;
    m.range_noise = m.range_noise_rel = m.angle_noise = 0;
    m.spike_fraction = m.clutter_fraction = 0;
    std::mt19937_64 rng(1);
    for (Ping& p : d.sim.survey.pings)
      p = simulate_ping(d.sim.terrain, interpolate_nav(*d.sim.survey.nav_truth, p.time), m, p.id,
                        rng);
  }
  d.cfg = load_pipeline_config("", as_overrides(derive_settings(measure_survey(d.sim.survey))));
  d.cfg.refinement.enabled = false;
  d.graph = run_pipeline(d.sim.survey, d.cfg, nullptr);
  for (const PairReport& p : d.graph.pairs)
    if (p.accepted) d.overlaps.emplace_back(p.pair.target, p.pair.source);
  return d;
}

struct Drift {
  double rms = 0;                ///< [m] unaligned horizontal RMS of refined - truth
  double aligned = 0;            ///< [m] nav ATE after alignment
  double scale_error = 0;        ///< [-] estimated DVL scale error minus the simulated one
  double surface_rms_truth = 0;  ///< [m] point-to-plane RMS at the truth (first correspondences)
};

Drift drift_from_truth(const DevSurvey& d, const RefinementConfig& rc) {
  const std::vector<NavSample>& truth = *d.sim.survey.nav_truth;
  const RefinementResult r = refine_trajectory(d.sim.survey, d.graph.submaps, d.overlaps, truth, {},
                                               rc, d.cfg.point_noise, 2);
  Drift out;
  double s = 0;
  for (std::size_t i = 0; i < truth.size(); ++i)
    s += std::pow(r.nav[i].x - truth[i].x, 2) + std::pow(r.nav[i].y - truth[i].y, 2);
  out.rms = std::sqrt(s / static_cast<double>(truth.size()));
  out.aligned = nav_trajectory_error(r.nav, truth).ate_rms;
  out.scale_error = r.estimate.dvl_scale_error - d.sim.dead_reckoning.speed_scale_error;
  out.surface_rms_truth = r.surface_rms_before;
  return out;
}

// The default configuration started at the truth should stay within a few centimetres of
// it. Not met yet (docs/results.md, issue 13: 0.27 m aligned on random-103), so disabled:
// it is the target of the open work, run it with --gtest_also_run_disabled_tests.
TEST(TruthStart, DISABLED_RefinementStaysAtTheTruth) {
  const DevSurvey d = dev_survey("random", 103);
  ASSERT_GE(d.overlaps.size(), 5u);
  const Drift dr = drift_from_truth(d, d.cfg.refinement);
  EXPECT_LT(dr.rms, 0.06) << "aligned " << dr.aligned << " m";
  EXPECT_LT(std::abs(dr.scale_error), 0.0005);
}

TEST(TruthStart, DISABLED_Ablation) {
  using Variant = std::pair<const char*, std::function<void(RefinementConfig&)>>;
  const auto on_triangle = [](std::function<void(RefinementConfig&)> f) {
    return [f](RefinementConfig& c) {
      c.surface_model = RefineSurface::kTriangle;
      f(c);
    };
  };
  const std::vector<Variant> variants = {
      {"default", [](RefinementConfig&) {}},
      {"dr-factors-weak(x100)", [](RefinementConfig& c) { c.velocity_noise *= 100; }},
      {"scale-prior-tight", [](RefinementConfig& c) { c.scale_prior = 1e-7; }},
      {"vrw-x5", [](RefinementConfig& c) { c.velocity_random_walk *= 5; }},
      {"vrw-tight", [](RefinementConfig& c) { c.velocity_random_walk = 1e-8; }},
      {"loss-L2", [](RefinementConfig& c) { c.loss_scale = 1e6; }},
      {"loss-huber", [](RefinementConfig& c) { c.loss = RefineLoss::kHuber; }},
      {"normals-10", [](RefinementConfig& c) { c.normal_neighbors = 10; }},
      {"normals-60", [](RefinementConfig& c) { c.normal_neighbors = 60; }},
      {"gate-0.25",
       [](RefinementConfig& c) { c.max_correspondence = c.min_correspondence = 0.25; }},
      {"gate-1.5", [](RefinementConfig& c) { c.max_correspondence = c.min_correspondence = 1.5; }},
      {"weights-uniform", [](RefinementConfig& c) { c.surface_sigma = 1.0; }},
      {"points-x4", [](RefinementConfig& c) { c.points_per_pair *= 4; }},
      {"triangle", [](RefinementConfig& c) { c.surface_model = RefineSurface::kTriangle; }},
      {"tri-knots-5s", on_triangle([](RefinementConfig& c) { c.knot_spacing = 5; })},
      {"tri-knots-20s", on_triangle([](RefinementConfig& c) { c.knot_spacing = 20; })},
      {"tri-loss-L2", on_triangle([](RefinementConfig& c) { c.loss_scale = 1e6; })},
      {"tri-dr-weak(x100)", on_triangle([](RefinementConfig& c) { c.velocity_noise *= 100; })},
      {"tri-vrw-x5", on_triangle([](RefinementConfig& c) { c.velocity_random_walk *= 5; })},
      {"tri-vrw-tight", on_triangle([](RefinementConfig& c) { c.velocity_random_walk = 1e-8; })},
  };
  const char* pick = std::getenv("TRUTH_START_VARIANTS");  // names, space separated
  std::vector<Variant> chosen;
  for (const Variant& v : variants)
    if (!pick || std::string(" ").append(pick).append(" ").find(std::string(" ") + v.first + " ") !=
                     std::string::npos)
      chosen.push_back(v);
  const char* only = std::getenv("TRUTH_START_SURVEYS");  // e.g. "random:103 pockmarks:11"
  std::vector<std::pair<std::string, int>> surveys = {
      {"random", 103}, {"random", 101}, {"random", 104}, {"pockmarks", 11}, {"pipeline", 11}};
  if (only) {
    surveys.clear();
    std::istringstream in(only);
    for (std::string t; in >> t;)
      surveys.emplace_back(t.substr(0, t.find(':')), std::stoi(t.substr(t.find(':') + 1)));
  }
  const bool noise_free = std::getenv("TRUTH_START_NOISE_FREE") != nullptr;
  const bool dr_exact = std::getenv("TRUTH_START_DR_EXACT") != nullptr;
  for (const auto& [scene, seed] : surveys) {
    const DevSurvey d = dev_survey(scene, seed, noise_free, dr_exact);
    std::printf("%s-%d: %zu pairs, truth scale error %.4f %%\n", scene.c_str(), seed,
                d.overlaps.size(), 100 * d.sim.dead_reckoning.speed_scale_error);
    for (const auto& [name, apply] : chosen) {
      RefinementConfig rc = d.cfg.refinement;
      apply(rc);
      const Drift dr = drift_from_truth(d, rc);
      std::printf("  %-24s drift %.3f m  aligned %.3f m  scale err %+.4f %%  rms at truth %.4f m\n",
                  name, dr.rms, dr.aligned, 100 * dr.scale_error, dr.surface_rms_truth);
      std::fflush(stdout);
    }
  }
}

}  // namespace
}  // namespace slam
