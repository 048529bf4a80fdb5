#include "sim/dead_reckoning.hpp"

#include <cmath>
#include <random>

#include "core/pose.hpp"

namespace slam {

std::vector<NavSample> dead_reckon(const std::vector<NavSample>& truth,
                                   const DeadReckoningConfig& c, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 104729 + 3);
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<NavSample> dr = truth;
  if (truth.empty()) return dr;
  double bias = c.heading_bias;
  double x = truth[0].x, y = truth[0].y;
  double bias_fwd = 0, bias_stbd = 0;  // [m/s] DVL velocity bias (vehicle frame)
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (i > 0) {
      const double dt = truth[i].time - truth[i - 1].time;
      bias += c.heading_bias_walk * std::sqrt(dt) * N(rng);
      const double vx = (truth[i].x - truth[i - 1].x) / dt, vy = (truth[i].y - truth[i - 1].y) / dt;
      const double h = deg2rad(truth[i].heading_deg);
      const double dev = c.deviation_cos * std::cos(h) + c.deviation_sin * std::sin(h);
      const double b =
          deg2rad(-(bias + dev));  // heading is clockwise; rotation is counter-clockwise
      const double s = 1 + c.speed_scale_error;
      double mx = s * (std::cos(b) * vx - std::sin(b) * vy) + c.velocity_noise * N(rng);
      double my = s * (std::sin(b) * vx + std::cos(b) * vy) + c.velocity_noise * N(rng);
      if (c.velocity_random_walk > 0) {  // drawn only when on: the default scenes stay identical
        bias_fwd += c.velocity_random_walk * std::sqrt(dt) * N(rng);
        bias_stbd += c.velocity_random_walk * std::sqrt(dt) * N(rng);
        // forward (sin h, cos h) and starboard (cos h, -sin h) in east, north
        mx += bias_fwd * std::sin(h) + bias_stbd * std::cos(h);
        my += bias_fwd * std::cos(h) - bias_stbd * std::sin(h);
      }
      x += mx * dt;
      y += my * dt;
    }
    dr[i].x = x;
    dr[i].y = y;
    dr[i].depth = truth[i].depth > 0 ? truth[i].depth + c.depth_noise * N(rng) : 0.0;
    const double ht = deg2rad(truth[i].heading_deg);
    const double dev = c.deviation_cos * std::cos(ht) + c.deviation_sin * std::sin(ht);
    double h = std::fmod(truth[i].heading_deg + bias + dev + c.heading_noise * N(rng), 360.0);
    dr[i].heading_deg = h < 0 ? h + 360 : h;
  }
  return dr;
}

}  // namespace slam
