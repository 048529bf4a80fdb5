#include "filters/grid_index.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

namespace slam {
namespace {

// The bounding box of the points in x, y.
void bounds(const std::vector<Eigen::Vector3d>& points, Eigen::Vector2d* lo, Eigen::Vector2d* hi) {
  *lo = *hi = points[0].head<2>();
  for (const Eigen::Vector3d& p : points)
    *lo = lo->cwiseMin(p.head<2>()), *hi = hi->cwiseMax(p.head<2>());
}

// (squared distance, index) lexicographically: the candidate order.
bool closer(double d2a, int a, double d2b, int b) { return d2a < d2b || (d2a == d2b && a < b); }

}  // namespace

GridIndex::GridIndex(const std::vector<Eigen::Vector3d>& points, double cell,
                     const std::vector<int>* sort_key)
    : points_(points), cell_(cell) {
  assert(cell > 0);
  assert(!sort_key || sort_key->size() == points.size());
  const std::size_t n = points.size();
  if (n == 0) return;
  Eigen::Vector2d lo, hi;
  bounds(points, &lo, &hi);
  origin_ = lo;
  const double max_columns = std::max(4.0 * n, 4096.0);
  const Eigen::Vector2d extent = hi - lo;
  while ((std::floor(extent.x() / cell_) + 1) * (std::floor(extent.y() / cell_) + 1) > max_columns)
    cell_ *= 1.5;
  nx_ = static_cast<int>(extent.x() / cell_) + 1;
  ny_ = static_cast<int>(extent.y() / cell_) + 1;
  // Counting sort into columns, over the points in (sort_key, index) order.
  std::vector<int> by_key(n);
  std::iota(by_key.begin(), by_key.end(), 0);
  if (sort_key)
    std::stable_sort(by_key.begin(), by_key.end(),
                     [&](int a, int b) { return (*sort_key)[a] < (*sort_key)[b]; });
  std::vector<int> column(n);
  start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2i c = column_of(points[i]);
    column[i] = c.y() * nx_ + c.x();
    ++start_[column[i] + 1];
  }
  std::partial_sum(start_.begin(), start_.end(), start_.begin());
  order_.resize(n);
  std::vector<std::size_t> next(start_.begin(), start_.end() - 1);
  for (int i : by_key) order_[next[column[i]]++] = i;
}

double GridIndex::cell_for_knn(const std::vector<Eigen::Vector3d>& points, int k) {
  if (points.empty()) return 1.0;
  constexpr double g = 2.0;  // [m] occupancy cells
  Eigen::Vector2d lo, hi;
  bounds(points, &lo, &hi);
  const double gx = std::max(g, (hi.x() - lo.x()) / 2048),
               gy = std::max(g, (hi.y() - lo.y()) / 2048);
  const int nx = static_cast<int>((hi.x() - lo.x()) / gx) + 1,
            ny = static_cast<int>((hi.y() - lo.y()) / gy) + 1;
  std::vector<char> occupied(static_cast<std::size_t>(nx) * ny, 0);
  std::size_t cells = 0;
  for (const Eigen::Vector3d& p : points) {
    char& o = occupied[static_cast<std::size_t>((p.y() - lo.y()) / gy) * nx +
                       static_cast<std::size_t>((p.x() - lo.x()) / gx)];
    cells += !o, o = 1;
  }
  const double density = points.size() / (cells * gx * gy);  // [points / m^2]
  return 0.5 * std::sqrt(k / (M_PI * density));
}

Eigen::Vector2i GridIndex::column_of(const Eigen::Vector3d& p) const {
  const Eigen::Vector2d c =
      ((p.head<2>() - origin_) / cell_).array().floor().cwiseMax(-1e9).cwiseMin(1e9);
  return c.cast<int>();
}

GridIndex::Span GridIndex::points_in(const Eigen::Vector2i& c) const {
  if (c.x() < 0 || c.y() < 0 || c.x() >= nx_ || c.y() >= ny_) return {};
  const std::size_t id = static_cast<std::size_t>(c.y()) * nx_ + c.x();
  return {order_.data() + start_[id], order_.data() + start_[id + 1]};
}

int GridIndex::knn(const Eigen::Vector3d& q, int k, double max_dist, int max_ring, int* idx,
                   double* d2) const {
  const double max_d2 = max_dist * max_dist;
  const Eigen::Vector2i c = column_of(q);
  int m = 0;  // candidates held in idx / d2, sorted by (d2, index)
  for (int L = 0; L <= max_ring; ++L) {
    for (int dy = -L; dy <= L; ++dy)
      for (int dx = -L; dx <= L; dx += (dy == -L || dy == L || L == 0) ? 1 : 2 * L) {
        const Eigen::Vector2i col(c.x() + dx, c.y() + dy);
        // Skip a column that cannot hold anything closer than the current k-th.
        const double x0 = origin_.x() + col.x() * cell_, y0 = origin_.y() + col.y() * cell_;
        const double ex = std::max({x0 - q.x(), 0.0, q.x() - x0 - cell_});
        const double ey = std::max({y0 - q.y(), 0.0, q.y() - y0 - cell_});
        if (ex * ex + ey * ey > (m == k ? d2[k - 1] : max_d2)) continue;
        const Span s = points_in(col);
        for (const int* it = s.begin; it != s.end; ++it) {
          const double e = (points_[*it] - q).squaredNorm();
          if (e > max_d2 || (m == k && !closer(e, *it, d2[k - 1], idx[k - 1]))) continue;
          int j = m < k ? m++ : k - 1;  // insertion into the sorted candidates
          for (; j > 0 && closer(e, *it, d2[j - 1], idx[j - 1]); --j)
            d2[j] = d2[j - 1], idx[j] = idx[j - 1];
          d2[j] = e, idx[j] = *it;
        }
      }
    // Every point outside the visited block is farther than `bound` (horizontally already).
    const double bound = std::min({q.x() - (origin_.x() + (c.x() - L) * cell_),
                                   origin_.x() + (c.x() + L + 1) * cell_ - q.x(),
                                   q.y() - (origin_.y() + (c.y() - L) * cell_),
                                   origin_.y() + (c.y() + L + 1) * cell_ - q.y()});
    if (bound * bound >= max_d2 || (m == k && d2[k - 1] <= bound * bound)) return m;
  }
  return -1;
}

}  // namespace slam
