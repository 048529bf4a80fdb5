#include "coarse/landmarks.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace slam {
namespace {

// Height of each cell above the local ground, and its label: +1 / -1 object cell (at least
// min_height above / below), 0 ground or empty.
struct ObjectCells {
  std::vector<signed char> label;
  std::vector<double> resid;  // [m]
};

ObjectCells object_cells(const HeightGrid& g, double window, double min_height) {
  const std::vector<double> ground = local_ground(g, window);
  const std::size_t N = g.h.size();
  ObjectCells o{std::vector<signed char>(N, 0), std::vector<double>(N, 0.0)};
  for (std::size_t k = 0; k < N; ++k) {
    if (g.h[k] != g.h[k] || ground[k] != ground[k]) continue;
    o.resid[k] = g.h[k] - ground[k];
    if (std::abs(o.resid[k]) >= min_height) o.label[k] = o.resid[k] > 0 ? 1 : -1;
  }
  return o;
}

// Dilation (any) or erosion (all) of `in` by a (2 rc + 1)^2 square.
std::vector<char> morph(const HeightGrid& g, const std::vector<char>& in, bool dilate, int rc) {
  std::vector<char> o(g.h.size(), 0);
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
}

// Coverage: valid cells closed by 2 cells (dilate, then erode), so sparse sampling inside
// the swath does not count as an edge; a region touching uncovered cells is truncated.
std::vector<char> coverage(const HeightGrid& g) {
  const int rc = 2;
  std::vector<char> covered(g.h.size(), 0);
  for (std::size_t k = 0; k < g.h.size(); ++k) covered[k] = g.h[k] == g.h[k];
  return morph(g, morph(g, covered, true, rc), false, rc);
}

// The 4-connected region of `start`'s sign, marked in `seen`: its sign, peak and truncation
// in `lm`, its cell centres' sum and sum of outer products; returns its cell count.
int grow_region(const HeightGrid& g, const ObjectCells& cells, const std::vector<char>& covered,
                std::size_t start, std::vector<char>& seen, Landmark& lm, Eigen::Vector2d& sum,
                Eigen::Matrix2d& sq) {
  const int sign = cells.label[start];
  lm.sign = sign;
  int n = 0;
  std::vector<int> stack(1, static_cast<int>(start));
  seen[start] = 1;
  while (!stack.empty()) {
    const int k = stack.back();
    stack.pop_back();
    const int ix = k % g.nx, iy = k / g.nx;
    const Eigen::Vector2d c = g.centre(ix, iy);
    sum += c;
    sq += c * c.transpose();
    lm.peak = std::max(lm.peak, std::abs(cells.resid[k]));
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
      if (cells.label[j] == sign && !seen[j]) seen[j] = 1, stack.push_back(j);
    }
  }
  return n;
}

// Centroid, elongation and major axis of a region from its n cells' sums.
void set_shape(Landmark& lm, const Eigen::Vector2d& sum, const Eigen::Matrix2d& sq, int n) {
  lm.centroid = sum / n;
  const Eigen::Matrix2d cov = sq / n - lm.centroid * lm.centroid.transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
  const double lo = std::max(es.eigenvalues()[0], 1e-6), hi = std::max(es.eigenvalues()[1], lo);
  lm.elongation = std::sqrt(hi / lo);
  lm.axis_yaw = std::atan2(es.eigenvectors()(1, 1), es.eigenvectors()(0, 1));
}

}  // namespace

std::vector<Landmark> segment_landmarks(const HeightGrid& g, double window, double min_height,
                                        double min_area) {
  std::vector<Landmark> out;
  if (g.nx == 0) return out;
  const ObjectCells cells = object_cells(g, window, min_height);
  const std::vector<char> covered = coverage(g);
  const std::size_t N = g.h.size();
  std::vector<char> seen(N, 0);
  for (std::size_t start = 0; start < N; ++start) {
    if (cells.label[start] == 0 || seen[start]) continue;
    Landmark lm;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Matrix2d sq = Eigen::Matrix2d::Zero();
    const int n = grow_region(g, cells, covered, start, seen, lm, sum, sq);
    lm.area = n * g.cell * g.cell;
    if (lm.area < min_area) continue;
    set_shape(lm, sum, sq, n);
    out.push_back(lm);
  }
  return out;
}

}  // namespace slam
