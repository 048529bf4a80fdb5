#include "eval/trajectory_error.hpp"

#include <cassert>
#include <cmath>

namespace slam {

TrajectoryError trajectory_error(const std::vector<Eigen::Vector3d>& est,
                                 const std::vector<Eigen::Vector3d>& truth) {
  assert(est.size() == truth.size());
  TrajectoryError r;
  r.count = static_cast<int>(est.size());
  if (est.empty()) return r;
  Eigen::Vector3d me = Eigen::Vector3d::Zero(), mt = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < est.size(); ++i) me += est[i], mt += truth[i];
  me /= static_cast<double>(est.size());
  mt /= static_cast<double>(est.size());
  // Rotation about z maximising alignment: angle = atan2(sum cross, sum dot) in x, y.
  double sdot = 0, scross = 0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const Eigen::Vector2d a = (est[i] - me).head<2>(), b = (truth[i] - mt).head<2>();
    sdot += a.dot(b);
    scross += a.x() * b.y() - a.y() * b.x();
  }
  const double th = std::atan2(scross, sdot), c = std::cos(th), s = std::sin(th);
  double ss = 0, ssu = 0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    const Eigen::Vector3d d = est[i] - me;
    const Eigen::Vector3d aligned(c * d.x() - s * d.y() + mt.x(), s * d.x() + c * d.y() + mt.y(),
                                  d.z() + mt.z());
    const double e2 = (aligned - truth[i]).squaredNorm();
    ss += e2;
    ssu += (est[i] - truth[i]).squaredNorm();
    r.ate_max = std::max(r.ate_max, std::sqrt(e2));
  }
  r.ate_rms = std::sqrt(ss / est.size());
  r.ate_rms_unaligned = std::sqrt(ssu / est.size());
  return r;
}

TrajectoryError nav_trajectory_error(const std::vector<NavSample>& nav,
                                     const std::vector<NavSample>& truth) {
  std::vector<Eigen::Vector3d> a, b;
  a.reserve(nav.size());
  b.reserve(truth.size());
  for (std::size_t i = 0; i < nav.size(); ++i) {
    a.emplace_back(nav[i].x, nav[i].y, -nav[i].depth);
    b.emplace_back(truth[i].x, truth[i].y, -truth[i].depth);
  }
  return trajectory_error(a, b);
}

}  // namespace slam
