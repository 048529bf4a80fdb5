#include "coarse/landmarks.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace slam {

std::vector<Landmark> segment_landmarks(const HeightGrid& g, double window, double min_height,
                                        double min_area) {
  std::vector<Landmark> out;
  if (g.nx == 0) return out;
  const std::vector<double> ground = local_ground(g, window);
  const std::size_t N = g.h.size();
  std::vector<signed char> label(N, 0);  // +1 / -1 object cell, 0 ground or empty
  std::vector<double> resid(N, 0.0);
  for (std::size_t k = 0; k < N; ++k) {
    if (g.h[k] != g.h[k] || ground[k] != ground[k]) continue;
    resid[k] = g.h[k] - ground[k];
    if (std::abs(resid[k]) >= min_height) label[k] = resid[k] > 0 ? 1 : -1;
  }
  // Coverage: valid cells closed by 2 cells (dilate, then erode), so sparse sampling
  // inside the swath does not count as an edge; a region touching uncovered cells is truncated.
  const int rc = 2;
  auto morph = [&](const std::vector<char>& in, bool dilate) {
    std::vector<char> o(N, 0);
    for (int iy = 0; iy < g.ny; ++iy)
      for (int ix = 0; ix < g.nx; ++ix) {
        bool any = false, all = true;
        for (int dy = -rc; dy <= rc; ++dy)
          for (int dx = -rc; dx <= rc; ++dx) {
            const int x = ix + dx, y = iy + dy;
            const bool v = x >= 0 && y >= 0 && x < g.nx && y < g.ny && in[y * g.nx + x];
            any |= v, all &= v;
          }
        o[iy * g.nx + ix] = dilate ? any : all;
      }
    return o;
  };
  std::vector<char> covered(N, 0);
  for (std::size_t k = 0; k < N; ++k) covered[k] = g.h[k] == g.h[k];
  covered = morph(morph(covered, true), false);
  std::vector<char> seen(N, 0);
  std::vector<int> stack;
  for (std::size_t start = 0; start < N; ++start) {
    if (label[start] == 0 || seen[start]) continue;
    const int sign = label[start];
    Landmark lm;
    lm.sign = sign;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Matrix2d sq = Eigen::Matrix2d::Zero();
    int n = 0;
    stack.assign(1, static_cast<int>(start));
    seen[start] = 1;
    while (!stack.empty()) {
      const int k = stack.back();
      stack.pop_back();
      const int ix = k % g.nx, iy = k / g.nx;
      const Eigen::Vector2d c = g.centre(ix, iy);
      sum += c;
      sq += c * c.transpose();
      lm.peak = std::max(lm.peak, std::abs(resid[k]));
      ++n;
      const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (const auto& d : nb) {
        const int x = ix + d[0], y = iy + d[1];
        if (x < 0 || y < 0 || x >= g.nx || y >= g.ny) {
          lm.truncated = true;
          continue;
        }
        const int j = y * g.nx + x;
        if (!covered[j]) {
          lm.truncated = true;
          continue;
        }
        if (label[j] == sign && !seen[j]) seen[j] = 1, stack.push_back(j);
      }
    }
    lm.area = n * g.cell * g.cell;
    if (lm.area < min_area) continue;
    lm.centroid = sum / n;
    const Eigen::Matrix2d cov = sq / n - lm.centroid * lm.centroid.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
    const double lo = std::max(es.eigenvalues()[0], 1e-6), hi = std::max(es.eigenvalues()[1], lo);
    lm.elongation = std::sqrt(hi / lo);
    lm.axis_yaw = std::atan2(es.eigenvectors()(1, 1), es.eigenvectors()(0, 1));
    out.push_back(lm);
  }
  return out;
}

}  // namespace slam
