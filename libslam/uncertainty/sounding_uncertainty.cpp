#include "uncertainty/sounding_uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "uncertainty/horizontal_95.hpp"

namespace slam {
namespace {

// The beams of each ping of a span that carry the sonar's own detection uncertainty (.kmall),
// sorted across track, to find the beam a sounding came from: the one whose vehicle-frame
// point is nearest to it (the sounding is that point, up to the centimetres a smoothing
// filter may have moved it; farther than max_distance counts as not found).
class DetectionBeams {
 public:
  DetectionBeams(const Survey& survey, std::size_t first, std::size_t last)
      : survey_(survey), first_(first), beams_(last - first + 1), built_(last - first + 1, false) {}

  const Beam* nearest(std::size_t ping, const Eigen::Vector3d& p_vehicle) {
    const std::size_t k = ping - first_;
    if (!built_[k]) build(k);
    const auto& v = beams_[k];
    if (v.empty()) return nullptr;
    const auto at =
        std::lower_bound(v.begin(), v.end(), std::make_pair(p_vehicle.y(), 0),
                         [](const auto& a, const auto& b) { return a.first < b.first; });
    const std::ptrdiff_t mid = at - v.begin();
    const Beam* best = nullptr;
    double best_d2 = kMaxDistance * kMaxDistance;
    const auto lo = std::max<std::ptrdiff_t>(0, mid - 3);
    const auto hi = std::min<std::ptrdiff_t>(static_cast<std::ptrdiff_t>(v.size()), mid + 3);
    for (std::ptrdiff_t i = lo; i < hi; ++i) {
      const Beam& b = survey_.pings[ping].beams[v[i].second];
      const double d2 = (beam_point(b) - p_vehicle).squaredNorm();
      if (d2 < best_d2) best_d2 = d2, best = &b;
    }
    return best;
  }

