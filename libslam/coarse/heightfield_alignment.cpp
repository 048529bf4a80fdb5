#include "coarse/heightfield_alignment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "coarse/height_grid.hpp"
#include "core/pose.hpp"
#include "registration/parallel.hpp"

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

// Scores every yaw in `yaws` x every shift in `shifts`; per yaw the best, and optionally
// the max-over-yaw score map over the shifts.
Candidate search(const HeightGrid& t, const std::vector<Eigen::Vector3d>& src_pts,
                 const Eigen::Vector2d& pivot, const std::vector<double>& yaws,
                 const std::vector<Eigen::Vector2i>& shifts, double min_overlap, int threads,
                 std::vector<double>* best_map, std::vector<Candidate>* per_yaw_out) {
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
    for (const auto& m : maps)
      for (std::size_t i = 0; i < m.size(); ++i) (*best_map)[i] = std::max((*best_map)[i], m[i]);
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

}  // namespace

CoarseResult heightfield_align(const PointCloud& target, const PointCloud& source,
                               const Eigen::Isometry3d& T_init, const CoarseConfig& cfg) {
  const auto t0 = std::chrono::steady_clock::now();
  CoarseResult r;
  r.method = "heightfield";
  r.T_target_source = T_init;
  auto done = [&](const std::string& why) { return finish_coarse(r, why, T_init, t0); };
  if (!(cfg.cell_size > 0) || cfg.levels < 1 || cfg.levels > 8 || !(cfg.search_radius >= 0) ||
      !(cfg.yaw_range >= 0))
    return done("bad settings (cell_size > 0, 1 <= levels <= 8, search_radius, yaw_range >= 0)");
  if (!T_init.matrix().allFinite()) return done("non-finite initial pose");
  std::vector<Eigen::Vector3d> src;
  src.reserve(source.size());
  for (const auto& p : source.points) src.push_back(T_init * p);
  HeightGrid tf = make_height_grid(target.points, cfg.cell_size);
  HeightGrid sf = make_height_grid(src, cfg.cell_size);
  if (tf.count_valid() < 50 || sf.count_valid() < 50)
    return done("too few finite points for a height grid (target " +
                std::to_string(tf.count_valid()) + ", source " + std::to_string(sf.count_valid()) +
                " cells)");
  const HeightGrid t_raw = tf, s_raw = sf;
  const double relief = std::min(remove_plane(tf), remove_plane(sf));
  if (relief < cfg.min_relief) {
    std::ostringstream why;
    why << "featureless seabed (detrended relief " << relief << " m < " << cfg.min_relief << " m)";
    return done(why.str());
  }
  const std::vector<Eigen::Vector3d> sp = grid_points(sf), tp = grid_points(tf);
  Eigen::Vector2d pivot = Eigen::Vector2d::Zero();
  for (const auto& p : sp) pivot += p.head<2>();
  pivot /= static_cast<double>(sp.size());
  double radius = 0;
  for (const auto& p : sp) radius = std::max(radius, (p.head<2>() - pivot).norm());
  radius = std::max(radius, cfg.cell_size);

  const double yaw_range = deg2rad(cfg.yaw_range);
  Candidate best;
  double best_dx = 0, best_dy = 0;  // [m] of the current best
  for (int level = cfg.levels - 1; level >= 0; --level) {
    const double cell = cfg.cell_size * std::pow(2.0, level);
    const HeightGrid tg = level == 0 ? tf : make_height_grid(tp, cell);
    const double step = std::atan2(cell, radius);
    std::vector<double> yaws;
    std::vector<Eigen::Vector2i> shifts;
    const bool coarsest = level == cfg.levels - 1;
    if (coarsest) {
      const int ny = std::min(360, static_cast<int>(std::floor(yaw_range / step)));
      for (int k = -ny; k <= ny; ++k) yaws.push_back(k * step);
      const int rs = static_cast<int>(std::ceil(cfg.search_radius / cell));
      for (int sy = -rs; sy <= rs; ++sy)
        for (int sx = -rs; sx <= rs; ++sx)
          if (std::hypot(sx, sy) * cell <= cfg.search_radius + 1e-9) shifts.emplace_back(sx, sy);
    } else {
      for (int k = -2; k <= 2; ++k)
        if (std::abs(best.yaw + k * step) <= yaw_range + 1e-12) yaws.push_back(best.yaw + k * step);
      const int cx = static_cast<int>(std::lround(best_dx / cell)), cy = static_cast<int>(std::lround(best_dy / cell));
      for (int sy = cy - 3; sy <= cy + 3; ++sy)
        for (int sx = cx - 3; sx <= cx + 3; ++sx) shifts.emplace_back(sx, sy);
    }
    std::vector<double> map;
    std::vector<Candidate> per_yaw;
    const Candidate c = search(tg, sp, pivot, yaws, shifts, cfg.min_overlap, cfg.num_threads,
                               coarsest ? &map : nullptr, level == 0 ? &per_yaw : nullptr);
    if (c.score.ncc <= -2) return done("no candidate overlaps enough (min_overlap)");
    if (coarsest) {
      // Ambiguity: best other local maximum of the max-over-yaw map outside the exclusion radius.
      const int rs = static_cast<int>(std::ceil(cfg.search_radius / cell));
      const int w = 2 * rs + 1;
      std::vector<int> at(static_cast<std::size_t>(w) * w, -1);
      for (std::size_t i = 0; i < shifts.size(); ++i)
        at[(shifts[i].y() + rs) * w + shifts[i].x() + rs] = static_cast<int>(i);
      double second = -2;
      for (std::size_t i = 0; i < shifts.size(); ++i) {
        if (map[i] <= -2) continue;
        if (std::hypot(shifts[i].x() - c.sx, shifts[i].y() - c.sy) * cell < cfg.exclusion_radius) continue;
        bool is_max = true;
        for (int dy = -1; dy <= 1 && is_max; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = shifts[i].x() + dx + rs, y = shifts[i].y() + dy + rs;
            if (dx == 0 && dy == 0) continue;
            // A maximum needs all 8 neighbours inside the window and scored: a score
            // still rising at the window's edge or into too-small overlaps is no peak.
            const int j = x < 0 || y < 0 || x >= w || y >= w ? -1 : at[y * w + x];
            if (j < 0 || map[j] <= -2 || map[j] > map[i]) { is_max = false; break; }
          }
        if (is_max) second = std::max(second, map[i]);
      }
      r.score = c.score.ncc;
      // No other peak at all means too few shifts could be scored to judge: ambiguous.
      r.second_score = second <= -2 ? r.score : std::max(0.0, second);
      r.ambiguity = r.score > 0 ? r.second_score / r.score : 1.0;
    }
    best = c;
    best_dx = c.sx * cell, best_dy = c.sy * cell;
    if (level == 0) {
      // Sub-cell refinement: parabolas through the neighbouring shifts and yaws.
      const int min_cells = 20;
      const std::vector<Cell> cells = bin_rotated(sp, pivot, c.yaw, tg);
      const double sxm = ncc(tg, cells, c.sx - 1, c.sy, min_cells).ncc, sxp = ncc(tg, cells, c.sx + 1, c.sy, min_cells).ncc;
      const double sym = ncc(tg, cells, c.sx, c.sy - 1, min_cells).ncc, syp = ncc(tg, cells, c.sx, c.sy + 1, min_cells).ncc;
      best_dx = (c.sx + parabola_peak(sxm, c.score.ncc, sxp)) * cell;
      best_dy = (c.sy + parabola_peak(sym, c.score.ncc, syp)) * cell;
      for (std::size_t k = 1; k + 1 < per_yaw.size(); ++k)
        if (per_yaw[k].yaw == c.yaw)
          best.yaw = c.yaw + step * parabola_peak(per_yaw[k - 1].score.ncc, c.score.ncc,
                                                   per_yaw[k + 1].score.ncc);
      r.overlap = static_cast<double>(c.score.n) / std::max<std::size_t>(1, cells.size());
    }
  }
  // Result: rotate about the pivot, shift, and take z from the median height difference.
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.linear() = Eigen::AngleAxisd(best.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d p3(pivot.x(), pivot.y(), 0);
  D.translation() = p3 - D.linear() * p3 + Eigen::Vector3d(best_dx, best_dy, 0);
  D.translation().z() = median_height_offset(t_raw, s_raw, D);
  r.T_target_source = D * T_init;
  r.shift = std::hypot(best_dx, best_dy);
  r.yaw = rad2deg(best.yaw);
  std::ostringstream why;
  if (r.score < cfg.min_score)
    why << "best NCC " << r.score << " < " << cfg.min_score;
  else if (r.ambiguity > cfg.max_ambiguity)
    why << "ambiguous: second peak " << r.second_score << " / best " << r.score << " = "
        << r.ambiguity << " > " << cfg.max_ambiguity;
  return done(why.str());
}

}  // namespace slam
