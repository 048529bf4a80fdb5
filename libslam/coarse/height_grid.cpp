#include "coarse/height_grid.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

namespace slam {

int HeightGrid::count_valid() const {
  int n = 0;
  for (double v : h) n += v == v;
  return n;
}

HeightGrid make_height_grid(const std::vector<Eigen::Vector3d>& points, double cell) {
  HeightGrid g;
  g.cell = cell;
  if (!(cell > 0)) return g;
  double xmin = std::numeric_limits<double>::infinity(), ymin = xmin, xmax = -xmin, ymax = -xmin;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
  }
  if (!(xmax >= xmin)) return g;
  const double nxd = std::floor((xmax - xmin) / cell) + 1,
               nyd = std::floor((ymax - ymin) / cell) + 1;
  if (nxd * nyd > 4e7) return g;  // absurd extent (bad input): no grid
  g.x0 = xmin, g.y0 = ymin;
  g.nx = static_cast<int>(nxd), g.ny = static_cast<int>(nyd);
  std::vector<double> sum(static_cast<std::size_t>(g.nx) * g.ny, 0.0);
  std::vector<int> n(sum.size(), 0);
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const int ix = std::min(g.nx - 1, static_cast<int>((p.x() - xmin) / cell));
    const int iy = std::min(g.ny - 1, static_cast<int>((p.y() - ymin) / cell));
    sum[iy * g.nx + ix] += p.z();
    ++n[iy * g.nx + ix];
  }
  g.h.assign(sum.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t k = 0; k < sum.size(); ++k)
    if (n[k] > 0) g.h[k] = sum[k] / n[k];
  return g;
}

double remove_plane(HeightGrid& g) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  int n = 0;
  // Centred coordinates keep the normal equations well conditioned.
  const double cx = g.x0 + 0.5 * g.nx * g.cell, cy = g.y0 + 0.5 * g.ny * g.cell;
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      if (!g.valid(ix, iy)) continue;
      const Eigen::Vector2d c = g.centre(ix, iy);
      const Eigen::Vector3d r(1.0, c.x() - cx, c.y() - cy);
      A += r * r.transpose();
      b += r * g.at(ix, iy);
      ++n;
    }
  if (n < 3) return 0;
  const Eigen::Vector3d abc = A.ldlt().solve(b);
  if (!abc.allFinite()) return 0;
  double ss = 0;
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      if (!g.valid(ix, iy)) continue;
      const Eigen::Vector2d c = g.centre(ix, iy);
      double& v = g.h[iy * g.nx + ix];
      v -= abc[0] + abc[1] * (c.x() - cx) + abc[2] * (c.y() - cy);
      ss += v * v;
    }
  return std::sqrt(ss / n);
}

std::vector<double> local_ground(const HeightGrid& g, double window) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> out(g.h.size(), nan);
  if (g.nx == 0) return out;
  // Medians on a block lattice (block = window / 4), each over +-window/2 around the block centre.
  const int bs = std::max(1, static_cast<int>(std::lround(window / 4 / g.cell)));
  const int half = std::max(1, static_cast<int>(std::lround(window / 2 / g.cell)));
  const int bx = (g.nx + bs - 1) / bs + 1, by = (g.ny + bs - 1) / bs + 1;
  std::vector<double> med(static_cast<std::size_t>(bx) * by, nan);
  std::vector<double> buf;
  for (int jy = 0; jy < by; ++jy)
    for (int jx = 0; jx < bx; ++jx) {
      const int cx = jx * bs, cy = jy * bs;  // block lattice point at cell (cx, cy)
      buf.clear();
      for (int iy = std::max(0, cy - half); iy <= std::min(g.ny - 1, cy + half); ++iy)
        for (int ix = std::max(0, cx - half); ix <= std::min(g.nx - 1, cx + half); ++ix)
          if (g.valid(ix, iy)) buf.push_back(g.at(ix, iy));
      if (buf.size() < 8) continue;
      auto mid = buf.begin() + buf.size() / 2;
      std::nth_element(buf.begin(), mid, buf.end());
      med[jy * bx + jx] = *mid;
    }
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix) {
      if (!g.valid(ix, iy)) continue;
      const double fx = static_cast<double>(ix) / bs, fy = static_cast<double>(iy) / bs;
      const int jx = std::min(bx - 2, static_cast<int>(fx)),
                jy = std::min(by - 2, static_cast<int>(fy));
      const double u = fx - jx, v = fy - jy;
      double s = 0, w = 0;
      const double wts[4] = {(1 - u) * (1 - v), u * (1 - v), (1 - u) * v, u * v};
      const int idx[4] = {jy * bx + jx, jy * bx + jx + 1, (jy + 1) * bx + jx,
                          (jy + 1) * bx + jx + 1};
      for (int k = 0; k < 4; ++k)
        if (med[idx[k]] == med[idx[k]] && wts[k] > 0) s += wts[k] * med[idx[k]], w += wts[k];
      if (w > 0) out[iy * g.nx + ix] = s / w;
    }
  return out;
}

std::vector<Eigen::Vector3d> grid_points(const HeightGrid& g) {
  std::vector<Eigen::Vector3d> pts;
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix)
      if (g.valid(ix, iy)) {
        const Eigen::Vector2d c = g.centre(ix, iy);
        pts.emplace_back(c.x(), c.y(), g.at(ix, iy));
      }
  return pts;
}

double median_height_offset(const HeightGrid& t, const HeightGrid& s, const Eigen::Isometry3d& D) {
  Eigen::Isometry3d H = D;
  H.translation().z() = 0;
  std::vector<double> dz;
  for (const auto& p : grid_points(s)) {
    const Eigen::Vector3d q = H * p;
    const int ix = static_cast<int>(std::floor((q.x() - t.x0) / t.cell));
    const int iy = static_cast<int>(std::floor((q.y() - t.y0) / t.cell));
    if (t.valid(ix, iy)) dz.push_back(t.at(ix, iy) - q.z());
  }
  if (dz.empty()) return 0;
  std::nth_element(dz.begin(), dz.begin() + dz.size() / 2, dz.end());
  return dz[dz.size() / 2];
}

}  // namespace slam
