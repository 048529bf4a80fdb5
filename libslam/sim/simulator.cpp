#include "sim/simulator.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <ostream>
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

// A long survey: `n` lines of `length` along x, `spacing` apart, flown in blocks of 8
// (alternating direction), each block followed by cross lines every 480 m across it.
std::vector<SurveyLine> long_survey_lines(int n, double length, double spacing) {
  constexpr int kBlock = 8;
  constexpr double kCrossSpacing = 480, kCrossMargin = 30;  // [m]
  std::vector<SurveyLine> lines;
  for (int b0 = 0; b0 < n; b0 += kBlock) {
    const int b1 = std::min(n, b0 + kBlock);
    std::vector<double> cross;
    for (double x = 0.25 * kCrossSpacing; x < length; x += kCrossSpacing) cross.push_back(x);
    const double y0 = b0 * spacing, y1 = (b1 - 1) * spacing;
    const std::vector<SurveyLine> block =
        lawn_mower(b1 - b0, 0, length, y0, spacing, cross, y0 - kCrossMargin, y1 + kCrossMargin);
    lines.insert(lines.end(), block.begin(), block.end());
  }
  return lines;
}

// Line spacing of the long-survey pattern per scene (as the scene's own pattern).
double long_survey_spacing(const std::string& scene) { return scene == "pipeline" ? 40 : 45; }

// The scene's seabed features spread over a long survey's area at the scene's own density
// (the slopes scaled to keep the scene's depth range). The draws continue the scene's
// generator after its roughness, so the seabed is reproducible from scene + seed + extent.
Terrain long_survey_terrain(const SimulationConfig& c) {
  std::mt19937_64 rng(c.seed * 7919 + 17);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Terrain t;
  for (int i = 0; i < 6; ++i) {  // as Terrain::scene
    const double wl = 15 + 65 * U(rng), dir = 2 * M_PI * U(rng);
    t.ripples.push_back({2 * M_PI / wl * std::cos(dir), 2 * M_PI / wl * std::sin(dir),
                         2 * M_PI * U(rng), 0.05 + 0.1 * U(rng)});
  }
  const double spacing = long_survey_spacing(c.scene);
  const double x0 = -60, x1 = c.line_length + 60;
  const double y0 = -60, y1 = (c.lines - 1) * spacing + 60;
  const double w = x1 - x0, h = y1 - y0;
  if (c.scene == "pockmarks") {
    t.base_height = -62;
    t.slope_x = -0.012 * std::min(1.0, 560 / w);
    t.slope_y = 0.006 * std::min(1.0, 400 / h);
    // 70 pockmarks on 560 m x 400 m in the scene; placed on a grid of 40 m buckets so the
    // clash test stays local.
    const auto n = static_cast<std::size_t>(std::lround(70 * w * h / (560.0 * 400.0)));
    constexpr double kCell = 40;
    const int nx = static_cast<int>(w / kCell) + 1, ny = static_cast<int>(h / kCell) + 1;
    std::vector<std::vector<int>> grid(static_cast<std::size_t>(nx) * ny);
    for (std::size_t tries = 0; t.pockmarks.size() < n && tries < 50 * n; ++tries) {
      Pockmark p{x0 + w * U(rng), y0 + h * U(rng), 2.5 + 12.5 * U(rng), 0};
      p.depth = std::clamp(0.5 + 2.5 * (p.radius - 2.5) / 12.5 * (0.6 + 0.4 * U(rng)), 0.5, 3.0);
      const int ix = std::min(nx - 1, static_cast<int>((p.x - x0) / kCell));
      const int iy = std::min(ny - 1, static_cast<int>((p.y - y0) / kCell));
      bool clash = false;
      for (int jx = std::max(0, ix - 1); jx <= std::min(nx - 1, ix + 1) && !clash; ++jx)
        for (int jy = std::max(0, iy - 1); jy <= std::min(ny - 1, iy + 1) && !clash; ++jy)
          for (int q : grid[static_cast<std::size_t>(jy) * nx + jx]) {
            const Pockmark& o = t.pockmarks[static_cast<std::size_t>(q)];
            if (std::hypot(p.x - o.x, p.y - o.y) < p.radius + o.radius + 2) clash = true;
          }
      if (clash) continue;
      grid[static_cast<std::size_t>(iy) * nx + ix].push_back(static_cast<int>(t.pockmarks.size()));
      t.pockmarks.push_back(p);
    }
  } else {  // pipeline: a ~10 m hill per 400 m x 400 m, a pipeline every 200 m across the lines
    t.base_height = -30;
    t.slope_x = 0.001 * std::min(1.0, 1000 / w);
    for (double hx = x0; hx < x1; hx += 400)
      for (double hy = y0; hy < y1; hy += 400)
        t.hills.push_back({hx + 400 * U(rng), hy + 400 * U(rng), 45, 9 + 2 * U(rng)});
    for (double py = y0 + 100; py < y1; py += 200)
      t.pipelines.push_back({x0, py + 10 * U(rng), x1, py + 10 + 10 * U(rng), 0.25});
  }
  t.index();
  return t;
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
    sim.terrain = simulated_terrain(c);
    // AUV at 40 m depth, 20-28 m altitude: ~17 submaps, 30+ overlapping pairs.
    sim.trajectory.lines = lawn_mower(7, 0, 480, 0, 45, {120, 360}, -30, 300);
    sim.trajectory.speed = 1.5;
    sim.trajectory.vehicle_depth = 40;
    sim.ping_rate = full ? 2.5 : 1.0;
    sim.mbes.beams = full ? 256 : 96;
  } else if (c.scene == "pipeline") {
    sim.terrain = simulated_terrain(c);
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
  if (c.lines > 0)
    sim.trajectory.lines = long_survey_lines(c.lines, c.line_length, long_survey_spacing(c.scene));
}