 private:
  static constexpr double kMaxDistance = 0.5;  // [m]
  void build(std::size_t k) {
    built_[k] = true;
    const std::vector<Beam>& beams = survey_.pings[first_ + k].beams;
    for (std::size_t i = 0; i < beams.size(); ++i)
      if (beams[i].sigma_vertical > 0)
        beams_[k].emplace_back(beam_point(beams[i]).y(), static_cast<int>(i));
    std::sort(beams_[k].begin(), beams_[k].end());
  }
  const Survey& survey_;
  std::size_t first_;
  std::vector<std::vector<std::pair<double, int>>> beams_;
  std::vector<bool> built_;
};

}  // namespace

Eigen::Matrix3d sound_speed_covariance(const Eigen::Vector3d& p, const UncertaintyConfig& c) {
  // Beam in the across-track plane: p = (along, -R sin(theta), -R cos(theta)).
  const double R = std::hypot(p.y(), p.z());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  if (!(R > 0)) return C;
  const Eigen::Vector3d u(0, p.y() / R, p.z() / R);   // along the beam
  const Eigen::Vector3d g(0, -u.z() * R, u.y() * R);  // d p / d theta
  const double cos_theta = std::max(0.05, std::abs(u.z()));
  const double tan_theta = std::sqrt(std::max(0.0, 1 - cos_theta * cos_theta)) / cos_theta;
  const double s_range = R * c.sound_speed_sigma / c.sound_speed;                  // [m]
  const double s_angle = tan_theta * c.surface_sound_speed_sigma / c.sound_speed;  // [rad]
  C += s_range * s_range * u * u.transpose() + s_angle * s_angle * g * g.transpose();
  return C;
}

SoundingUncertainty sounding_uncertainty(const Submap& m, const Survey& survey,
                                         const Eigen::Isometry3d& T_world_submap,
                                         const Matrix6d& pose_cov, const PointNoiseConfig& sonar,
                                         const UncertaintyConfig& c) {
  const std::size_t n = m.cloud.size();
  if (m.ping_of_point.size() != n)
    throw InputError("submap " + std::to_string(m.span.id) +
                     ": the ping of every sounding is needed for its uncertainty");
  const SubmapPingFrames frames = submap_ping_frames(m, survey, survey.nav);
  const std::size_t first = m.span.first_ping, last = m.span.last_ping;
  const Eigen::Matrix3d R_ws = T_world_submap.linear();
  double var_z_extra = c.water_level_sigma * c.water_level_sigma;  // common vertical terms
  const double var_heave = c.platform == Platform::kShip ? c.heave_sigma * c.heave_sigma : 0.0;
  SoundingUncertainty u;
  u.thu.resize(n), u.tvu.resize(n), u.var_z_shared.resize(n), u.var_z_own.resize(n),
      u.var_h.resize(n);
  u.var_h_own.resize(n);
  DetectionBeams detection(survey, first, last);
  PointNoiseConfig no_detection_model = sonar;  // along-track and attitude terms only
  no_detection_model.range_sigma = no_detection_model.range_sigma_rel = 0;
  no_detection_model.beam_angle_sigma = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = m.ping_of_point[i];
    if (k < first || k > last)
      throw InputError("submap " + std::to_string(m.span.id) + ": sounding " + std::to_string(i) +
                       " names ping " + std::to_string(k) + " outside the submap");
    const Eigen::Isometry3d& T_sv = frames.T_submap_vehicle[k - first];
    const Eigen::Vector3d& p = m.cloud.points[i];
    const Eigen::Matrix3d R_sv = T_sv.linear();
    const Eigen::Vector3d p_vehicle = R_sv.transpose() * (p - T_sv.translation());
    Eigen::Vector3d lever = p - T_sv.translation();
    lever.z() = 0;
    // Inside the submap frame: the sounding's own errors and the drift since the anchor.
    // The sonar's detection part: its own per-beam uncertainty where the format carries it
    // (vertical, and horizontal across track), else the model's range and beam-angle terms.
    const Beam* detected = detection.nearest(k, p_vehicle);
    Eigen::Matrix3d C_sonar;
    if (detected) {
      C_sonar = sonar_covariance(p_vehicle, no_detection_model);
      C_sonar(1, 1) += detected->sigma_horizontal * detected->sigma_horizontal;
      C_sonar(2, 2) += detected->sigma_vertical * detected->sigma_vertical;
      ++u.from_detection;
    } else {
      C_sonar = sonar_covariance(p_vehicle, sonar);
    }
    const Eigen::Matrix3d C_own_s =
        R_sv * (C_sonar + sound_speed_covariance(p_vehicle, c)) * R_sv.transpose();
    const Eigen::Matrix3d C_dr_s =
        dead_reckoning_covariance(frames.track_from_anchor[k - first], lever, sonar);
    // The submap's pose: dp = dt + drot x (p_world - t) = [I, -[r]x] delta.
    const Eigen::Vector3d r = R_ws * p;
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>().setIdentity();
    J.rightCols<3>() << 0, r.z(), -r.y(), -r.z(), 0, r.x(), r.y(), -r.x(), 0;
    const Eigen::Matrix3d C_shared =
        J * pose_cov * J.transpose() + R_ws * C_dr_s * R_ws.transpose();
    const Eigen::Matrix3d C_own = R_ws * C_own_s * R_ws.transpose();
    const Eigen::Matrix3d C = C_shared + C_own;
    const double vz_shared = C_shared(2, 2) + var_z_extra, vz_own = C_own(2, 2) + var_heave;
    u.thu[i] = static_cast<float>(horizontal_radius_95(C.topLeftCorner<2, 2>()));
    u.tvu[i] = static_cast<float>(kVertical95 * std::sqrt(vz_shared + vz_own));
    u.var_z_shared[i] = static_cast<float>(vz_shared);
    u.var_z_own[i] = static_cast<float>(vz_own);
    u.var_h[i] = static_cast<float>(0.5 * (C(0, 0) + C(1, 1)));
    u.var_h_own[i] = static_cast<float>(0.5 * (C_own(0, 0) + C_own(1, 1)));
  }
  return u;
}

}  // namespace slam
