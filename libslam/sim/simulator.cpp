#include "sim/simulator.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <memory>
#include <random>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/survey_csv.hpp"
#include "sim/random_scene.hpp"
#include "sim/usbl_fixes.hpp"

namespace slam {
namespace {

// Lawn-mower lines along x, alternating direction, then cross lines along y.
std::vector<SurveyLine> lawn_mower(int n, double x0, double x1, double y0, double spacing,
                                   const std::vector<double>& cross_x, double cy0, double cy1) {
  std::vector<SurveyLine> lines;
  for (int i = 0; i < n; ++i) {
    const double y = y0 + i * spacing;
    lines.push_back(i % 2 == 0 ? SurveyLine{x0, y, x1, y} : SurveyLine{x1, y, x0, y});
  }
  for (std::size_t k = 0; k < cross_x.size(); ++k)
    lines.push_back(k % 2 == 0 ? SurveyLine{cross_x[k], cy1, cross_x[k], cy0}
                               : SurveyLine{cross_x[k], cy0, cross_x[k], cy1});
  return lines;
}

// A ship's gyrocompass drifts less than an AUV's compass but has a speed error
// (~cos heading, 0.4 deg at 8 kn); its log is noisier.
DeadReckoningConfig ship_dead_reckoning() {
  DeadReckoningConfig dr;
  dr.heading_bias_walk = 0.005;
  dr.deviation_cos = 0.4;
  dr.deviation_sin = 0.0;
  dr.velocity_noise = 0.05;
  return dr;
}

// --drift and --bias applied to a scene's dead-reckoning errors.
void scale_dead_reckoning(DeadReckoningConfig& dr, const SimulationConfig& c) {
  if (!(c.drift_factor >= 0) || !(c.bias_factor >= 0))
    throw InputError("drift and bias factors must be >= 0");
  dr.heading_bias *= c.drift_factor * c.bias_factor;
  dr.heading_bias_walk *= c.drift_factor;
  dr.speed_scale_error *= c.drift_factor;
  dr.velocity_noise *= c.drift_factor;
  dr.deviation_cos *= c.drift_factor * c.bias_factor;
  dr.deviation_sin *= c.drift_factor * c.bias_factor;
  dr.velocity_random_walk *= c.drift_factor;
}

// The scene's seabed, trajectory, sonar, ping rate and dead-reckoning errors: drawn from
// the seed (random, dem:FILE) or the fixed demonstration scenes.
void set_scene(const SimulationConfig& c, bool full, SimulatedSurvey& sim) {
  if (c.scene == "random" || is_dem_scene(c.scene)) {
    // Everything drawn from the seed; the scale only sets the soundings budget (the ping
    // rate is lowered to meet it, the rest of the draw is the same at both scales).
    SceneDraw d = draw_scene(c.scene, c.seed);
    const double f = limit_soundings(d, full ? 2.5e6 : 0.6e6);
    sim.terrain = std::move(d.terrain);
    sim.trajectory = d.trajectory;
    sim.mbes = d.mbes;
    sim.dead_reckoning = d.dead_reckoning;
    sim.ping_rate = d.ping_rate;
    sim.drawn = std::move(d.facts);
    if (f < 1) sim.drawn.emplace_back("ping_rate_used_hz", std::to_string(sim.ping_rate));
  } else if (c.scene == "pockmarks") {
    sim.terrain = Terrain::scene(c.scene, c.seed);
    // AUV at 40 m depth, 20-28 m altitude: ~17 submaps, 30+ overlapping pairs.
    sim.trajectory.lines = lawn_mower(7, 0, 480, 0, 45, {120, 360}, -30, 300);
    sim.trajectory.speed = 1.5;
    sim.trajectory.vehicle_depth = 40;
    sim.ping_rate = full ? 2.5 : 1.0;
    sim.mbes.beams = full ? 256 : 96;
  } else if (c.scene == "pipeline") {
    sim.terrain = Terrain::scene(c.scene, c.seed);
    // Ship over ~30 m of water along a pipeline: ~7 long submaps, ~12+ pairs.
    sim.trajectory.lines = lawn_mower(5, 0, 800, 0, 40, {230, 380}, -60, 220);
    sim.trajectory.speed = 4.0;
    sim.trajectory.vehicle_depth = 0;
    sim.trajectory.turn_rate = 3;
    sim.ping_rate = full ? 4.0 : 3.0;
    sim.mbes.beams = full ? 256 : 128;
    sim.dead_reckoning = ship_dead_reckoning();
  } else {
    throw InputError("unknown scene '" + c.scene +
                     "' (expected pockmarks, pipeline, random or dem:FILE)");
  }
}

// Pings on survey lines only (the sonar is off in transits), at ping_rate; a ping with no
// beam is dropped.
void simulate_pings(const TrueTrajectory& truth, std::uint64_t seed, SimulatedSurvey& sim) {
  Survey& s = sim.survey;
  std::mt19937_64 rng(seed * 31337 + 11);
  const double dt = 1.0 / sim.ping_rate;
  double next = truth.nav.front().time;
  long id = 0;
  for (std::size_t i = 0; i + 1 < truth.nav.size(); ++i) {
    if (truth.line_of[i] < 0 || truth.line_of[i + 1] != truth.line_of[i]) continue;
    while (next < truth.nav[i].time) next += dt;
    while (next < truth.nav[i + 1].time) {
      const NavSample pose = interpolate_nav(truth.nav, next);
      std::vector<char> spikes;
      Ping p = simulate_ping(sim.terrain, pose, sim.mbes, id++, rng, &spikes);
      if (!p.beams.empty()) {
        s.pings.push_back(std::move(p));
        sim.spike_truth.push_back(std::move(spikes));
      }
      next += dt;
    }
  }
}

}  // namespace

SimulatedSurvey simulate(const SimulationConfig& c) {
  if (c.scale != "small" && c.scale != "full")
    throw InputError("unknown scale '" + c.scale + "' (expected small or full)");
  SimulatedSurvey sim;
  set_scene(c, c.scale == "full", sim);
  if (c.noise == "noisy") {
    sim.mbes.spike_fraction = 0.03;
    sim.mbes.clutter_fraction = 0.02;
  } else if (c.noise != "default") {
    throw InputError("unknown noise '" + c.noise + "' (expected default or noisy)");
  }
  scale_dead_reckoning(sim.dead_reckoning, c);

  const TrueTrajectory truth = make_trajectory(sim.trajectory);
  Survey& s = sim.survey;
  s.name = c.scene + "-" + c.scale + "-seed" + std::to_string(c.seed);
  s.nav_truth = truth.nav;
  s.nav = dead_reckon(truth.nav, sim.dead_reckoning, c.seed);
  if (c.fixes == "usbl") {
    UsblConfig u;
    const UsblFixes f = simulate_usbl_fixes(truth.nav, u, c.seed);
    s.fixes = f.fixes;
    sim.fix_outliers = f.outliers;
  } else if (c.fixes != "none") {
    throw InputError("unknown fixes '" + c.fixes + "' (expected none or usbl)");
  }
  simulate_pings(truth, c.seed, sim);
  return sim;
}

void write_simulation(const SimulatedSurvey& sim, const SimulationConfig& c,
                      const std::filesystem::path& dir) {
  write_survey_dir(sim.survey, dir);
  AtomicFile y(dir / "sim.yaml");
  y.stream() << "# bathyslam simulate: enough to rebuild the true seabed\n"
             << "scene: " << c.scene << "\nscale: " << c.scale << "\nseed: " << c.seed
             << "\ndrift_factor: " << c.drift_factor << "\nbias_factor: " << c.bias_factor << "\n";
  if (c.noise != "default") y.stream() << "noise: " << c.noise << "\n";
  if (c.fixes != "none")
    y.stream() << "fixes: " << c.fixes << "\nfix_outliers: " << sim.fix_outliers << "\n";
  if (!sim.drawn.empty()) {
    y.stream() << "# what the scene drew (docs/simulator.md); the seabed is rebuilt from scene + "
                  "seed\ndrawn:\n";
    for (const auto& [key, value] : sim.drawn) y.stream() << "  " << key << ": " << value << "\n";
  }
  y.commit();
  AtomicFile sp(dir / "spikes.csv");
  sp.stream() << "ping,beam\n";
  for (std::size_t i = 0; i < sim.survey.pings.size(); ++i)
    for (std::size_t j = 0; j < sim.spike_truth[i].size(); ++j)
      if (sim.spike_truth[i][j])
        sp.stream() << sim.survey.pings[i].id << "," << sim.survey.pings[i].beams[j].beam << "\n";
  sp.commit();
}

bool read_simulation_config(const std::filesystem::path& dir, SimulationConfig& c) {
  const auto file = dir / "sim.yaml";
  if (!std::filesystem::exists(file)) return false;
  try {
    const YAML::Node n = YAML::LoadFile(file.string());
    c.scene = n["scene"].as<std::string>();
    c.scale = n["scale"].as<std::string>();
    c.seed = n["seed"].as<std::uint64_t>();
    if (n["drift_factor"]) c.drift_factor = n["drift_factor"].as<double>();
    if (n["bias_factor"]) c.bias_factor = n["bias_factor"].as<double>();
    if (n["noise"]) c.noise = n["noise"].as<std::string>();
    if (n["fixes"]) c.fixes = n["fixes"].as<std::string>();
  } catch (const YAML::Exception& e) {
    throw InputError::at_line(file.string(), e.mark.line + 1, e.msg);
  }
  return true;
}

std::function<double(double, double)> simulated_seabed(const std::filesystem::path& dir) {
  SimulationConfig c;
  if (!std::filesystem::is_directory(dir) || !read_simulation_config(dir, c)) return nullptr;
  auto terrain = std::make_shared<Terrain>(Terrain::scene(c.scene, c.seed));
  return [terrain](double x, double y) { return terrain->height(x, y); };
}

bool simulated_dead_reckoning(const std::filesystem::path& dir, DeadReckoningConfig& dr) {
  SimulationConfig c;
  if (!std::filesystem::is_directory(dir) || !read_simulation_config(dir, c)) return false;
  if (c.scene == "random" || is_dem_scene(c.scene))
    dr = draw_scene(c.scene, c.seed).dead_reckoning;
  else if (c.scene == "pipeline")
    dr = ship_dead_reckoning();
  else
    dr = DeadReckoningConfig{};
  scale_dead_reckoning(dr, c);
  return true;
}

}  // namespace slam
