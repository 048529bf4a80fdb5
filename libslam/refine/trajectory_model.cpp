#include "refine/trajectory_model.hpp"

#include <algorithm>
#include <cassert>

#include "core/pose.hpp"

namespace slam {
namespace {

Eigen::Vector2d xy(const NavSample& n) { return {n.x, n.y}; }
Eigen::Matrix2d rot(double a) {
  Eigen::Matrix2d R;
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return R;
}

}  // namespace

TrajectoryModel::TrajectoryModel(const std::vector<NavSample>& nav_dr, double knot_spacing)
    : nav_(nav_dr) {
  assert(nav_dr.size() >= 2 && knot_spacing > 0);
  const double t0 = nav_dr.front().time, t1 = nav_dr.back().time;
  const int intervals = std::max(1, static_cast<int>(std::ceil((t1 - t0) / knot_spacing - 1e-9)));
  for (int k = 0; k <= intervals; ++k)
    times_.push_back(k == intervals ? t1 : t0 + (t1 - t0) * k / intervals);
  for (double t : times_) nav_at_knot_.push_back(interpolate_nav(nav_, t));
  knot.resize(times_.size());
  velocity_bias.assign(times_.size(), {0.0, 0.0});
  for (std::size_t k = 0; k < times_.size(); ++k)
    knot[k] = {nav_at_knot_[k].x, nav_at_knot_[k].y, 0, 0};

  // Prefix sums of the DR increments weighted by the heading's cos / sin (mid-step heading).
  cum_cos_.assign(nav_.size(), Eigen::Vector2d::Zero());
  cum_sin_.assign(nav_.size(), Eigen::Vector2d::Zero());
  for (std::size_t i = 0; i + 1 < nav_.size(); ++i) {
    const Eigen::Vector2d d = xy(nav_[i + 1]) - xy(nav_[i]);
    const double h =
        deg2rad(interpolate_nav({nav_[i], nav_[i + 1]}, 0.5 * (nav_[i].time + nav_[i + 1].time))
                    .heading_deg);
    cum_cos_[i + 1] = cum_cos_[i] + std::cos(h) * d;
    cum_sin_[i + 1] = cum_sin_[i] + std::sin(h) * d;
  }

  // Each interval's DR increment, split at the nav samples inside it.
  intervals_.resize(times_.size() - 1);
  std::size_t j = 0;  // first nav sample after the interval's start
  for (std::size_t k = 0; k + 1 < times_.size(); ++k) {
    KnotInterval& iv = intervals_[k];
    iv.dt = times_[k + 1] - times_[k];
    std::vector<NavSample> seq{nav_at_knot_[k]};
    while (j < nav_.size() && nav_[j].time <= times_[k]) ++j;
    for (std::size_t i = j; i < nav_.size() && nav_[i].time < times_[k + 1]; ++i)
      seq.push_back(nav_[i]);
    seq.push_back(nav_at_knot_[k + 1]);
    for (std::size_t i = 0; i + 1 < seq.size(); ++i) {
      const Eigen::Vector2d d = xy(seq[i + 1]) - xy(seq[i]);
      const double h = deg2rad(
          interpolate_nav({seq[i], seq[i + 1]}, 0.5 * (seq[i].time + seq[i + 1].time)).heading_deg);
      iv.dp += d;
      iv.a_cos += std::cos(h) * d;
      iv.a_sin += std::sin(h) * d;
      iv.M += rot(heading_to_yaw(rad2deg(h))) * (seq[i + 1].time - seq[i].time);
    }
  }
}

void TrajectoryModel::cumulative_at(double t, Eigen::Vector2d& a_cos,
                                    Eigen::Vector2d& a_sin) const {
  const auto it = std::upper_bound(nav_.begin(), nav_.end(), t,
                                   [](double v, const NavSample& n) { return v < n.time; });
  const std::size_t i = std::clamp<std::size_t>(it - nav_.begin(), 1, nav_.size() - 1) - 1;
  const double span = nav_[i + 1].time - nav_[i].time;
  const double f = span > 0 ? std::clamp((t - nav_[i].time) / span, 0.0, 1.0) : 0.0;
  a_cos = cum_cos_[i] + f * (cum_cos_[i + 1] - cum_cos_[i]);
  a_sin = cum_sin_[i] + f * (cum_sin_[i + 1] - cum_sin_[i]);
}

KnotInterp TrajectoryModel::at(double t) const {
  t = std::clamp(t, times_.front(), times_.back());
  KnotInterp w;
  const auto it = std::upper_bound(times_.begin(), times_.end(), t);
  w.k = std::clamp(static_cast<int>(it - times_.begin()) - 1, 0, knots() - 2);
  w.u = std::clamp((t - times_[w.k]) / (times_[w.k + 1] - times_[w.k]), 0.0, 1.0);
  const NavSample n = interpolate_nav(nav_, t);
  w.d0 = xy(n) - xy(nav_at_knot_[w.k]);
  w.d1 = xy(n) - xy(nav_at_knot_[w.k + 1]);
  Eigen::Vector2d c, s, c0, s0, c1, s1;
  cumulative_at(t, c, s);
  cumulative_at(times_[w.k], c0, s0);
  cumulative_at(times_[w.k + 1], c1, s1);
  w.a0_cos = c - c0, w.a0_sin = s - s0;
  w.a1_cos = c - c1, w.a1_sin = s - s1;
  w.yaw_dr = heading_to_yaw(n.heading_deg);
  w.z_dr = -n.depth;
  w.cos_h = std::cos(deg2rad(n.heading_deg));
  w.sin_h = std::sin(deg2rad(n.heading_deg));
  return w;
}

void TrajectoryModel::initialise(const std::vector<NavSample>& nav_init) {
  for (int k = 0; k < knots(); ++k) {
    const NavSample& d = nav_at_knot_[k];
    const NavSample c = interpolate_nav(nav_init, times_[k]);
    knot[k] = {c.x, c.y, d.depth - c.depth,
               wrap_angle(heading_to_yaw(c.heading_deg) - heading_to_yaw(d.heading_deg))};
  }
}

Eigen::Vector3d TrajectoryModel::place(const KnotInterp& w, const Eigen::Vector3d& q) const {
  Eigen::Vector3d p;
  place_point(w, knot[w.k].data(), knot[w.k + 1].data(), deviation.data(), q, p.data());
  return p;
}

NavSample TrajectoryModel::nav_at(double t) const {
  const KnotInterp w = at(t);
  NavSample n = interpolate_nav(nav_, std::clamp(t, times_.front(), times_.back()));
  const Eigen::Vector3d p = place(w, Eigen::Vector3d::Zero());
  const double beta = (1 - w.u) * knot[w.k][3] + w.u * knot[w.k + 1][3] + deviation[0] * w.cos_h +
                      deviation[1] * w.sin_h;
  const bool surface = n.depth == 0 && std::abs(p.z()) < 1e-9;
  n.time = t;
  n.x = p.x();
  n.y = p.y();
  n.depth = surface ? 0.0 : -p.z();
  n.heading_deg = yaw_to_heading(w.yaw_dr + beta);
  return n;
}

}  // namespace slam
