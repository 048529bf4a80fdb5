#include "uncertainty/uncertainty_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/text_format.hpp"
#include "mapping/map_writers.hpp"
#include "uncertainty/horizontal_95.hpp"

namespace slam {
namespace {

struct Ref {
  std::uint32_t submap, index;
};

// One submap's soundings in a cell: what they share, summed.
struct Group {
  double weight = 0;    // sum of w_i
  double v_shared = 0;  // weighted mean of the shared vertical variance [m^2]
  double v_h = 0;       // weighted mean horizontal variance per axis [m^2]
};

double median_of(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  double m = *mid;
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), mid));
  return m;
}

}  // namespace

std::size_t UncertaintyGrid::filled() const {
  return static_cast<std::size_t>(
      std::count_if(count.begin(), count.end(), [](int c) { return c > 0; }));
}

long UncertaintyGrid::cell_of(double x, double y) const {
  const double c = std::floor((x - x_min) / cell_size), r = std::floor((y_max - y) / cell_size);
  if (!(c >= 0 && r >= 0 && c <= width && r <= height)) return -1;
  return static_cast<long>(std::min<double>(r, height - 1)) * width +
         static_cast<long>(std::min<double>(c, width - 1));
}

namespace {

// The grid's extent and size from the soundings; false (g.refused set if too large) if there
// is no grid to fill.
bool frame_grid(const PlacedPoints& maps, double cell, UncertaintyGrid& g) {
  g.cell_size = cell;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (std::size_t s = 0; s < maps.submaps(); ++s)
    for (std::size_t i = 0; i < maps.size(s); ++i) {
      const Eigen::Vector3d p = maps.at(s, i);
      xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
      ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
    }
  if (xmin > xmax || !(cell > 0)) return false;
  g.x_min = std::floor(xmin / cell) * cell;
  g.y_max = std::ceil(ymax / cell) * cell;
  const double w = std::floor((xmax - g.x_min) / cell) + 1,
               h = std::floor((g.y_max - ymin) / cell) + 1;
  if (!(w * h <= kMaxDemCells)) {  // dem.tif's writer reports the same grid as the error
    g.refused = "grid of " + fixed(w, 0) + " x " + fixed(h, 0) + " cells exceeds the limit of " +
                fixed(kMaxDemCells, 0) + " (raise output.dem_cell_size)";
    return false;
  }
  g.width = static_cast<int>(w), g.height = static_cast<int>(h);
  const std::size_t N = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  g.depth.assign(N, UncertaintyGrid::kNoData), g.uncertainty.assign(N, UncertaintyGrid::kNoData);
  g.thu.assign(N, UncertaintyGrid::kNoData), g.stddev.assign(N, UncertaintyGrid::kNoData);
  g.slope.assign(N, UncertaintyGrid::kNoData);
  g.count.assign(N, 0), g.outliers.assign(N, 0), g.order.assign(N, S44Order::kNone);
  return true;
}

// Row and column of a sounding's cell (the points lie inside the grid's extent).
std::size_t cell_index(const UncertaintyGrid& g, const Eigen::Vector3d& p, int* row = nullptr) {
  const int c = std::min(g.width - 1, static_cast<int>((p.x() - g.x_min) / g.cell_size));
  const int r = std::min(g.height - 1, static_cast<int>((g.y_max - p.y()) / g.cell_size));
  if (row) *row = r;
  return static_cast<std::size_t>(r) * g.width + c;
}

// The grid rows each submap's soundings fall in ([first, last]; first > last if none) and the
// soundings of each row.
struct RowSpans {
  std::vector<int> first, last;
  std::vector<std::size_t> per_row;
};

RowSpans row_spans(const PlacedPoints& maps, const UncertaintyGrid& g) {
  RowSpans rs;
  rs.first.assign(maps.submaps(), g.height), rs.last.assign(maps.submaps(), -1);
  rs.per_row.assign(g.height, 0);
  for (std::size_t s = 0; s < maps.submaps(); ++s)
    for (std::size_t i = 0; i < maps.size(s); ++i) {
      int r = 0;
      cell_index(g, maps.at(s, i), &r);
      rs.first[s] = std::min(rs.first[s], r), rs.last[s] = std::max(rs.last[s], r);
      ++rs.per_row[r];
    }
  return rs;
}

// Bands of whole rows [first, end) of at most `budget` soundings each (a fuller row alone).
std::vector<std::pair<int, int>> row_bands(const RowSpans& rs, std::size_t budget) {
  std::vector<std::pair<int, int>> bands;
  const int rows = static_cast<int>(rs.per_row.size());
  for (int r = 0; r < rows;) {
    const int first = r;
    std::size_t n = rs.per_row[r++];
    while (r < rows && n + rs.per_row[r] <= budget) n += rs.per_row[r++];
    bands.emplace_back(first, r);
  }
  return bands;
}

// The soundings of rows [r0, r1) sorted by cell (counting sort: stable, so the order within a
// cell is fixed: by submap, then by index): cell k holds refs[start[k - first_cell] ..
// start[k - first_cell + 1]).
struct CellIndex {
  std::size_t first_cell = 0;
  std::vector<std::uint32_t> start;
  std::vector<Ref> refs;
};

CellIndex sort_by_cell(const PlacedPoints& maps, const UncertaintyGrid& g, const RowSpans& rs,
                       int r0, int r1) {
  CellIndex ci;
  ci.first_cell = static_cast<std::size_t>(r0) * g.width;
  ci.start.assign(static_cast<std::size_t>(r1 - r0) * g.width + 1, 0);
  auto in_band = [&](std::size_t s) { return rs.first[s] < r1 && rs.last[s] >= r0; };
  int r = 0;
  for (std::size_t s = 0; s < maps.submaps(); ++s)
    if (in_band(s))
      for (std::size_t i = 0; i < maps.size(s); ++i) {
        const std::size_t k = cell_index(g, maps.at(s, i), &r);
        if (r >= r0 && r < r1) ++ci.start[k - ci.first_cell + 1];
      }
  std::partial_sum(ci.start.begin(), ci.start.end(), ci.start.begin());
  ci.refs.resize(ci.start.back());
  std::vector<std::uint32_t> fill(ci.start.begin(), ci.start.end() - 1);
  for (std::uint32_t s = 0; s < maps.submaps(); ++s)
    if (in_band(s))
      for (std::uint32_t i = 0; i < maps.size(s); ++i) {
        const std::size_t k = cell_index(g, maps.at(s, i), &r);
        if (r >= r0 && r < r1) ci.refs[fill[k - ci.first_cell]++] = {s, i};
      }
  return ci;
}

// What pass 1 leaves for pass 2, per cell: the variance without the slope term, the weighted
// centroid's offset from the cell centre, and the submap groups (one run per cell).
// Held for the rows not finished yet only: cell k at k - base.
struct CellEstimates {
  std::size_t base = 0;
  std::vector<double> var_no_slope;
  std::vector<Eigen::Vector2d> centroid_offset;
  std::vector<std::uint32_t> group_start;  // cell k's groups from group_start[k - base]
  std::vector<Group> groups;
  std::size_t end() const { return base + var_no_slope.size(); }
  /// Cells [end(), cell) added, without groups yet.
  void extend_to(std::size_t cell) {
    var_no_slope.resize(cell - base, 0.0);
    centroid_offset.resize(cell - base, Eigen::Vector2d::Zero());
    group_start.resize(cell - base, static_cast<std::uint32_t>(groups.size()));
  }
  std::uint32_t groups_end(std::size_t k) const {
    return k + 1 < end() ? group_start[k + 1 - base] : static_cast<std::uint32_t>(groups.size());
  }
  /// Drops the cells before `cell` and their groups.
  void drop_before(std::size_t cell) {
    const std::size_t n = cell - base;
    const std::size_t cut = n < group_start.size() ? group_start[n] : groups.size();
    var_no_slope.erase(var_no_slope.begin(), var_no_slope.begin() + n);
    centroid_offset.erase(centroid_offset.begin(), centroid_offset.begin() + n);
    group_start.erase(group_start.begin(), group_start.begin() + n);
    for (std::uint32_t& q : group_start) q -= static_cast<std::uint32_t>(cut);
    groups.erase(groups.begin(), groups.begin() + cut);
    base = cell;
  }
};

// Pass 1 for cell k: gate against the median, weighted mean, the groups the slope term needs,
// standard deviation of the kept soundings.
void estimate_cell(std::size_t k, const PlacedPoints& maps,
                   const std::vector<SoundingUncertainty>& unc, const CellIndex& ci, double gate,
                   UncertaintyGrid& g, CellEstimates& est, std::vector<double>& z,
                   std::vector<double>& dev) {
  std::vector<Group>& groups = est.groups;
  const double cell = g.cell_size;
  const std::uint32_t b = ci.start[k - ci.first_cell], e = ci.start[k - ci.first_cell + 1];
  if (b == e) return;
  const std::vector<Ref>& refs = ci.refs;
  z.clear();
  for (std::uint32_t j = b; j < e; ++j) z.push_back(-maps.at(refs[j].submap, refs[j].index).z());
  std::vector<double> zs = z;
  const double med = median_of(zs);
  dev.clear();
  for (double v : z) dev.push_back(std::abs(v - med));
  const double spread = 1.4826 * median_of(dev);
  double W = 0, Wz = 0, Wthu = 0, own = 0;
  Eigen::Vector2d Wxy(0, 0);
  int kept = 0;
  const std::size_t first_group = groups.size();
  std::uint32_t current = ~0u;
  for (std::uint32_t j = b; j < e; ++j) {
    const Ref& r = refs[j];
    const SoundingUncertainty& u = unc[r.submap];
    const double v = u.var_z_shared[r.index] + u.var_z_own[r.index];
    const double zi = z[j - b];
    if (std::abs(zi - med) > gate * std::sqrt(v + spread * spread)) {
      ++g.outliers[k];
      continue;
    }
    const double wi = 1.0 / std::max(v, 1e-8);
    W += wi, Wz += wi * zi, Wthu += wi * u.thu[r.index], ++kept;
    Wxy += wi * maps.at(r.submap, r.index).head<2>();
    own += wi * wi * u.var_z_own[r.index];
    if (r.submap != current)
      groups.push_back({}), current = r.submap;  // refs are by submap within a cell
    Group& gr = groups.back();
    gr.weight += wi;
    gr.v_shared += wi * u.var_z_shared[r.index];
    gr.v_h += wi * u.var_h[r.index];
  }
  if (kept == 0) return;
  const double mean = Wz / W;
  double ss = 0;
  double shared = 0;
  for (std::size_t q = first_group; q < groups.size(); ++q) {
    Group& gr = groups[q];
    gr.v_shared /= gr.weight, gr.v_h /= gr.weight;
    shared += gr.weight * gr.weight * gr.v_shared;
    gr.weight /= W;  // from here on: the group's share of the cell's weight
  }
  est.var_no_slope[k - est.base] = (own + shared) / (W * W);
  // Standard deviation of the kept soundings about the estimate.
  int n_kept = 0;
  for (std::uint32_t j = b; j < e; ++j) {
    const Ref& r = refs[j];
    const SoundingUncertainty& u = unc[r.submap];
    const double v = u.var_z_shared[r.index] + u.var_z_own[r.index];
    if (std::abs(z[j - b] - med) > gate * std::sqrt(v + spread * spread)) continue;
    ss += (z[j - b] - mean) * (z[j - b] - mean), ++n_kept;
  }
  g.depth[k] = static_cast<float>(mean);
  const double xc = g.x_min + (static_cast<double>(k % g.width) + 0.5) * cell;
  const double yc = g.y_max - (static_cast<double>(k / g.width) + 0.5) * cell;
  est.centroid_offset[k - est.base] = Wxy / W - Eigen::Vector2d(xc, yc);
  g.thu[k] = static_cast<float>(Wthu / W);
  g.stddev[k] = static_cast<float>(std::sqrt(ss / n_kept));
  g.count[k] = kept;
}

// Pass 2 for rows [r0, r1): slope from the neighbouring cells (central differences where
// both exist; their pass-1 depths, so rows r1 - 1 and r1 must have had pass 1); the mean moved
// from the soundings' centroid to the cell centre along it (into `corrected`), and the
// horizontal uncertainty of each group through it.
void apply_slope(const CellEstimates& est, UncertaintyGrid& g, std::vector<float>& corrected,
                 int r0, int r1) {
  const double cell = g.cell_size;
  auto at = [&](int r, int c) -> const float* {
    if (r < 0 || c < 0 || r >= g.height || c >= g.width) return nullptr;
    const float* d = &g.depth[static_cast<std::size_t>(r) * g.width + c];
    return *d == UncertaintyGrid::kNoData ? nullptr : d;
  };
  auto slope = [&](int r, int c, int dr, int dc) {
    const float *a = at(r - dr, c - dc), *b = at(r + dr, c + dc), *m = at(r, c);
    if (a && b) return (*b - *a) / (2 * cell);
    if (b) return (*b - *m) / cell;
    if (a) return (*m - *a) / cell;
    return 0.0;
  };
  for (int r = r0; r < r1; ++r)
    for (int c = 0; c < g.width; ++c) {
      const std::size_t k = static_cast<std::size_t>(r) * g.width + c;
      if (g.count[k] == 0) continue;
      const double gx = slope(r, c, 0, 1), gy = slope(r, c, 1, 0);
      const double g2 = gx * gx + gy * gy;
      g.slope[k] = static_cast<float>(std::sqrt(g2));
      // gx = d depth / d east; rows run south, so gy = -d depth / d north.
      const Eigen::Vector2d& offset = est.centroid_offset[k - est.base];
      corrected[k] = static_cast<float>(g.depth[k] - gx * offset.x() + gy * offset.y());
      double var = est.var_no_slope[k - est.base];
      for (std::uint32_t q = est.group_start[k - est.base]; q < est.groups_end(k); ++q)
        var += est.groups[q].weight * est.groups[q].weight * g2 * est.groups[q].v_h;
      g.uncertainty[k] = static_cast<float>(kVertical95 * std::sqrt(var));
      g.order[k] = best_s44_order(g.depth[k], g.thu[k], g.uncertainty[k]);
    }
}

}  // namespace

