#include "sim/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "core/error.hpp"
#include "sim/dem_grid.hpp"
#include "sim/random_scene.hpp"

namespace slam {

template <class Disc>
void Terrain::DiscIndex::build(const std::vector<Disc>& discs) {
  buckets.clear();
  nx = ny = 0;
  if (discs.empty()) return;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300, rmax = 0;
  for (const Disc& p : discs) {
    xmin = std::min(xmin, p.x), xmax = std::max(xmax, p.x);
    ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
    rmax = std::max(rmax, p.radius);
  }
  cell = std::max(20.0, 2 * rmax);
  x0 = xmin - rmax, y0 = ymin - rmax;
  nx = static_cast<int>((xmax + rmax - x0) / cell) + 1;
  ny = static_cast<int>((ymax + rmax - y0) / cell) + 1;
  buckets.assign(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), {});
  for (int i = 0; i < static_cast<int>(discs.size()); ++i) {
    const Disc& p = discs[static_cast<std::size_t>(i)];
    const int ix0 = static_cast<int>((p.x - p.radius - x0) / cell);
    const int ix1 = static_cast<int>((p.x + p.radius - x0) / cell);
    const int iy0 = static_cast<int>((p.y - p.radius - y0) / cell);
    const int iy1 = static_cast<int>((p.y + p.radius - y0) / cell);
    for (int ix = std::max(0, ix0); ix <= std::min(nx - 1, ix1); ++ix)
      for (int iy = std::max(0, iy0); iy <= std::min(ny - 1, iy1); ++iy)
        buckets[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + ix].push_back(i);
  }
}

const std::vector<int>* Terrain::DiscIndex::at(double x, double y) const {
  if (nx == 0) return nullptr;
  const int ix = static_cast<int>(std::floor((x - x0) / cell));
  const int iy = static_cast<int>(std::floor((y - y0) / cell));
  if (ix < 0 || iy < 0 || ix >= nx || iy >= ny) return nullptr;
  return &buckets[static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + ix];
}

void Terrain::index() {
  pockmark_index_.build(pockmarks);
  boulder_index_.build(boulders);
}

double Terrain::height(double x, double y) const {
  double z = base_height + slope_x * x + slope_y * y;
  if (dem) z += dem->height(x, y);
  for (const Ripple& r : ripples) {
    const double phi = r.kx * x + r.ky * y + r.phase;
    z += r.asymmetry == 0 ? r.amplitude * std::sin(phi)
                          : r.amplitude * (std::sin(phi) + 0.5 * r.asymmetry * std::sin(2 * phi));
  }
  for (const Hill& h : hills) {
    const double d2 = (x - h.x) * (x - h.x) + (y - h.y) * (y - h.y);
    z += h.height * std::exp(-0.5 * d2 / (h.sigma * h.sigma));
  }
  if (const std::vector<int>* b = pockmark_index_.at(x, y)) {
    for (int i : *b) {
      const Pockmark& p = pockmarks[static_cast<std::size_t>(i)];
      const double r2 = ((x - p.x) * (x - p.x) + (y - p.y) * (y - p.y)) / (p.radius * p.radius);
      if (r2 < 1.0) z -= p.depth * (1 - r2) * (1 - r2);  // smooth bowl, flat rim
    }
  }
  for (const Pipeline& p : pipelines) {
    const double dx = p.x1 - p.x0, dy = p.y1 - p.y0;
    const double len2 = dx * dx + dy * dy;
    const double u = std::clamp(((x - p.x0) * dx + (y - p.y0) * dy) / len2, 0.0, 1.0);
    const double ex = x - (p.x0 + u * dx), ey = y - (p.y0 + u * dy);
    const double d2 = ex * ex + ey * ey;
    if (d2 < p.radius * p.radius) z += p.radius + std::sqrt(p.radius * p.radius - d2);
  }
  for (const Trench& t : trenches) {
    const double dx = t.x1 - t.x0, dy = t.y1 - t.y0;
    const double u =
        std::clamp(((x - t.x0) * dx + (y - t.y0) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
    const double ex = x - (t.x0 + u * dx), ey = y - (t.y0 + u * dy);
    z -= t.depth * std::exp(-0.5 * (ex * ex + ey * ey) / (t.half_width * t.half_width));
  }
  if (const std::vector<int>* b = boulder_index_.at(x, y)) {
    for (int i : *b) {
      const Boulder& p = boulders[static_cast<std::size_t>(i)];
      const double r2 = ((x - p.x) * (x - p.x) + (y - p.y) * (y - p.y)) / (p.radius * p.radius);
      if (r2 < 1.0) z += p.height * std::sqrt(1 - r2);
    }
  }
  return z;
}

Terrain Terrain::scene(const std::string& name, std::uint64_t seed) {
  if (name == "random" || is_dem_scene(name)) return draw_scene(name, seed).terrain;
  std::mt19937_64 rng(seed * 7919 + 17);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Terrain t;
  // Low-amplitude roughness common to both scenes (wavelengths 15-80 m).
  for (int i = 0; i < 6; ++i) {
    const double wl = 15 + 65 * U(rng), dir = 2 * M_PI * U(rng);
    t.ripples.push_back({2 * M_PI / wl * std::cos(dir), 2 * M_PI / wl * std::sin(dir),
                         2 * M_PI * U(rng), 0.05 + 0.1 * U(rng)});
  }
  if (name == "pockmarks") {
    // Gently sloping seabed, ~60-70 m deep, with dozens of 5-30 m wide, 0.5-3 m deep pockmarks.
    t.base_height = -62;
    t.slope_x = -0.012;
    t.slope_y = 0.006;
    const int n = 70;
    while (static_cast<int>(t.pockmarks.size()) < n) {
      Pockmark p{-40 + 560 * U(rng), -60 + 400 * U(rng), 2.5 + 12.5 * U(rng), 0};
      p.depth = std::clamp(0.5 + 2.5 * (p.radius - 2.5) / 12.5 * (0.6 + 0.4 * U(rng)), 0.5, 3.0);
      bool clash = false;
      for (const Pockmark& q : t.pockmarks)
        clash |= std::hypot(p.x - q.x, p.y - q.y) < p.radius + q.radius + 2;
      if (!clash) t.pockmarks.push_back(p);
    }
  } else if (name == "pipeline") {
    // Flat seabed ~30 m deep, a ~10 m hill and a 0.5 m diameter pipeline for hundreds of metres.
    t.base_height = -30;
    t.slope_x = 0.001;
    t.hills.push_back({250 + 100 * U(rng), 60 + 20 * U(rng), 45, 9 + 2 * U(rng)});
    t.pipelines.push_back({-100, 90 + 10 * U(rng), 900, 100 + 10 * U(rng), 0.25});
  } else {
    throw InputError("unknown scene '" + name +
                     "' (expected pockmarks, pipeline, random or dem:FILE)");
  }
  t.index();
  return t;
}

}  // namespace slam
