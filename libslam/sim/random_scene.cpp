#include "sim/random_scene.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "core/error.hpp"
#include "sim/dem_grid.hpp"

namespace slam {
namespace {

// Draws with a record: every value drawn is also written to `facts`.
class Drawer {
 public:
  Drawer(std::uint64_t seed, std::vector<std::pair<std::string, std::string>>& facts)
      : rng_(seed * 6364136223846793005ULL + 1442695040888963407ULL), facts_(facts) {}
  double uniform(double a, double b) { return a + (b - a) * U_(rng_); }
  bool chance(double p) { return U_(rng_) < p; }
  int integer(int a, int b) {
    return a + static_cast<int>(std::floor((b - a + 1) * U_(rng_) * 0.999999));
  }
  double sign() { return U_(rng_) < 0.5 ? -1.0 : 1.0; }
  template <class T>
  T record(const std::string& key, T value) {
    std::ostringstream s;
    s.precision(6);
    s << value;
    facts_.emplace_back(key, s.str());
    return value;
  }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> U_{0.0, 1.0};
  std::vector<std::pair<std::string, std::string>>& facts_;
};

// Survey area: a rectangle of n lines of length L, spacing s, rotated by `dir` [rad,
// counter-clockwise from east] about (0, 0), with cross lines at fractions of L.
struct Pattern {
  double L = 400, spacing = 50, dir = 0;
  int lines = 5;
  std::vector<double> cross_at;  // [-] fractions of L
  double width() const { return spacing * (lines - 1); }
  Eigen::Vector2d world(double u, double v) const {  // u along lines, v across, centred
    return {std::cos(dir) * u - std::sin(dir) * v, std::sin(dir) * u + std::cos(dir) * v};
  }
};

std::vector<SurveyLine> pattern_lines(const Pattern& p) {
  std::vector<SurveyLine> lines;
  auto add = [&](double u0, double v0, double u1, double v1) {
    const Eigen::Vector2d a = p.world(u0, v0), b = p.world(u1, v1);
    lines.push_back({a.x(), a.y(), b.x(), b.y()});
  };
  for (int i = 0; i < p.lines; ++i) {
    const double v = -0.5 * p.width() + i * p.spacing;
    if (i % 2 == 0)
      add(-0.5 * p.L, v, 0.5 * p.L, v);
    else
      add(0.5 * p.L, v, -0.5 * p.L, v);
  }
  const double v0 = -0.5 * p.width() - 0.3 * p.spacing, v1 = 0.5 * p.width() + 0.3 * p.spacing;
  for (std::size_t k = 0; k < p.cross_at.size(); ++k) {
    const double u = (p.cross_at[k] - 0.5) * p.L;
    if (k % 2 == 0)
      add(u, v1, u, v0);
    else
      add(u, v0, u, v1);
  }
  return lines;
}

double wavelength_k(double wl) { return 2 * M_PI / wl; }

void add_bedform(Terrain& t, double wl, double height, double dir, double asym, double phase) {
  t.ripples.push_back({wavelength_k(wl) * std::cos(dir), wavelength_k(wl) * std::sin(dir), phase,
                       0.5 * height, asym});
}

// The stages of draw_scene below draw in this order; every draw stays in its place, since
// one moved draw changes every later value and so every simulated survey of a seed.

// Platform and water depth (a DEM sets the depth); returns the altitude [m].
double draw_platform(Drawer& D, SceneDraw& d, const DemGrid* grid) {
  d.platform = D.record("platform", std::string(D.chance(0.5) ? "auv" : "ship"));
  const bool auv = d.platform == "auv";
  d.water_depth = grid ? -grid->mean_height : auv ? D.uniform(40, 200) : D.uniform(12, 80);
  D.record("water_depth_m", d.water_depth);
  double altitude = d.water_depth;
  if (auv) {
    altitude = D.record("altitude_m", std::min(D.uniform(15, 45), 0.7 * d.water_depth));
    d.trajectory.vehicle_depth = d.water_depth - altitude;
    d.trajectory.speed = D.record("speed_m_s", D.uniform(1.0, 2.2));
    d.trajectory.turn_rate = 6;
  } else {
    d.trajectory.vehicle_depth = 0;
    d.trajectory.speed = D.record("speed_m_s", D.uniform(2.0, 5.0));
    d.trajectory.turn_rate = 3;
  }
  D.record("vehicle_depth_m", d.trajectory.vehicle_depth);
  return altitude;
}

// Sonar, ping rate and the nominal swath width at `altitude` [m].
void draw_sonar(Drawer& D, SceneDraw& d, double altitude) {
  const bool auv = d.platform == "auv";
  static const int kBeams[] = {64, 128, 256, 400, 512};
  MbesConfig& m = d.mbes;
  m.beams = D.record("beams", kBeams[D.integer(0, 4)]);
  m.swath_half_angle = D.record("swath_half_angle_deg", D.uniform(45, 70));
  m.range_noise = D.record("range_noise_m", D.uniform(0.01, 0.05));
  m.range_noise_rel = D.record("range_noise_rel", D.uniform(0.0005, 0.002));
  m.angle_noise = D.record("angle_noise_deg", D.uniform(0.02, 0.1));
  m.spike_fraction = D.record("spike_fraction", D.uniform(0.001, 0.01));
  m.clutter_fraction = D.record("clutter_fraction", D.chance(0.3) ? D.uniform(0.001, 0.01) : 0.0);
  const double max_slant = altitude / std::cos(m.swath_half_angle * M_PI / 180);
  m.max_range = std::max(m.max_range, 1.5 * max_slant);
  // Ping rate: drawn, but no faster than two-way travel time over the outer beam allows.
  const double travel_limit = 1500.0 / (2 * max_slant);
  d.ping_rate = D.record("ping_rate_hz",
                         std::min(D.uniform(auv ? 1.0 : 2.0, auv ? 5.0 : 10.0), travel_limit));
  d.swath_width =
      D.record("swath_width_m", 2 * altitude * std::tan(m.swath_half_angle * M_PI / 180));
}

// Survey pattern: parallel lines overlapping by a drawn fraction, plus cross lines; scaled
// down to fit a DEM's valid area.
Pattern draw_pattern(Drawer& D, const SceneDraw& d, const DemGrid* grid) {
  Pattern p;
  p.lines = D.record("lines", D.integer(4, 7));
  p.L = D.record("line_length_m", D.uniform(250, 600));
  p.spacing = D.record("line_spacing_m", d.swath_width * (1 - D.uniform(0.15, 0.5)));
  p.dir = D.record("line_direction_deg", D.uniform(0, 180)) * M_PI / 180;
  const int n_cross = D.record("cross_lines", D.chance(0.8) ? D.integer(1, 2) : 0);
  for (int k = 0; k < n_cross; ++k)
    p.cross_at.push_back(n_cross == 1 ? D.uniform(0.3, 0.7) : D.uniform(0.15, 0.4) + 0.45 * k);
  if (grid) {  // fit the pattern into the grid's valid area
    const double span_x = grid->valid_x1 - grid->valid_x0, span_y = grid->valid_y1 - grid->valid_y0;
    const double fit = std::min(span_x, span_y) * 0.8;
    const double scale = std::min(1.0, fit / std::max(p.L, p.width() + d.swath_width));
    if (scale < 1) p.L *= scale, p.spacing *= scale, D.record("pattern_scaled_to_grid", scale);
  }
  return p;
}

// Where the seabed's features are drawn: the pattern, its half diagonal (swath included),
// and the feature margin beyond the lines (one swath width).
struct SeabedArea {
  const Pattern& p;
  double half_extent;  // [m]
  double margin;       // [m]
  // A uniformly drawn point of the pattern's rectangle grown by `grow` [m].
  Eigen::Vector2d somewhere(Drawer& D, double grow) const {
    return p.world(D.uniform(-0.5, 0.5) * (p.L + grow), D.uniform(-0.5, 0.5) * (p.width() + grow));
  }
};

// Slope, kept gentle enough that the vehicle stays clear of the seabed.
void draw_slope(Drawer& D, Terrain& t, double altitude, double half_extent) {
  const double max_slope = std::min(0.04, 0.35 * altitude / half_extent);
  const double slope =
      D.record("slope", D.chance(0.5) ? D.uniform(0.005, max_slope) : D.uniform(0, 0.005));
  const double sdir = D.uniform(0, 2 * M_PI);
  t.slope_x = slope * std::cos(sdir), t.slope_y = slope * std::sin(sdir);
}

// Sand waves with megaripples on them (crests roughly alike).
void draw_sand_waves(Drawer& D, Terrain& t, bool mixed) {
  const double crest = D.record("sand_wave_direction_deg", D.uniform(0, 180)) * M_PI / 180;
  const double wl = D.record("sand_wave_length_m", D.uniform(20, 60));
  const double h = D.record("sand_wave_height_m", D.uniform(0.4, mixed ? 0.8 : 1.5));
  add_bedform(t, wl, h, crest, D.uniform(0.3, 0.8), D.uniform(0, 2 * M_PI));
  const double mwl = D.record("megaripple_length_m", D.uniform(5, 15));
  const double mh = D.record("megaripple_height_m", D.uniform(0.1, 0.4));
  add_bedform(t, mwl, mh, crest + D.uniform(-0.5, 0.5), D.uniform(0, 0.5), D.uniform(0, 2 * M_PI));
}

// Rough seabed: short bedforms and outcrops.
void draw_rough(Drawer& D, Terrain& t, const SeabedArea& area) {
  for (int i = 0; i < 10; ++i)
    add_bedform(t, D.uniform(3, 20), D.uniform(0.1, 0.5), D.uniform(0, 2 * M_PI), 0,
                D.uniform(0, 2 * M_PI));
  const int outcrops = D.record("outcrops", D.integer(10, 30));
  for (int i = 0; i < outcrops; ++i) {
    const Eigen::Vector2d c = area.somewhere(D, area.margin);
    t.hills.push_back({c.x(), c.y(), D.uniform(4, 15), D.uniform(1, 4)});
  }
}

// Pockmarks that do not touch one another (a clashing draw is dropped).
void draw_pockmarks(Drawer& D, Terrain& t, const SeabedArea& area, bool mixed) {
  const int n = D.record("pockmarks", mixed ? D.integer(5, 20) : D.integer(20, 60));
  for (int tries = 0; static_cast<int>(t.pockmarks.size()) < n && tries < 20 * n; ++tries) {
    const Eigen::Vector2d c = area.somewhere(D, area.margin);
    Pockmark pm{c.x(), c.y(), D.uniform(2.5, 15), 0};
    pm.depth = std::clamp(0.5 + 2.5 * (pm.radius - 2.5) / 12.5 * D.uniform(0.6, 1.0), 0.5, 3.0);
    bool clash = false;
    for (const Pockmark& q : t.pockmarks)
      clash |= std::hypot(pm.x - q.x, pm.y - q.y) < pm.radius + q.radius + 2;
    if (!clash) t.pockmarks.push_back(pm);
  }
}

// A pipeline across the whole area, roughly along the lines (as surveyed), and a few hills.
void draw_pipeline(Drawer& D, Terrain& t, const SeabedArea& area) {
  const double a = area.p.dir + D.uniform(-0.6, 0.6);
  const Eigen::Vector2d c = area.somewhere(D, 0);
  const double r = D.record("pipeline_radius_m", D.uniform(0.15, 0.5));
  const double len = 2 * area.half_extent + 2 * area.margin;
  t.pipelines.push_back({c.x() - 0.5 * len * std::cos(a), c.y() - 0.5 * len * std::sin(a),
                         c.x() + 0.5 * len * std::cos(a), c.y() + 0.5 * len * std::sin(a), r});
  for (int i = D.integer(0, 2); i > 0; --i) {
    const Eigen::Vector2d h = area.somewhere(D, 0);
    t.hills.push_back({h.x(), h.y(), D.uniform(20, 50), D.uniform(2, 10)});
  }
}

// Boulders (always on a mixed seabed, else by chance) and by chance a trench across the area.
void draw_boulders_and_trench(Drawer& D, Terrain& t, const SeabedArea& area, bool mixed) {
  if (D.chance(mixed ? 1.0 : 0.4)) {
    const int n = D.record("boulders", D.integer(50, 300));
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d c = area.somewhere(D, area.margin);
      t.boulders.push_back({c.x(), c.y(), D.uniform(0.4, 2.0), D.uniform(0.3, 1.5)});
    }
  }
  if (D.chance(0.3)) {
    const double a = D.uniform(0, M_PI);
    const Eigen::Vector2d c = area.somewhere(D, 0);
    const double len = 2 * area.half_extent + 2 * area.margin;
    const double depth = D.record("trench_depth_m", D.uniform(1, 4));
    const double hw = D.record("trench_half_width_m", D.uniform(3, 10));
    t.trenches.push_back({c.x() - 0.5 * len * std::cos(a), c.y() - 0.5 * len * std::sin(a),
                          c.x() + 0.5 * len * std::cos(a), c.y() + 0.5 * len * std::sin(a), hw,
                          depth});
  }
}

// Seabed: its class (a DEM is its own), background roughness, the class's features.
void draw_seabed(Drawer& D, SceneDraw& d, const SeabedArea& area, double altitude,
                 const std::shared_ptr<const DemGrid>& grid) {
  Terrain& t = d.terrain;
  t.base_height = grid ? 0.0 : -d.water_depth;
  t.dem = grid;
  if (!grid) draw_slope(D, t, altitude, area.half_extent);
  static const char* kSeabeds[] = {"mud", "sand-waves", "rough", "pockmarks", "pipeline", "mixed"};
  d.seabed = grid ? std::string("dem") : std::string(kSeabeds[D.integer(0, 5)]);
  D.record("seabed", d.seabed);
  // Background roughness on every seabed (a DEM has none below its cell size).
  const double rough_amp = d.seabed == "mud" ? 0.03 : 0.08;
  for (int i = 0; i < 5; ++i)
    add_bedform(t, D.uniform(8, 60), 2 * rough_amp * D.uniform(0.3, 1.0), D.uniform(0, 2 * M_PI), 0,
                D.uniform(0, 2 * M_PI));
  const bool mixed = d.seabed == "mixed";
  if (d.seabed == "sand-waves" || mixed) draw_sand_waves(D, t, mixed);
  if (d.seabed == "rough") draw_rough(D, t, area);
  if (d.seabed == "pockmarks" || mixed) draw_pockmarks(D, t, area, mixed);
  if (d.seabed == "pipeline") draw_pipeline(D, t, area);
  draw_boulders_and_trench(D, t, area, mixed);
  t.index();
}

// Dead reckoning: DVL scale error and velocity random walk, compass bias with its random
// walk and heading-dependent deviation (smaller for a ship's gyrocompass), depth noise.
void draw_dead_reckoning(Drawer& D, SceneDraw& d) {
  const bool auv = d.platform == "auv";
  DeadReckoningConfig& r = d.dead_reckoning;
  r.speed_scale_error = D.record("dvl_scale_error", D.sign() * D.uniform(0.0005, 0.005));
  r.velocity_noise = D.record("velocity_noise_m_s", D.uniform(0.005, 0.05));
  r.velocity_random_walk =
      D.record("velocity_random_walk_m_s_sqrt_s", D.chance(0.6) ? D.uniform(0.00002, 0.0003) : 0.0);
  r.heading_bias = D.record("heading_bias_deg", D.sign() * D.uniform(0, 0.5));
  r.heading_bias_walk = D.record("heading_bias_walk_deg_sqrt_s", D.uniform(0.001, 0.01));
  const double dev = auv ? 0.4 : 0.2;
  r.deviation_cos = D.record("deviation_cos_deg", D.uniform(-dev, dev));
  r.deviation_sin = D.record("deviation_sin_deg", D.uniform(-dev, dev));
  r.heading_noise = D.record("heading_noise_deg", D.uniform(0.005, 0.03));
  r.depth_noise = D.record("depth_noise_m", auv ? D.uniform(0.01, 0.05) : 0.0);
}

}  // namespace

