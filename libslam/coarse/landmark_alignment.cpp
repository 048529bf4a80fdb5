#include "coarse/landmark_alignment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "coarse/landmarks.hpp"
#include "core/pose.hpp"

namespace slam {
namespace {

struct Rigid2 {
  double yaw = 0;
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  Eigen::Vector2d apply(const Eigen::Vector2d& p) const { return Eigen::Rotation2Dd(yaw) * p + t; }
};

// Least-squares 2-D rigid fit of dst ~ R src + t.
Rigid2 fit(const std::vector<Eigen::Vector2d>& src, const std::vector<Eigen::Vector2d>& dst) {
  Eigen::Vector2d ms = Eigen::Vector2d::Zero(), md = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < src.size(); ++i) ms += src[i], md += dst[i];
  ms /= static_cast<double>(src.size()), md /= static_cast<double>(src.size());
  double sc = 0, ss = 0;
  for (std::size_t i = 0; i < src.size(); ++i) {
    const Eigen::Vector2d a = src[i] - ms, b = dst[i] - md;
    sc += a.dot(b);
    ss += a.x() * b.y() - a.y() * b.x();
  }
  Rigid2 r;
  r.yaw = std::atan2(ss, sc);
  r.t = md - Eigen::Rotation2Dd(r.yaw) * ms;
  return r;
}

bool similar(const Landmark& a, const Landmark& b) {
  if (a.sign != b.sign) return false;
  const double ar = std::max(a.area, b.area) / std::max(1e-9, std::min(a.area, b.area));
  const double pr = std::max(a.peak, b.peak) / std::max(1e-9, std::min(a.peak, b.peak));
  return ar < 2.5 && pr < 2.0;
}

// Inlier matches (source index -> target index) of hypothesis h, each target used once.
std::vector<std::pair<int, int>> inliers(const std::vector<Landmark>& t,
                                         const std::vector<Landmark>& s, const Rigid2& h,
                                         double tol) {
  std::vector<std::pair<int, int>> m;
  std::vector<char> used(t.size(), 0);
  for (std::size_t j = 0; j < s.size(); ++j) {
    const Eigen::Vector2d q = h.apply(s[j].centroid);
    int best = -1;
    double bd = tol;
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (used[i] || t[i].sign != s[j].sign) continue;
      const double d = (t[i].centroid - q).norm();
      if (d < bd) bd = d, best = static_cast<int>(i);
    }
    if (best >= 0) used[best] = 1, m.emplace_back(static_cast<int>(j), best);
  }
  return m;
}

std::vector<Landmark> usable(std::vector<Landmark> v) {
  // Truncated objects and elongated ones (pipeline pieces: their centroid slides along
  // the axis with the cut) give no reliable centroid.
  v.erase(std::remove_if(v.begin(), v.end(),
                         [](const Landmark& l) { return l.truncated || l.elongation > 3; }),
          v.end());
  return v;
}

// A hypothesis: the fit to two candidate pairs, with its inliers' count and residual.
struct Hyp {
  Rigid2 h;
  int n = 0;
  double rss = 0;  // [m^2] sum of squared inlier centroid distances
};

// Candidate pairs (target i, source j): similar objects within the search window.
std::vector<std::pair<int, int>> candidate_pairs(const std::vector<Landmark>& lt,
                                                 const std::vector<Landmark>& ls,
                                                 const CoarseConfig& cfg) {
  const double tol = cfg.landmark_match_distance;
  std::vector<std::pair<int, int>> cand;
  for (std::size_t j = 0; j < ls.size(); ++j)
    for (std::size_t i = 0; i < lt.size(); ++i)
      if (similar(lt[i], ls[j]) &&
          (lt[i].centroid - ls[j].centroid).norm() <= cfg.search_radius + tol)
        cand.emplace_back(static_cast<int>(i), static_cast<int>(j));
  return cand;
}

// Every two candidate pairs of congruent spacing give a hypothesis; kept if within the yaw
// and shift window (the shift measured at `pivot`) and with at least two inliers.
std::vector<Hyp> pair_hypotheses(const std::vector<Landmark>& lt, const std::vector<Landmark>& ls,
                                 const std::vector<std::pair<int, int>>& cand,
                                 const Eigen::Vector2d& pivot, const CoarseConfig& cfg) {
  const double tol = cfg.landmark_match_distance;
  const double yaw_range = deg2rad(cfg.yaw_range);
  std::vector<Hyp> hyps;
  for (std::size_t a = 0; a < cand.size(); ++a)
    for (std::size_t b = a + 1; b < cand.size(); ++b) {
      const auto [ta, sa] = cand[a];
      const auto [tb, sb] = cand[b];
      if (ta == tb || sa == sb) continue;
      const Eigen::Vector2d dt = lt[tb].centroid - lt[ta].centroid,
                            ds = ls[sb].centroid - ls[sa].centroid;
      if (ds.norm() < 4 * tol || std::abs(dt.norm() - ds.norm()) > 2 * tol) continue;
      const Rigid2 h = fit({ls[sa].centroid, ls[sb].centroid}, {lt[ta].centroid, lt[tb].centroid});
      if (std::abs(wrap_angle(h.yaw)) > yaw_range) continue;
      if ((h.apply(pivot) - pivot).norm() > cfg.search_radius) continue;
      const auto m = inliers(lt, ls, h, tol);
      if (static_cast<int>(m.size()) < 2) continue;
      Hyp y;
      y.h = h;
      y.n = static_cast<int>(m.size());
      for (const auto& [j, i] : m)
        y.rss += (lt[i].centroid - h.apply(ls[j].centroid)).squaredNorm();
      hyps.push_back(y);
    }
  return hyps;
}