void check_long_survey(const SimulationConfig& c) {
  if (c.lines < 0) throw InputError("--lines must be >= 0");
  if (c.lines == 0 && c.line_length != 0) throw InputError("--line-length needs --lines");
  if (c.lines == 0) return;
  if (c.scene != "pockmarks" && c.scene != "pipeline")
    throw InputError("--lines: long surveys are made for the pockmarks and pipeline scenes, not '" +
                     c.scene + "'");
  if (!(c.line_length >= 50 && c.line_length <= 1e6))
    throw InputError("--line-length must be between 50 and 1e6 m (with --lines)");
}

// Pings on survey lines only (the sonar is off in transits), at ping_rate; a ping with no
// beam is dropped.
using PingSink = std::function<void(Ping&&, std::vector<char>&&)>;
void simulate_pings(const TrueTrajectory& truth, std::uint64_t seed, const SimulatedSurvey& sim,
                    const PingSink& sink) {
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
      if (!p.beams.empty()) sink(std::move(p), std::move(spikes));
      next += dt;
    }
  }
}

// Everything of a simulation but the pings: scene, trajectory, navigation, fixes.
SimulatedSurvey prepare(const SimulationConfig& c, TrueTrajectory& truth) {
  if (c.scale != "small" && c.scale != "full")
    throw InputError("unknown scale '" + c.scale + "' (expected small or full)");
  check_long_survey(c);
  SimulatedSurvey sim;
  set_scene(c, c.scale == "full", sim);
  if (c.noise == "noisy") {
    sim.mbes.spike_fraction = 0.03;
    sim.mbes.clutter_fraction = 0.02;
  } else if (c.noise != "default") {
    throw InputError("unknown noise '" + c.noise + "' (expected default or noisy)");
  }
  scale_dead_reckoning(sim.dead_reckoning, c);

  truth = make_trajectory(sim.trajectory);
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
  return sim;
}