bool is_dem_scene(const std::string& scene) { return scene.rfind("dem:", 0) == 0; }

SceneDraw draw_scene(const std::string& scene, std::uint64_t seed) {
  const bool dem = is_dem_scene(scene);
  if (!dem && scene != "random") throw InputError("draw_scene: unknown scene '" + scene + "'");
  SceneDraw d;
  Drawer D(seed, d.facts);
  std::shared_ptr<const DemGrid> grid;
  if (dem) grid = DemGrid::read(scene.substr(4));

  const double altitude = draw_platform(D, d, grid.get());
  draw_sonar(D, d, altitude);
  const Pattern p = draw_pattern(D, d, grid.get());
  d.trajectory.lines = pattern_lines(p);
  const SeabedArea area{p, 0.5 * std::hypot(p.L, p.width() + d.swath_width), d.swath_width};
  draw_seabed(D, d, area, altitude, grid);
  draw_dead_reckoning(D, d);
  return d;
}

double limit_soundings(SceneDraw& d, double max_soundings) {
  double line_length = 0;
  for (const SurveyLine& l : d.trajectory.lines)
    line_length += std::hypot(l.x1 - l.x0, l.y1 - l.y0);
  const double expected = line_length / d.trajectory.speed * d.ping_rate * d.mbes.beams;
  if (expected <= max_soundings) return 1.0;
  const double f = max_soundings / expected;
  d.ping_rate *= f;
  return f;
}

}  // namespace slam