// The fit refined on its inliers (twice: the refined fit may gather more); `m` the last
// inliers.
Rigid2 refit(const std::vector<Landmark>& lt, const std::vector<Landmark>& ls, Rigid2 h, double tol,
             std::vector<std::pair<int, int>>& m) {
  for (int it = 0; it < 2; ++it) {
    m = inliers(lt, ls, h, tol);
    std::vector<Eigen::Vector2d> s2, t2;
    for (const auto& [j, i] : m) s2.push_back(ls[j].centroid), t2.push_back(lt[i].centroid);
    h = fit(s2, t2);
  }
  return h;
}

// The best hypothesis (most inliers, then the smallest residual), and the most inliers of
// any at least `exclusion` [m] away from it (moving the pivot).
std::pair<Hyp, int> best_and_second(const std::vector<Hyp>& hyps, const Eigen::Vector2d& pivot,
                                    double exclusion) {
  const auto better = [](const Hyp& x, const Hyp& y) {
    return x.n > y.n || (x.n == y.n && x.rss < y.rss);
  };
  const Hyp best = *std::min_element(hyps.begin(), hyps.end(), better);
  int second = 0;
  for (const Hyp& y : hyps)
    if ((y.h.apply(pivot) - best.h.apply(pivot)).norm() >= exclusion)
      second = std::max(second, y.n);
  return {best, second};
}

// The 2-D fit as a motion of the moved source, z from the median height difference.
Eigen::Isometry3d motion(const Rigid2& h, const HeightGrid& tg, const HeightGrid& sg) {
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.linear() = Eigen::AngleAxisd(h.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  D.translation().head<2>() = h.t;
  D.translation().z() = median_height_offset(tg, sg, D);
  return D;
}

}  // namespace

CoarseResult landmark_align(const PointCloud& target, const PointCloud& source,
                            const Eigen::Isometry3d& T_init, const CoarseConfig& cfg) {
  const auto t0 = std::chrono::steady_clock::now();
  CoarseResult r;
  r.method = CoarseMethod::kLandmark;
  r.T_target_source = T_init;
  auto done = [&](const std::string& why) { return finish_coarse(r, why, T_init, t0); };
  if (!(cfg.cell_size > 0) || !(cfg.ground_window > cfg.cell_size) || cfg.min_landmark_matches < 2)
    return done(
        "bad settings (cell_size > 0, ground_window > cell_size, min_landmark_matches >= 2)");
  if (!T_init.matrix().allFinite()) return done("non-finite initial pose");
  std::vector<Eigen::Vector3d> src;
  src.reserve(source.size());
  for (const auto& p : source.points) src.push_back(T_init * p);
  const HeightGrid tg = make_height_grid(target.points, cfg.cell_size);
  const HeightGrid sg = make_height_grid(src, cfg.cell_size);
  if (tg.count_valid() < 50 || sg.count_valid() < 50)
    return done("too few finite points for a height grid");
  const std::vector<Landmark> lt = usable(
      segment_landmarks(tg, cfg.ground_window, cfg.landmark_min_height, cfg.landmark_min_area));
  const std::vector<Landmark> ls = usable(
      segment_landmarks(sg, cfg.ground_window, cfg.landmark_min_height, cfg.landmark_min_area));
  r.landmarks_target = static_cast<int>(lt.size());
  r.landmarks_source = static_cast<int>(ls.size());
  const int need = cfg.min_landmark_matches;
  if (static_cast<int>(std::min(lt.size(), ls.size())) < need) {
    std::ostringstream why;
    why << "too few whole landmarks (target " << lt.size() << ", source " << ls.size() << ", need "
        << need << ")";
    return done(why.str());
  }

  // Hypotheses from pairs of matches; the most inliers (then the smallest residual) wins,
  // the most inliers of one at least exclusion_radius away measures the ambiguity.
  const std::vector<std::pair<int, int>> cand = candidate_pairs(lt, ls, cfg);
  Eigen::Vector2d pivot = Eigen::Vector2d::Zero();
  for (const auto& l : ls) pivot += l.centroid;
  pivot /= static_cast<double>(ls.size());
  const std::vector<Hyp> hyps = pair_hypotheses(lt, ls, cand, pivot, cfg);
  if (hyps.empty()) return done("no consistent landmark hypothesis");
  const auto [best, second] = best_and_second(hyps, pivot, cfg.exclusion_radius);
  std::vector<std::pair<int, int>> m;
  const Rigid2 h = refit(lt, ls, best.h, cfg.landmark_match_distance, m);

  r.score = static_cast<double>(m.size());
  r.second_score = second;
  r.ambiguity = r.second_score / r.score;
  r.T_target_source = motion(h, tg, sg) * T_init;
  r.shift = (h.apply(pivot) - pivot).norm();
  r.yaw = rad2deg(h.yaw);
  r.overlap = 0;
  std::ostringstream why;
  if (static_cast<int>(m.size()) < need)
    why << "only " << m.size() << " landmark matches (need " << need << ")";
  else if (r.ambiguity > cfg.landmark_max_ambiguity)
    why << "ambiguous: " << second << " matches elsewhere vs " << m.size();
  return done(why.str());
}

}  // namespace slam
