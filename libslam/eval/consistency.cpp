#include "eval/consistency.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace slam {
namespace {

struct Entry {
  float x, y, z;
};

// A point of a cell's neighbourhood and the submap it belongs to.
struct Near {
  const Entry* p;
  int submap;
};

std::int64_t pack(std::int64_t ix, std::int64_t iy) {
  return static_cast<std::int64_t>((static_cast<std::uint64_t>(ix) << 32) |
                                   (static_cast<std::uint64_t>(iy) & 0xffffffffULL));
}

// Distance from p to the plane through the (up to) 8 points of `submap` in `nb` nearest
// to p; -1 if they do not span a plane (fewer than 3, or collinear).
double surface_distance(const Entry& p, const std::vector<Near>& nb, int submap) {
  constexpr std::size_t kNeighbours = 8;
  std::vector<std::pair<float, const Entry*>> cand;
  for (const Near& n : nb) {
    if (n.submap != submap) continue;
    const Entry* q = n.p;
    const float d2 =
        (p.x - q->x) * (p.x - q->x) + (p.y - q->y) * (p.y - q->y) + (p.z - q->z) * (p.z - q->z);
    cand.emplace_back(d2, q);
  }
  if (cand.size() < 3) return -1;
  const std::size_t k = std::min(kNeighbours, cand.size());
  std::partial_sort(cand.begin(), cand.begin() + k, cand.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && a.second < b.second);
  });
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < k; ++i)
    mean += Eigen::Vector3d(cand[i].second->x, cand[i].second->y, cand[i].second->z);
  mean /= static_cast<double>(k);
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < k; ++i) {
    const Eigen::Vector3d d =
        Eigen::Vector3d(cand[i].second->x, cand[i].second->y, cand[i].second->z) - mean;
    C += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  const Eigen::Vector3d n = es.eigenvectors().col(0);
  // Degenerate (collinear) neighbourhoods: one line of beams; no plane to speak of.
  if (es.eigenvalues()(1) < 1e-6 * std::max(es.eigenvalues()(2), 1e-12)) return -1;
  return std::abs(n.dot(Eigen::Vector3d(p.x, p.y, p.z) - mean));
}

// All points bucketed by cell, submap by submap: each submap's points sorted by cell (stable,
// so by index within a cell) and held as floats, with its runs (one per cell it has points
// in); a cell is one run per submap in it, in submap order: cell k holds the runs
// order[first[k] .. first[k + 1]). No copy of the whole map and no sort over all of it
// (bounded memory, issue 18): 12 B a point and 20 B a run.
struct Buckets {
  struct SubRun {
    std::int32_t ix, iy;  // the cell
    std::uint32_t begin;  // its first point; it ends where the submap's next run begins
  };
  struct Ref {
    std::uint32_t submap, index;  // sub_runs[submap][index]
  };
  struct Run {
    std::uint32_t submap, begin, end;
  };
  std::vector<std::vector<Entry>> points;     // per submap, in cell order
  std::vector<std::vector<SubRun>> sub_runs;  // per submap, in cell order
  std::vector<std::int64_t> keys;  // ascending: a cell is found by binary search (no hash map,
                                   // whose nodes would cost about as much as the points)
  std::vector<Ref> order;
  std::vector<std::uint32_t> first;
  /// k of the cell with `key`, or keys.size() if no point is in it.
  std::size_t find(std::int64_t key) const {
    const auto it = std::lower_bound(keys.begin(), keys.end(), key);
    return it != keys.end() && *it == key ? static_cast<std::size_t>(it - keys.begin())
                                          : keys.size();
  }
  Run run(std::size_t r) const {
    const Ref& ref = order[r];
    const std::vector<SubRun>& v = sub_runs[ref.submap];
    const std::size_t end =
        ref.index + 1 < v.size() ? v[ref.index + 1].begin : points[ref.submap].size();
    return {ref.submap, v[ref.index].begin, static_cast<std::uint32_t>(end)};
  }
  std::int64_t key(const Ref& ref) const {
    const SubRun& r = sub_runs[ref.submap][ref.index];
    return pack(r.ix, r.iy);
  }
  const Entry& at(const Run& r, std::size_t q) const { return points[r.submap][q]; }
};

struct Keyed {
  std::int64_t key;
  Entry e;
};

// Submap s's points sorted by cell into b.points[s], its runs into b.sub_runs[s].
void bucket_submap(std::uint32_t s, const std::vector<Eigen::Vector3d>& pts, double cell_size,
                   Buckets& b) {
  std::vector<Keyed> keyed;
  keyed.reserve(pts.size());
  for (const auto& p : pts) {
    const std::int64_t ix = static_cast<std::int64_t>(std::floor(p.x() / cell_size));
    const std::int64_t iy = static_cast<std::int64_t>(std::floor(p.y() / cell_size));
    keyed.push_back(
        {pack(ix, iy),
         {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())}});
  }
  std::stable_sort(keyed.begin(), keyed.end(),
                   [](const Keyed& x, const Keyed& y) { return x.key < y.key; });
  std::vector<Entry>& out = b.points[s];
  out.reserve(keyed.size());
  std::vector<Buckets::SubRun>& runs = b.sub_runs[s];
  for (std::uint32_t i = 0; i < keyed.size(); ++i) {
    if (i == 0 || keyed[i].key != keyed[i - 1].key)
      runs.push_back({static_cast<std::int32_t>(keyed[i].key >> 32),
                      static_cast<std::int32_t>(keyed[i].key & 0xffffffff), i});
    out.push_back(keyed[i].e);
  }
  runs.shrink_to_fit();
}

