#include "overlap/uncertain_pairs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>

namespace slam {
namespace {

// Chamfer-free exact-enough distance field: for every cell of a padded bounding grid,
// the Euclidean distance [cells] to the nearest footprint cell, by a BFS over the
// 8-neighbourhood that carries the nearest source cell along.
struct DistanceField {
  std::int64_t ix0 = 0, iy0 = 0;
  int nx = 0, ny = 0;
  std::vector<float> d;
  float at(std::int64_t ix, std::int64_t iy) const {
    const std::int64_t x = ix - ix0, y = iy - iy0;
    if (x < 0 || y < 0 || x >= nx || y >= ny) return std::numeric_limits<float>::infinity();
    return d[y * nx + x];
  }
};

std::int64_t key_x(std::int64_t k) { return (k >> 32) - (1LL << 30); }
std::int64_t key_y(std::int64_t k) { return (k & 0xffffffffLL) - (1LL << 30); }

DistanceField distance_field(const Footprint& f, int pad) {
  DistanceField df;
  if (f.cells.empty()) return df;
  std::int64_t x0 = std::numeric_limits<std::int64_t>::max(), y0 = x0, x1 = -x0, y1 = -x0;
  for (std::int64_t k : f.cells) {
    x0 = std::min(x0, key_x(k)), x1 = std::max(x1, key_x(k));
    y0 = std::min(y0, key_y(k)), y1 = std::max(y1, key_y(k));
  }
  df.ix0 = x0 - pad, df.iy0 = y0 - pad;
  df.nx = static_cast<int>(x1 - x0 + 1 + 2 * pad), df.ny = static_cast<int>(y1 - y0 + 1 + 2 * pad);
  const std::size_t N = static_cast<std::size_t>(df.nx) * df.ny;
  df.d.assign(N, std::numeric_limits<float>::infinity());
  std::vector<int> nearest(N, -1);
  std::deque<int> q;
  for (std::int64_t k : f.cells) {
    const int i = static_cast<int>((key_y(k) - df.iy0) * df.nx + (key_x(k) - df.ix0));
    df.d[i] = 0, nearest[i] = i;
    q.push_back(i);
  }
  while (!q.empty()) {
    const int i = q.front();
    q.pop_front();
    const int x = i % df.nx, y = i / df.nx, s = nearest[i];
    const int sx = s % df.nx, sy = s / df.nx;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int u = x + dx, v = y + dy;
        if (u < 0 || v < 0 || u >= df.nx || v >= df.ny) continue;
        const int j = v * df.nx + u;
        const float dist = static_cast<float>(std::hypot(u - sx, v - sy));
        if (dist + 1e-4f < df.d[j] && dist <= pad + 1) {
          df.d[j] = dist, nearest[j] = s;
          q.push_back(j);
        }
      }
  }
  return df;
}

}  // namespace

std::vector<SubmapPair> find_candidate_pairs(const std::vector<Footprint>& fp,
                                             const std::vector<double>& chain_variance,
                                             const OverlapConfig& c) {
  std::vector<SubmapPair> pairs = find_overlapping_pairs(fp, c);
  if (c.uncertainty_sigmas <= 0 || fp.empty() || chain_variance.size() != fp.size()) return pairs;
  const double cell = c.cell_size;
  const int pad = static_cast<int>(std::ceil(c.max_dilation / cell));
  std::vector<DistanceField> fields;
  for (const Footprint& f : fp) fields.push_back(distance_field(f, pad));
  std::vector<SubmapPair> out;
  std::size_t k = 0;
  for (std::size_t i = 0; i < fp.size(); ++i)
    for (std::size_t j = i + 1; j < fp.size(); ++j) {
      const bool found = k < pairs.size() && pairs[k].target == static_cast<int>(i) &&
                         pairs[k].source == static_cast<int>(j);
      if (found) {
        out.push_back(pairs[k++]);
        continue;
      }
      const std::size_t smaller = std::min(fp[i].cells.size(), fp[j].cells.size());
      if (smaller == 0) continue;
      const double var = std::max(0.0, chain_variance[j] - chain_variance[i]);
      const double r = std::min(c.max_dilation, c.uncertainty_sigmas * std::sqrt(var));
      if (r < 0.5 * cell) continue;
      int n = 0;
      for (std::int64_t key : fp[i].cells) n += fields[j].at(key_x(key), key_y(key)) * cell <= r;
      const double ratio = static_cast<double>(n) / static_cast<double>(smaller);
      if (n >= c.min_shared_cells && ratio >= c.min_overlap) {
        SubmapPair p{static_cast<int>(i), static_cast<int>(j), 0, 0, j == i + 1, r};
        p.shared_cells = shared_cells(fp[i], fp[j]);
        p.overlap = static_cast<double>(p.shared_cells) / static_cast<double>(smaller);
        out.push_back(p);
      }
    }
  return out;
}

}  // namespace slam
