#include "mapping/nav_correction.hpp"

#include <cmath>

#include "core/pose.hpp"

namespace slam {
namespace {

Eigen::Isometry3d correction(const SubmapCorrection& c) {
  return c.T_world_submap_opt * c.T_world_submap_dr.inverse();
}

double yaw_of(const Eigen::Isometry3d& T) { return pose_vector(T)[5]; }

Eigen::Isometry3d dr_pose(const NavSample& n) {
  return make_pose(n.x, n.y, -n.depth, deg2rad(n.roll_deg), deg2rad(n.pitch_deg),
                   heading_to_yaw(n.heading_deg));
}

// Linear blend of two poses in (x, y, z, roll, pitch, yaw).
Eigen::Isometry3d blend(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B, double u) {
  const Vector6d a = pose_vector(A), b = pose_vector(B);
  Vector6d v = a + u * (b - a);
  for (int k = 3; k < 6; ++k) v[k] = a[k] + u * wrap_angle(b[k] - a[k]);
  return make_pose(v[0], v[1], v[2], v[3], v[4], v[5]);
}

void store(const Eigen::Isometry3d& T, const NavSample& n, NavSample& out) {
  const Vector6d v = pose_vector(T);
  out.x = v[0];
  out.y = v[1];
  out.depth = n.depth == 0 && std::abs(v[2]) < 1e-9 ? 0.0 : -v[2];
  out.roll_deg = rad2deg(v[3]);
  out.pitch_deg = rad2deg(v[4]);
  out.heading_deg = yaw_to_heading(v[5]);
}

// The correction of the DR pose T_dr of time t inside submap k's span (or before the first /
// after the last): C_k, blended with the neighbour's towards that neighbour's anchor across a
// boundary with no transit. The blend is of the two corrected poses at the vehicle (a blend
// of the corrections themselves would rotate about the world origin, kilometres away).
Eigen::Isometry3d in_span(const std::vector<SubmapCorrection>& cs, std::size_t k, double t,
                          const Eigen::Isometry3d& T_dr) {
  const SubmapCorrection& c = cs[k];
  std::size_t j = k;
  if (t > c.t_anchor && k + 1 < cs.size() && cs[k + 1].continues_previous) j = k + 1;
  if (t < c.t_anchor && k > 0 && c.continues_previous) j = k - 1;
  if (j == k || cs[j].t_anchor == c.t_anchor) return correction(c);
  const double u = (t - c.t_anchor) / (cs[j].t_anchor - c.t_anchor);
  return blend(correction(c) * T_dr, correction(cs[j]) * T_dr, u) * T_dr.inverse();
}

double deviation(const DeadReckoningTerms& g, double yaw) {
  return g.deviation_cos * std::cos(yaw) + g.deviation_sin * std::sin(yaw);
}

// Samples a+1 .. b-1 lie between the end of submap A (sample a, inside it) and the start of
// submap B (sample b). The two corrected poses at a and b are fixed; in between the DR
// increments are re-integrated with the yaw correction delta(t) = -eps(yaw_dr(t)) + beta(t),
// beta blended in time from its value at a to that at b, and the misclosure at b is spread
// linearly in time. Roll and pitch come from the blend of the two corrected DR poses.
void reconstruct_transit(const std::vector<NavSample>& nav, std::size_t a, std::size_t b,
                         const Eigen::Isometry3d& CA, const Eigen::Isometry3d& CB,
                         const DeadReckoningTerms& g, std::vector<NavSample>& out) {
  const double ta = nav[a].time, tb = nav[b].time;
  const double yaw_a = heading_to_yaw(nav[a].heading_deg),
               yaw_b = heading_to_yaw(nav[b].heading_deg);
  const double beta_a = yaw_of(CA) + deviation(g, yaw_a);
  const double beta_b = beta_a + wrap_angle(yaw_of(CB) + deviation(g, yaw_b) - beta_a);
  const Eigen::Vector3d qa = CA * dr_pose(nav[a]).translation();
  const Eigen::Vector3d qb = CB * dr_pose(nav[b]).translation();
  std::vector<Eigen::Vector3d> q(b - a + 1);
  std::vector<double> delta(b - a + 1, 0.0);
  q[0] = qa;
  for (std::size_t i = a + 1; i <= b; ++i) {
    const double u = (nav[i].time - ta) / (tb - ta);
    const double yaw = heading_to_yaw(nav[i].heading_deg);
    const double d = (1 - u) * beta_a + u * beta_b - deviation(g, yaw);
    delta[i - a] = d;
    const double dx = (nav[i].x - nav[i - 1].x) / (1 + g.scale_error);
    const double dy = (nav[i].y - nav[i - 1].y) / (1 + g.scale_error);
    const double dz = -(nav[i].depth - nav[i - 1].depth);
    q[i - a] = q[i - a - 1] + Eigen::Vector3d(std::cos(d) * dx - std::sin(d) * dy,
                                              std::sin(d) * dx + std::cos(d) * dy, dz);
  }
  const Eigen::Vector3d misclosure = qb - q.back();
  for (std::size_t i = a + 1; i < b; ++i) {
    const double u = (nav[i].time - ta) / (tb - ta);
    const Eigen::Isometry3d T_dr = dr_pose(nav[i]);
    Vector6d v = pose_vector(blend(CA * T_dr, CB * T_dr, u));
    v.head<3>() = q[i - a] + u * misclosure;
    v[5] = wrap_angle(heading_to_yaw(nav[i].heading_deg) + delta[i - a]);
    store(make_pose(v[0], v[1], v[2], v[3], v[4], v[5]), nav[i], out[i]);
  }
}

}  // namespace

std::vector<NavSample> correct_navigation(const std::vector<NavSample>& nav,
                                          const std::vector<SubmapCorrection>& cs,
                                          const DeadReckoningTerms& terms) {
  std::vector<NavSample> out = nav;
  if (cs.empty()) return out;
  std::size_t k = 0;  // first correction with t_end >= t
  for (std::size_t i = 0; i < nav.size(); ++i) {
    const double t = nav[i].time;
    while (k < cs.size() && cs[k].t_end < t) ++k;
    const Eigen::Isometry3d T_dr = dr_pose(nav[i]);
    if (k == cs.size()) {
      store(correction(cs.back()) * T_dr, nav[i], out[i]);
    } else if (t >= cs[k].t_begin || k == 0) {
      store(in_span(cs, k, t, T_dr) * T_dr, nav[i], out[i]);
    } else {
      // A transit: the first sample at or after the next submap's start closes it.
      std::size_t b = i;
      while (b < nav.size() && nav[b].time < cs[k].t_begin) ++b;
      const bool closed = i > 0 && nav[i - 1].time >= cs[k - 1].t_begin && b < nav.size();
      if (closed) {
        reconstruct_transit(nav, i - 1, b, in_span(cs, k - 1, nav[i - 1].time, dr_pose(nav[i - 1])),
                            in_span(cs, k, nav[b].time, dr_pose(nav[b])), terms, out);
      } else {
        // No sample of the two submaps to hold on to: the two corrected poses, blended.
        // (A blend of the corrections themselves would rotate about the world origin.)
        for (std::size_t j = i; j < b; ++j) {
          const double u = (nav[j].time - cs[k - 1].t_end) / (cs[k].t_begin - cs[k - 1].t_end);
          const Eigen::Isometry3d T = dr_pose(nav[j]);
          store(blend(correction(cs[k - 1]) * T, correction(cs[k]) * T, u), nav[j], out[j]);
        }
      }
      i = b - 1;  // the loop goes on at b, inside submap k (or past the end)
    }
  }
  return out;
}

}  // namespace slam
