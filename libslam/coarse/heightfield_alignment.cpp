#include "coarse/heightfield_alignment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "coarse/height_grid.hpp"
#include "core/parallel.hpp"
#include "core/pose.hpp"

namespace slam {
namespace {

struct Cell {
  int ix, iy;
  double h;
};

// Detrended source cells (x, y, h) rotated by `yaw` about `pivot`, averaged on the
// lattice of `g`.
std::vector<Cell> bin_rotated(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector2d& pivot,
                              double yaw, const HeightGrid& g) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  std::vector<std::pair<std::int64_t, double>> keyed;
  keyed.reserve(pts.size());
  for (const auto& p : pts) {
    const double x = p.x() - pivot.x(), y = p.y() - pivot.y();
    const double qx = pivot.x() + c * x - s * y, qy = pivot.y() + s * x + c * y;
    const std::int64_t ix = static_cast<std::int64_t>(std::floor((qx - g.x0) / g.cell));
    const std::int64_t iy = static_cast<std::int64_t>(std::floor((qy - g.y0) / g.cell));
    keyed.emplace_back(((iy + (1 << 20)) << 22) | (ix + (1 << 20)), p.z());
  }
  std::sort(keyed.begin(), keyed.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<Cell> cells;
  for (std::size_t i = 0; i < keyed.size();) {
    std::size_t j = i;
    double sum = 0;
    while (j < keyed.size() && keyed[j].first == keyed[i].first) sum += keyed[j++].second;
    const std::int64_t k = keyed[i].first;
    cells.push_back({static_cast<int>((k & ((1 << 22) - 1)) - (1 << 20)),
                     static_cast<int>((k >> 22) - (1 << 20)), sum / static_cast<double>(j - i)});
    i = j;
  }
  return cells;
}

struct Score {
  double ncc = -2;
  int n = 0;
};

// NCC of the source cells shifted by (sx, sy) cells against the target grid.
Score ncc(const HeightGrid& t, const std::vector<Cell>& src, int sx, int sy, int min_cells) {
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  int n = 0;
  for (const Cell& c : src) {
    const int ix = c.ix + sx, iy = c.iy + sy;
    if (ix < 0 || iy < 0 || ix >= t.nx || iy >= t.ny) continue;
    const double a = t.h[iy * t.nx + ix];
    if (a != a) continue;
    sa += a, sb += c.h, saa += a * a, sbb += c.h * c.h, sab += a * c.h;
    ++n;
  }
  Score s;
  s.n = n;
  if (n < min_cells) return s;
  const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
  if (va <= 1e-12 || vb <= 1e-12) return s;
  s.ncc = (sab - sa * sb / n) / std::sqrt(va * vb);
  return s;
}

struct Candidate {
  double yaw = 0;  // [rad] about the pivot
  int sx = 0, sy = 0;
  Score score;
};

// Scores every yaw in `yaws` x every shift in `shifts`: the best candidate, and
// optionally per shift the best score over the yaws and its yaw (`best_map`, `best_yaw`),
// and per yaw the best candidate (`per_yaw_out`).
Candidate search(const HeightGrid& t, const std::vector<Eigen::Vector3d>& src_pts,
                 const Eigen::Vector2d& pivot, const std::vector<double>& yaws,
                 const std::vector<Eigen::Vector2i>& shifts, double min_overlap, int threads,
                 std::vector<double>* best_map, std::vector<double>* best_yaw,
                 std::vector<Candidate>* per_yaw_out) {
  std::vector<Candidate> per_yaw(yaws.size());
  std::vector<std::vector<double>> maps(best_map ? yaws.size() : 0);
  const int nt = t.count_valid();
  parallel_chunks(yaws.size(), threads, [&](std::size_t k) {
    const std::vector<Cell> cells = bin_rotated(src_pts, pivot, yaws[k], t);
    const int min_cells =
        std::max(20, static_cast<int>(min_overlap * std::min<double>(nt, cells.size())));
    Candidate best;
    best.yaw = yaws[k];
    if (best_map) maps[k].assign(shifts.size(), -2.0);
    for (std::size_t i = 0; i < shifts.size(); ++i) {
      const Score s = ncc(t, cells, shifts[i].x(), shifts[i].y(), min_cells);
      if (best_map) maps[k][i] = s.ncc;
      if (s.ncc > best.score.ncc) best.score = s, best.sx = shifts[i].x(), best.sy = shifts[i].y();
    }
    per_yaw[k] = best;
  });
  Candidate best;
  for (const Candidate& c : per_yaw)
    if (c.score.ncc > best.score.ncc) best = c;
  if (best_map) {
    best_map->assign(shifts.size(), -2.0);
    best_yaw->assign(shifts.size(), 0.0);
    for (std::size_t k = 0; k < maps.size(); ++k)
      for (std::size_t i = 0; i < maps[k].size(); ++i)
        if (maps[k][i] > (*best_map)[i]) (*best_map)[i] = maps[k][i], (*best_yaw)[i] = yaws[k];
  }
  if (per_yaw_out) *per_yaw_out = per_yaw;
  return best;
}

// Vertex of the parabola through (-1, a), (0, b), (1, c), clamped to [-0.5, 0.5].
double parabola_peak(double a, double b, double c) {
  const double den = a - 2 * b + c;
  if (!(den < -1e-12)) return 0;
  return std::clamp(0.5 * (a - c) / den, -0.5, 0.5);
}

// One hypothesis: a peak of the coarsest level, refined level by level to the finest.
struct Hypothesis {
  double yaw = 0;                                          // [rad] about the pivot
  double dx = 0, dy = 0;                                   // [m] shift after the rotation
  double ncc = -2;                                         // at the finest level
  double coarse_ncc = -2;                                  // at the coarsest level
  Eigen::Vector2d coarse_shift = Eigen::Vector2d::Zero();  // [m] of the coarse peak
  double overlap = 0;  // [-] finest overlapping cells / source cells
};

struct Level {
  double cell;        // [m]
  double yaw_step;    // [rad] turns the farthest source cell by one cell
  HeightGrid target;  // detrended target heights on this level's lattice
};

// Peaks of the coarsest score map: local maxima of their scored in-window 8-neighbours
// (a neighbour outside the window or overlapping too little does not disqualify, so a
// score still rising at the window's edge is a peak too), best first, at least
// `exclusion` [cells] apart, at most `count`.
std::vector<std::size_t> peaks(const std::vector<double>& map,
                               const std::vector<Eigen::Vector2i>& shifts, int rs, double exclusion,
                               int count) {
  const int w = 2 * rs + 1;
  std::vector<int> at(static_cast<std::size_t>(w) * w, -1);
  for (std::size_t i = 0; i < shifts.size(); ++i)
    at[(shifts[i].y() + rs) * w + shifts[i].x() + rs] = static_cast<int>(i);
  std::vector<std::size_t> maxima;
  for (std::size_t i = 0; i < shifts.size(); ++i) {
    if (map[i] <= -2) continue;
    bool is_max = true;
    for (int dy = -1; dy <= 1 && is_max; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int x = shifts[i].x() + dx + rs, y = shifts[i].y() + dy + rs;
        const int j = x < 0 || y < 0 || x >= w || y >= w ? -1 : at[y * w + x];
        if (j < 0) continue;
        if (map[j] <= -2) continue;
        if (map[j] > map[i]) {
          is_max = false;
          break;
        }
      }
    if (is_max) maxima.push_back(i);
  }
  std::sort(maxima.begin(), maxima.end(),
            [&](std::size_t a, std::size_t b) { return map[a] > map[b]; });
  std::vector<std::size_t> kept;
  for (std::size_t i : maxima) {
    bool far = true;
    for (std::size_t k : kept)
      far = far && (shifts[i] - shifts[k]).cast<double>().norm() >= exclusion;
    if (far) kept.push_back(i);
    if (static_cast<int>(kept.size()) >= count) break;
  }
  return kept;
}

// Refines `h` (coarsest-level yaw and shift) through levels[first..0]: at each level +-2 yaw
// steps x +-3 cells around the current answer; sub-cell parabolas at the finest.
void refine(Hypothesis& h, const std::vector<Level>& levels, int first,
            const std::vector<Eigen::Vector3d>& sp, const Eigen::Vector2d& pivot, double yaw_range,
            const CoarseConfig& cfg) {
  for (int level = first; level >= 0; --level) {
    const Level& L = levels[level];
    std::vector<double> yaws;
    for (int k = -2; k <= 2; ++k)
      if (std::abs(h.yaw + k * L.yaw_step) <= yaw_range + 1e-12)
        yaws.push_back(h.yaw + k * L.yaw_step);
    const int cx = static_cast<int>(std::lround(h.dx / L.cell)),
              cy = static_cast<int>(std::lround(h.dy / L.cell));
    std::vector<Eigen::Vector2i> shifts;
    for (int sy = cy - 3; sy <= cy + 3; ++sy)
      for (int sx = cx - 3; sx <= cx + 3; ++sx) shifts.emplace_back(sx, sy);
    std::vector<Candidate> per_yaw;
    const Candidate c = search(L.target, sp, pivot, yaws, shifts, cfg.min_overlap, cfg.num_threads,
                               nullptr, nullptr, level == 0 ? &per_yaw : nullptr);
    if (c.score.ncc <= -2) {
      h.ncc = -2;
      return;
    }
    h.yaw = c.yaw, h.dx = c.sx * L.cell, h.dy = c.sy * L.cell;
    if (level > 0) continue;
    h.ncc = c.score.ncc;
    const std::vector<Cell> cells = bin_rotated(sp, pivot, c.yaw, L.target);
    const int min_cells = 20;
    auto at = [&](int sx, int sy) { return ncc(L.target, cells, sx, sy, min_cells).ncc; };
    h.dx = (c.sx + parabola_peak(at(c.sx - 1, c.sy), h.ncc, at(c.sx + 1, c.sy))) * L.cell;
    h.dy = (c.sy + parabola_peak(at(c.sx, c.sy - 1), h.ncc, at(c.sx, c.sy + 1))) * L.cell;
    for (std::size_t k = 1; k + 1 < per_yaw.size(); ++k)
      if (per_yaw[k].yaw == c.yaw)
        h.yaw = c.yaw + L.yaw_step * parabola_peak(per_yaw[k - 1].score.ncc, h.ncc,
                                                   per_yaw[k + 1].score.ncc);
    h.overlap = static_cast<double>(c.score.n) / std::max<std::size_t>(1, cells.size());
  }
}

// The height grids of both clouds (the source moved by T_init): as measured (for the height
// offset) and detrended (for the search), the detrended cells also as points (x, y, h).
struct Grids {
  HeightGrid t_raw, s_raw;
  HeightGrid t_detrended;  // finest level of the target
  std::vector<Eigen::Vector3d> sp, tp;
};

// Fills `g`; returns why not if either grid is too small or the seabed too flat, else "".
std::string make_grids(const PointCloud& target, const PointCloud& source,
                       const Eigen::Isometry3d& T_init, const CoarseConfig& cfg, Grids& g) {
  std::vector<Eigen::Vector3d> src;
  src.reserve(source.size());
  for (const auto& p : source.points) src.push_back(T_init * p);
  HeightGrid tf = make_height_grid(target.points, cfg.cell_size);
  HeightGrid sf = make_height_grid(src, cfg.cell_size);
  if (tf.count_valid() < 50 || sf.count_valid() < 50)
    return "too few finite points for a height grid (target " + std::to_string(tf.count_valid()) +
           ", source " + std::to_string(sf.count_valid()) + " cells)";
  g.t_raw = tf, g.s_raw = sf;
  const double relief = std::min(remove_plane(tf), remove_plane(sf));
  if (relief < cfg.min_relief) {
    std::ostringstream why;
    why << "featureless seabed (detrended relief " << relief << " m < " << cfg.min_relief << " m)";
    return why.str();
  }
  g.sp = grid_points(sf), g.tp = grid_points(tf);
  g.t_detrended = std::move(tf);
  return "";
}

// The rotation pivot (centroid of the source cells) and the farthest source cell from it
// (at least one cell).
struct Pivot {
  Eigen::Vector2d at = Eigen::Vector2d::Zero();  // [m]
  double radius = 0;                             // [m]
};

Pivot source_pivot(const std::vector<Eigen::Vector3d>& sp, double cell) {
  Pivot p;
  for (const auto& q : sp) p.at += q.head<2>();
  p.at /= static_cast<double>(sp.size());
  for (const auto& q : sp) p.radius = std::max(p.radius, (q.head<2>() - p.at).norm());
  p.radius = std::max(p.radius, cell);
  return p;
}

// Level k: cells 2^k times the finest, the target re-gridded from its detrended cells.
std::vector<Level> make_levels(const Grids& g, double radius, const CoarseConfig& cfg) {
  std::vector<Level> levels;
  for (int level = 0; level < cfg.levels; ++level) {
    const double cell = cfg.cell_size * std::pow(2.0, level);
    levels.push_back({cell, std::atan2(cell, radius),
                      level == 0 ? g.t_detrended : make_height_grid(g.tp, cell)});
  }
  return levels;
}

// The coarsest level's exhaustive search: every yaw step x every shift within the window.
struct CoarseMap {
  int rs = 0;                           // [cells] half-width of the window
  std::vector<Eigen::Vector2i> shifts;  // [cells] within search_radius
  std::vector<double> ncc, yaw;         // per shift: the best NCC over the yaws, and its yaw
  Candidate best;
};

CoarseMap coarse_search(const Level& top, const std::vector<Eigen::Vector3d>& sp,
                        const Eigen::Vector2d& pivot, double yaw_range, const CoarseConfig& cfg) {
  CoarseMap m;
  std::vector<double> yaws;
  const int ny = std::min(360, static_cast<int>(std::floor(yaw_range / top.yaw_step)));
  for (int k = -ny; k <= ny; ++k) yaws.push_back(k * top.yaw_step);
  m.rs = static_cast<int>(std::ceil(cfg.search_radius / top.cell));
  for (int sy = -m.rs; sy <= m.rs; ++sy)
    for (int sx = -m.rs; sx <= m.rs; ++sx)
      if (std::hypot(sx, sy) * top.cell <= cfg.search_radius + 1e-9) m.shifts.emplace_back(sx, sy);
  m.best = search(top.target, sp, pivot, yaws, m.shifts, cfg.min_overlap, cfg.num_threads, &m.ncc,
                  &m.yaw, nullptr);
  return m;
}

// The best distinct peaks of the coarse map, each refined to the finest level; those that
// still overlap enough, best first.
std::vector<Hypothesis> refined_hypotheses(const CoarseMap& m, const std::vector<Level>& levels,
                                           const std::vector<Eigen::Vector3d>& sp,
                                           const Eigen::Vector2d& pivot, double yaw_range,
                                           const CoarseConfig& cfg) {
  const Level& top = levels.back();
  const std::vector<std::size_t> top_peaks =
      peaks(m.ncc, m.shifts, m.rs, cfg.exclusion_radius / top.cell, cfg.hypotheses);
  std::vector<Hypothesis> hyps;
  for (std::size_t i : top_peaks) {
    Hypothesis h;
    h.yaw = m.yaw[i], h.dx = m.shifts[i].x() * top.cell, h.dy = m.shifts[i].y() * top.cell;
    h.coarse_ncc = m.ncc[i];
    h.coarse_shift = m.shifts[i].cast<double>() * top.cell;
    refine(h, levels, std::max(0, cfg.levels - 2), sp, pivot, yaw_range, cfg);
    if (h.ncc > -2) hyps.push_back(h);
  }
  std::sort(hyps.begin(), hyps.end(),
            [](const Hypothesis& a, const Hypothesis& b) { return a.ncc > b.ncc; });
  return hyps;
}

// Score, ambiguity and overlap of the winner hyps[0]: the best other refined hypothesis at
// least exclusion_radius away, or on the coarsest map any shift twice that far from the
// winner's coarse peak, peak or not: a ridge (a straight pipeline) or a plateau scores high
// away from it (twice: the shoulders of a broad but unique peak do not count).
void score_winner(const std::vector<Hypothesis>& hyps, const CoarseMap& m, double top_cell,
                  const CoarseConfig& cfg, CoarseResult& r) {
  const Hypothesis& best = hyps.front();
  double second = 0;
  for (std::size_t k = 1; k < hyps.size(); ++k)
    if (std::hypot(hyps[k].dx - best.dx, hyps[k].dy - best.dy) >= cfg.exclusion_radius)
      second = std::max(second, hyps[k].ncc);
  double plateau = 0;
  for (std::size_t i = 0; i < m.shifts.size(); ++i)
    if ((m.shifts[i].cast<double>() * top_cell - best.coarse_shift).norm() >=
        2 * cfg.exclusion_radius)
      plateau = std::max(plateau, m.ncc[i]);
  r.score = best.ncc;
  r.second_score = second;
  r.ambiguity = r.score > 0 ? r.second_score / r.score : 1.0;
  if (best.coarse_ncc > 0 && plateau / best.coarse_ncc > r.ambiguity) {
    r.ambiguity = plateau / best.coarse_ncc;
    r.second_score = plateau;
  }
  r.overlap = best.overlap;
}

// The winner as a motion of the moved source: rotate about the pivot, shift, and take z
// from the median height difference.
Eigen::Isometry3d winner_motion(const Hypothesis& best, const Eigen::Vector2d& pivot,
                                const Grids& g) {
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.linear() = Eigen::AngleAxisd(best.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d p3(pivot.x(), pivot.y(), 0);
  D.translation() = p3 - D.linear() * p3 + Eigen::Vector3d(best.dx, best.dy, 0);
  D.translation().z() = median_height_offset(g.t_raw, g.s_raw, D);
  return D;
}

// Why the answer is refused (too low a score, ambiguous, at the window's edge), or "".
std::string verdict(const CoarseResult& r, double top_cell, const CoarseConfig& cfg) {
  std::ostringstream why;
  if (r.score < cfg.min_score)
    why << "best NCC " << r.score << " < " << cfg.min_score;
  else if (r.ambiguity > cfg.max_ambiguity)
    why << "ambiguous: second peak " << r.second_score << " / best " << r.score << " = "
        << r.ambiguity << " > " << cfg.max_ambiguity;
  else if (cfg.reject_window_edge && r.shift > cfg.search_radius - top_cell)
    why << "answer at the edge of the search window (shift " << r.shift << " m, window "
        << cfg.search_radius << " m): the peak may lie outside";
  return why.str();
}

}  // namespace

CoarseResult heightfield_align(const PointCloud& target, const PointCloud& source,
                               const Eigen::Isometry3d& T_init, const CoarseConfig& cfg) {
  const auto t0 = std::chrono::steady_clock::now();
  CoarseResult r;
  r.method = CoarseMethod::kHeightfield;
  r.T_target_source = T_init;
  auto done = [&](const std::string& why) { return finish_coarse(r, why, T_init, t0); };
  if (!(cfg.cell_size > 0) || cfg.levels < 1 || cfg.levels > 8 || !(cfg.search_radius >= 0) ||
      !(cfg.yaw_range >= 0) || cfg.hypotheses < 1)
    return done(
        "bad settings (cell_size > 0, 1 <= levels <= 8, search_radius, yaw_range >= 0, "
        "hypotheses >= 1)");
  if (!T_init.matrix().allFinite()) return done("non-finite initial pose");
  Grids g;
  if (const std::string why = make_grids(target, source, T_init, cfg, g); !why.empty())
    return done(why);
  const Pivot pivot = source_pivot(g.sp, cfg.cell_size);
  const std::vector<Level> levels = make_levels(g, pivot.radius, cfg);
  const Level& top = levels.back();
  const double yaw_range = deg2rad(cfg.yaw_range);

  const CoarseMap map = coarse_search(top, g.sp, pivot.at, yaw_range, cfg);
  if (map.best.score.ncc <= -2) return done("no candidate overlaps enough (min_overlap)");
  const std::vector<Hypothesis> hyps =
      refined_hypotheses(map, levels, g.sp, pivot.at, yaw_range, cfg);
  if (hyps.empty()) return done("no candidate overlaps enough (min_overlap)");
  score_winner(hyps, map, top.cell, cfg, r);

  const Hypothesis& best = hyps.front();
  r.T_target_source = winner_motion(best, pivot.at, g) * T_init;
  r.shift = std::hypot(best.dx, best.dy);
  r.yaw = rad2deg(best.yaw);
  return done(verdict(r, top.cell, cfg));
}

}  // namespace slam
