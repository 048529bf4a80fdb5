#include "mapping/nav_correction.hpp"

#include "core/pose.hpp"

namespace slam {
namespace {

Eigen::Isometry3d correction(const SubmapCorrection& c) {
  return c.T_world_submap_opt * c.T_world_submap_dr.inverse();
}

// Linear blend of two poses in (x, y, z, roll, pitch, yaw).
Eigen::Isometry3d blend(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B, double u) {
  const Vector6d a = pose_vector(A), b = pose_vector(B);
  Vector6d v = a + u * (b - a);
  for (int k = 3; k < 6; ++k) v[k] = a[k] + u * wrap_angle(b[k] - a[k]);
  return make_pose(v[0], v[1], v[2], v[3], v[4], v[5]);
}

}  // namespace

std::vector<NavSample> correct_navigation(const std::vector<NavSample>& nav,
                                          const std::vector<SubmapCorrection>& cs) {
  std::vector<NavSample> out = nav;
  if (cs.empty()) return out;
  std::size_t k = 0;  // first correction with t_end >= t
  for (std::size_t i = 0; i < nav.size(); ++i) {
    const double t = nav[i].time;
    while (k < cs.size() && cs[k].t_end < t) ++k;
    const NavSample& n = nav[i];
    const Eigen::Isometry3d T_dr = make_pose(n.x, n.y, -n.depth, deg2rad(n.roll_deg),
                                             deg2rad(n.pitch_deg), heading_to_yaw(n.heading_deg));
    Eigen::Isometry3d T;
    if (k == cs.size())
      T = correction(cs.back()) * T_dr;
    else if (t >= cs[k].t_begin || k == 0)
      T = correction(cs[k]) * T_dr;
    else {
      // The two corrections applied to this sample, blended: a blend of the corrections
      // themselves would rotate about the world origin, hundreds of metres away.
      const double u = (t - cs[k - 1].t_end) / (cs[k].t_begin - cs[k - 1].t_end);
      T = blend(correction(cs[k - 1]) * T_dr, correction(cs[k]) * T_dr, u);
    }
    const Vector6d v = pose_vector(T);
    out[i].x = v[0];
    out[i].y = v[1];
    out[i].depth = n.depth == 0 && std::abs(v[2]) < 1e-9 ? 0.0 : -v[2];
    out[i].roll_deg = rad2deg(v[3]);
    out[i].pitch_deg = rad2deg(v[4]);
    out[i].heading_deg = yaw_to_heading(v[5]);
  }
  return out;
}

}  // namespace slam
