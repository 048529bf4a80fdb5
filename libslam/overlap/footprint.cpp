#include "overlap/footprint.hpp"

#include <algorithm>
#include <cmath>

namespace slam {

std::int64_t cell_key(double x, double y, double cell_size) {
  const std::int64_t ix = static_cast<std::int64_t>(std::floor(x / cell_size)) + (1LL << 30);
  const std::int64_t iy = static_cast<std::int64_t>(std::floor(y / cell_size)) + (1LL << 30);
  return (ix << 32) | iy;
}

Footprint make_footprint(const std::vector<Eigen::Vector3d>& pts, const OverlapConfig& c) {
  std::vector<std::int64_t> keys;
  keys.reserve(pts.size());
  for (const auto& p : pts) keys.push_back(cell_key(p.x(), p.y(), c.cell_size));
  std::sort(keys.begin(), keys.end());
  Footprint f;
  f.cell_size = c.cell_size;
  for (std::size_t i = 0; i < keys.size();) {
    std::size_t j = i;
    while (j < keys.size() && keys[j] == keys[i]) ++j;
    if (static_cast<int>(j - i) >= c.min_points_per_cell) f.cells.push_back(keys[i]);
    i = j;
  }
  return f;
}

int shared_cells(const Footprint& a, const Footprint& b) {
  int n = 0;
  auto i = a.cells.begin(), j = b.cells.begin();
  while (i != a.cells.end() && j != b.cells.end()) {
    if (*i < *j)
      ++i;
    else if (*j < *i)
      ++j;
    else
      ++n, ++i, ++j;
  }
  return n;
}

bool overlapping_pair(const Footprint& a, const Footprint& b, int i, int j, const OverlapConfig& c,
                      SubmapPair& pair) {
  const std::size_t smaller = std::min(a.cells.size(), b.cells.size());
  if (smaller == 0) return false;
  const int n = shared_cells(a, b);
  const double ratio = static_cast<double>(n) / static_cast<double>(smaller);
  if (n < c.min_shared_cells || ratio < c.min_overlap) return false;
  pair = SubmapPair{i, j, ratio, n, j == i + 1};
  return true;
}

std::vector<SubmapPair> find_overlapping_pairs(const std::vector<Footprint>& fp,
                                               const OverlapConfig& c) {
  std::vector<SubmapPair> pairs;
  SubmapPair p;
  for (std::size_t i = 0; i < fp.size(); ++i)
    for (std::size_t j = i + 1; j < fp.size(); ++j)
      if (overlapping_pair(fp[i], fp[j], static_cast<int>(i), static_cast<int>(j), c, p))
        pairs.push_back(p);
  return pairs;
}

}  // namespace slam