void write_sim_yaml(const SimulatedSurvey& sim, const SimulationConfig& c,
                    const std::filesystem::path& dir) {
  AtomicFile y(dir / "sim.yaml");
  y.stream() << "# bathyslam simulate: enough to rebuild the true seabed\n"
             << "scene: " << c.scene << "\nscale: " << c.scale << "\nseed: " << c.seed
             << "\ndrift_factor: " << c.drift_factor << "\nbias_factor: " << c.bias_factor << "\n";
  if (c.noise != "default") y.stream() << "noise: " << c.noise << "\n";
  if (c.fixes != "none")
    y.stream() << "fixes: " << c.fixes << "\nfix_outliers: " << sim.fix_outliers << "\n";
  if (c.lines > 0) y.stream() << "lines: " << c.lines << "\nline_length: " << c.line_length << "\n";
  if (!sim.drawn.empty()) {
    y.stream() << "# what the scene drew (docs/simulator.md); the seabed is rebuilt from scene + "
                  "seed\ndrawn:\n";
    for (const auto& [key, value] : sim.drawn) y.stream() << "  " << key << ": " << value << "\n";
  }
  y.commit();
}

// The spike labels of one ping as spikes.csv rows.
void append_spikes(std::ostream& os, const Ping& p, const std::vector<char>& spikes) {
  for (std::size_t j = 0; j < spikes.size(); ++j)
    if (spikes[j]) os << p.id << "," << p.beams[j].beam << "\n";
}

}  // namespace

Terrain simulated_terrain(const SimulationConfig& c) {
  if (c.lines > 0 && (c.scene == "pockmarks" || c.scene == "pipeline"))
    return long_survey_terrain(c);
  return Terrain::scene(c.scene, c.seed);
}

SimulatedSurvey simulate(const SimulationConfig& c) {
  TrueTrajectory truth;
  SimulatedSurvey sim = prepare(c, truth);
  simulate_pings(truth, c.seed, sim, [&sim](Ping&& p, std::vector<char>&& spikes) {
    sim.survey.pings.push_back(std::move(p));
    sim.spike_truth.push_back(std::move(spikes));
  });
  return sim;
}

void write_simulation(const SimulatedSurvey& sim, const SimulationConfig& c,
                      const std::filesystem::path& dir) {
  write_survey_dir(sim.survey, dir);
  write_sim_yaml(sim, c, dir);
  AtomicFile sp(dir / "spikes.csv");
  sp.stream() << "ping,beam\n";
  for (std::size_t i = 0; i < sim.survey.pings.size(); ++i)
    append_spikes(sp.stream(), sim.survey.pings[i], sim.spike_truth[i]);
  sp.commit();
}

SimulationSummary simulate_to_dir(const SimulationConfig& c, const std::filesystem::path& dir,
                                  PingsFormat format) {
  TrueTrajectory truth;
  const SimulatedSurvey sim = prepare(c, truth);
  write_survey_nav(sim.survey, dir);
  write_sim_yaml(sim, c, dir);
  SimulationSummary summary;
  summary.nav_samples = sim.survey.nav.size();
  summary.drawn = sim.drawn;
  for (std::size_t i = 0; i < sim.survey.nav.size(); ++i)
    summary.max_drift = std::max(
        summary.max_drift,
        std::hypot(sim.survey.nav[i].x - truth.nav[i].x, sim.survey.nav[i].y - truth.nav[i].y));
  PingFileWriter pings(dir, format);
  AtomicFile sp(dir / "spikes.csv");
  sp.stream() << "ping,beam\n";
  simulate_pings(truth, c.seed, sim, [&](Ping&& p, std::vector<char>&& spikes) {
    pings.add(p);
    append_spikes(sp.stream(), p, spikes);
    ++summary.pings;
    summary.soundings += p.beams.size();
  });
  pings.commit();
  sp.commit();
  return summary;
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
    if (n["lines"]) c.lines = n["lines"].as<int>();
    if (n["line_length"]) c.line_length = n["line_length"].as<double>();
  } catch (const YAML::Exception& e) {
    throw InputError::at_line(file.string(), e.mark.line + 1, e.msg);
  }
  return true;
}

std::function<double(double, double)> simulated_seabed(const std::filesystem::path& dir) {
  SimulationConfig c;
  if (!std::filesystem::is_directory(dir) || !read_simulation_config(dir, c)) return nullptr;
  auto terrain = std::make_shared<Terrain>(simulated_terrain(c));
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