UncertaintyGrid grid_with_uncertainty(const std::vector<std::vector<Eigen::Vector3d>>& maps,
                                      const std::vector<SoundingUncertainty>& unc, double cell,
                                      double gate) {
  return grid_with_uncertainty(PlacedPoints(maps), unc, cell, gate);
}

UncertaintyGrid grid_with_uncertainty(const PlacedPoints& maps,
                                      const std::vector<SoundingUncertainty>& unc, double cell,
                                      double gate) {
  const SoundingSource held{[&](std::size_t s) { return unc[s]; }, 1};
  return grid_with_uncertainty(maps, held, cell, gate);
}

UncertaintyGrid grid_with_uncertainty(const PlacedPoints& maps, const SoundingSource& source,
                                      double cell, double gate, std::size_t band_soundings) {
  UncertaintyGrid g;
  if (!frame_grid(maps, cell, g)) return g;
  const RowSpans rs = row_spans(maps, g);
  CellEstimates est;  // of the rows not finished yet
  std::vector<float> corrected(g.depth.size(), UncertaintyGrid::kNoData);  // depths after pass 2
  int finished = 0;  // rows [0, finished) have had pass 2
  // The uncertainties of the submaps the current band of rows reaches; each submap's are
  // computed once, when the first band needs them, and dropped after its last.
  std::vector<SoundingUncertainty> window(maps.submaps());
  std::vector<std::size_t> todo;
  std::size_t next = 0;  // submaps in order of their first row
  std::vector<std::size_t> by_first(maps.submaps());
  std::iota(by_first.begin(), by_first.end(), std::size_t{0});
  std::stable_sort(by_first.begin(), by_first.end(),
                   [&](std::size_t a, std::size_t b) { return rs.first[a] < rs.first[b]; });
  std::vector<double> z, dev;  // scratch
  for (const auto& [r0, r1] : row_bands(rs, band_soundings)) {
    todo.clear();
    for (; next < by_first.size() && rs.first[by_first[next]] < r1; ++next)
      todo.push_back(by_first[next]);
#pragma omp parallel for num_threads(source.num_threads) schedule(dynamic)
    for (std::size_t j = 0; j < todo.size(); ++j) {
      SoundingUncertainty u = source.compute(todo[j]);
      std::vector<float>().swap(u.tvu), std::vector<float>().swap(u.var_h_own);  // not used here
      window[todo[j]] = std::move(u);
    }
    const CellIndex ci = sort_by_cell(maps, g, rs, r0, r1);
    const std::size_t k_end = static_cast<std::size_t>(r1) * g.width;
    for (std::size_t k = ci.first_cell; k < k_end; ++k) {
      est.extend_to(k + 1);  // cell k, its groups from here
      estimate_cell(k, maps, window, ci, gate, g, est, z, dev);
    }
    // Pass 2 needs the next row's pass 1: the band's last row waits for the next band.
    const int ready = r1 == g.height ? r1 : r1 - 1;
    apply_slope(est, g, corrected, finished, ready);
    est.drop_before(static_cast<std::size_t>(ready) * g.width);
    finished = ready;
    for (std::size_t s = 0; s < window.size(); ++s)
      if (rs.last[s] < r1 && !window[s].thu.empty()) window[s] = SoundingUncertainty();
  }
  g.depth = std::move(corrected);
  return g;
}

}  // namespace slam