Buckets bucket_points(std::size_t count, const SubmapPoints& points, double cell_size) {
  Buckets b;
  b.points.resize(count), b.sub_runs.resize(count);
  std::size_t total = 0;
  for (std::uint32_t s = 0; s < count; ++s) {
    bucket_submap(s, points(s), cell_size, b);
    total += b.sub_runs[s].size();
  }
  b.order.reserve(total);
  for (std::uint32_t s = 0; s < count; ++s)
    for (std::uint32_t i = 0; i < b.sub_runs[s].size(); ++i) b.order.push_back({s, i});
  // By cell, then submap: one run per submap and cell, so the order is total.
  std::sort(b.order.begin(), b.order.end(), [&](const Buckets::Ref& x, const Buckets::Ref& y) {
    const std::int64_t kx = b.key(x), ky = b.key(y);
    return kx != ky ? kx < ky : x.submap < y.submap;
  });
  for (std::uint32_t i = 0; i < b.order.size(); ++i)
    if (i == 0 || b.key(b.order[i]) != b.key(b.order[i - 1]))
      b.keys.push_back(b.key(b.order[i])), b.first.push_back(i);
  b.first.push_back(static_cast<std::uint32_t>(b.order.size()));
  return b;
}

// The points of cell k's 3 x 3 neighbourhood.
std::vector<Near> neighbourhood(const Buckets& b, std::size_t k) {
  const std::int64_t ix = b.keys[k] >> 32;
  const std::int64_t iy = static_cast<std::int32_t>(b.keys[k] & 0xffffffff);
  std::vector<Near> nb;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy) {
      const std::size_t c = b.find(pack(ix + dx, iy + dy));
      if (c == b.keys.size()) continue;
      for (std::size_t r = b.first[c]; r < b.first[c + 1]; ++r) {
        const Buckets::Run run = b.run(r);
        for (std::size_t q = run.begin; q < run.end; ++q)
          nb.push_back({&b.at(run, q), static_cast<int>(run.submap)});
      }
    }
  return nb;
}

// Error of cell k: per submap in it, the mean distance of its points to the nearest other
// submap's point (surface mode: to that submap's local plane); the largest over the
// submaps. -1 if the cell holds one submap only or no distance could be taken.
double cell_error(const Buckets& b, std::size_t k, bool surface) {
  if (b.first[k + 1] - b.first[k] < 2) return -1;  // one submap only
  const std::vector<Near> nb = neighbourhood(b, k);
  double worst = -1;
  for (std::size_t r = b.first[k]; r < b.first[k + 1]; ++r) {
    const Buckets::Run run = b.run(r);
    const int s = static_cast<int>(run.submap);
    double sum = 0;
    int n = 0;
    for (std::size_t i = run.begin; i < run.end; ++i) {
      const Entry& p = b.at(run, i);
      double best = std::numeric_limits<double>::infinity();
      int best_submap = -1;
      for (const Near& n : nb) {
        if (n.submap == s) continue;
        const Entry* q = n.p;
        const double d2 =
            (p.x - q->x) * (p.x - q->x) + (p.y - q->y) * (p.y - q->y) + (p.z - q->z) * (p.z - q->z);
        if (d2 < best) best = d2, best_submap = n.submap;
      }
      const double d = surface ? surface_distance(p, nb, best_submap) : std::sqrt(best);
      if (d < 0) continue;  // surface mode: no plane of the other submap here
      sum += d;
      ++n;
    }
    if (n > 0) worst = std::max(worst, sum / n);
  }
  return worst;
}

}  // namespace

void validate(const ConsistencyConfig& c, const char* prefix) {
  if (!(c.cell_size > 0)) throw ConfigError(std::string(prefix) + "cell_size", "must be positive");
}

ConsistencyResult consistency_error(const std::vector<std::vector<Eigen::Vector3d>>& maps,
                                    const ConsistencyConfig& c) {
  return consistency_error(
      maps.size(), [&maps](std::size_t s) { return maps[s]; }, c);
}

ConsistencyResult consistency_error(std::size_t count, const SubmapPoints& points,
                                    const ConsistencyConfig& c) {
  const Buckets b = bucket_points(count, points, c.cell_size);
  const std::vector<std::int64_t>& keys = b.keys;
  const bool surface = c.mode == ConsistencyConfig::Mode::kSurface;
  std::vector<double> cell_err(keys.size(), -1.0);
#pragma omp parallel for schedule(dynamic, 256)
  for (long k = 0; k < static_cast<long>(keys.size()); ++k)
    cell_err[static_cast<std::size_t>(k)] = cell_error(b, static_cast<std::size_t>(k), surface);

  // The cells with an error, their RMS, mean and maximum.
  ConsistencyResult r;
  r.cell_size = c.cell_size;
  double ss = 0, s1 = 0;
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const double v = cell_err[k];
    if (v < 0) continue;
    r.per_cell.push_back({static_cast<std::int32_t>(keys[k] >> 32),
                          static_cast<std::int32_t>(keys[k] & 0xffffffff), static_cast<float>(v)});
    ++r.cells;
    ss += v * v;
    s1 += v;
    r.max = std::max(r.max, v);
  }
  if (r.cells > 0) r.rms = std::sqrt(ss / r.cells), r.mean = s1 / r.cells;
  return r;
}

}  // namespace slam
