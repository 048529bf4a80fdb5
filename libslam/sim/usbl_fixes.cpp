#include "sim/usbl_fixes.hpp"

#include <cmath>
#include <random>

#include "core/pose.hpp"

namespace slam {

UsblFixes simulate_usbl_fixes(const std::vector<NavSample>& truth, const UsblConfig& c,
                              std::uint64_t seed) {
  UsblFixes out;
  if (truth.size() < 2) return out;
  std::mt19937_64 rng(seed * 7919 + 17);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double t0 = truth.front().time, t1 = truth.back().time;
  std::vector<std::pair<double, double>> gaps;
  for (int g = 0; g < c.gaps; ++g) {
    const double start = t0 + U(rng) * (t1 - t0);
    gaps.emplace_back(start, start + c.gap_min + U(rng) * (c.gap_max - c.gap_min));
  }
  // The ship's offset from the vehicle: a slow random walk about ship_offset.
  double ox = c.ship_offset, oy = 0;
  for (double t = t0; t <= t1; t += c.interval) {
    ox += 2.0 * N(rng) - 0.05 * (ox - c.ship_offset);
    oy += 2.0 * N(rng) - 0.05 * oy;
    bool in_gap = false;
    for (const auto& [a, b] : gaps) in_gap |= t >= a && t <= b;
    const double e = N(rng), n = N(rng), draw = U(rng), dir = 2 * kPi * U(rng), size = U(rng);
    if (in_gap) continue;
    const NavSample s = interpolate_nav(truth, t);
    const double slant = std::sqrt(ox * ox + oy * oy + s.depth * s.depth);
    PositionFix f;
    f.time = t;
    f.sigma_h = std::max(c.min_sigma, c.range_sigma_rel * slant);
    f.x = s.x + f.sigma_h * e;
    f.y = s.y + f.sigma_h * n;
    if (draw < c.outlier_fraction) {
      const double r = c.outlier_min + size * (c.outlier_max - c.outlier_min);
      f.x += r * std::cos(dir);
      f.y += r * std::sin(dir);
      ++out.outliers;
    }
    out.fixes.push_back(f);
  }
  return out;
}

}  // namespace slam
