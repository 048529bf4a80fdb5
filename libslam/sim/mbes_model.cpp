#include "sim/mbes_model.hpp"

#include <cmath>

#include "core/pose.hpp"

namespace slam {
namespace {

// Range along the ray from (px, py, pz) in horizontal direction (dx, dy), angle th from
// nadir, to the terrain. Newton on g(r) = pz - r cos th - h(p + r sin th d), with a
// bracketing bisection fallback. Returns < 0 if no hit within max_range.
double cast_ray(const Terrain& t, double px, double py, double pz, double dx, double dy, double th,
                double max_range) {
  const double c = std::cos(th), s = std::sin(th);
  auto g = [&](double r) { return pz - r * c - t.height(px + r * s * dx, py + r * s * dy); };
  double r = std::max(1.0, (pz - t.height(px, py)) / c);
  for (int it = 0; it < 12; ++it) {
    const double e = 1e-3;
    const double gr = g(r), dg = (g(r + e) - g(r - e)) / (2 * e);
    if (std::abs(gr) < 1e-5) return r <= max_range ? r : -1;
    if (dg >= -1e-6) break;
    const double step = gr / dg;
    r -= std::clamp(step, -5.0, 5.0);
    if (r <= 0) break;
  }
  // Fallback: march from the vehicle until g changes sign, then bisect.
  double a = 0, ga = g(0);
  for (double b = 0.5; b <= max_range; b += 0.5) {
    const double gb = g(b);
    if ((ga > 0) != (gb > 0)) {
      for (int k = 0; k < 40; ++k) {
        const double m = 0.5 * (a + b);
        ((g(m) > 0) == (ga > 0) ? a : b) = m;
      }
      return 0.5 * (a + b);
    }
    a = b, ga = gb;
  }
  return -1;
}

}  // namespace

Ping simulate_ping(const Terrain& terrain, const NavSample& truth, const MbesConfig& c, long id,
                   std::mt19937_64& rng, std::vector<char>* spike_truth) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Ping ping;
  ping.id = id;
  ping.time = truth.time;
  const double h = deg2rad(truth.heading_deg);
  const double sx = std::cos(h), sy = -std::sin(h);  // starboard unit vector (east, north)
  const double pz = -truth.depth;
  if (spike_truth) spike_truth->clear();
  for (int i = 0; i < c.beams; ++i) {
    const double th_deg =
        -c.swath_half_angle + 2 * c.swath_half_angle * (i + 0.5) / static_cast<double>(c.beams);
    const double th = deg2rad(th_deg);
    const double r = cast_ray(terrain, truth.x, truth.y, pz, sx, sy, th, c.max_range);
    if (r < 0) continue;
    const double sigma_r = c.range_noise + c.range_noise_rel * r;
    double rm = r + sigma_r * N(rng);
    const double thm = th + deg2rad(c.angle_noise) * N(rng);
    Beam b;
    b.beam = i;
    bool spike = U(rng) < c.spike_fraction;
    if (spike) {
      const double mag = 2 + 10 * U(rng);
      rm += U(rng) < 0.5 ? -mag : mag;
      b.flag = U(rng) < c.spike_flagged ? 2 : 0;
    }
    // Drawn only when enabled: the default simulation stays bit-identical.
    const bool clutter = c.clutter_fraction > 0 && !spike && U(rng) < c.clutter_fraction;
    if (clutter) rm *= 0.15 + 0.7 * U(rng);
    b.across = static_cast<float>(rm * std::sin(thm));
    b.depth = static_cast<float>(rm * std::cos(thm));
    b.along = static_cast<float>(0.01 * N(rng));
    ping.beams.push_back(b);
    if (spike_truth) spike_truth->push_back(spike ? 1 : clutter ? 2 : 0);
  }
  return ping;
}

}  // namespace slam
