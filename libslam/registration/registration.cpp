#include "registration/registration.hpp"

#include <chrono>
#include <cmath>
#include <memory>

#include "registration/icp_family.hpp"
#include "registration/pcl_baselines.hpp"
#include "registration/point_features.hpp"
#include "registration/prepared_cloud.hpp"
#include "registration/robust_kernel.hpp"
#include "spatial/kdtree.hpp"

namespace slam {
namespace {

std::string check_settings(const RegistrationSettings& s) {
  if (!(s.max_correspondence_distance > 0)) return "max_correspondence_distance must be > 0";
  if (!(s.trim_fraction > 0 && s.trim_fraction <= 1)) return "trim_fraction must be in (0, 1]";
  if (s.max_iterations < 1) return "max_iterations must be >= 1";
  if (!(s.kernel_scale > 0)) return "kernel_scale must be > 0";
  return "";
}

#ifdef BATHYSLAM_WITH_PCL
// PCL reports neither inliers nor a distance on our terms: count, as our methods do, the
// source points with a target point within max_correspondence_distance after alignment,
// so that the pipeline's checks judge the baselines like every other method.
void score_nearest_neighbours(const PreparedCloud& target, const PointCloud& source,
                              double max_distance, RegistrationResult& r) {
  const KdTree& tree = target.tree();
  const double max_sq = max_distance * max_distance;
  double sum_sq = 0;
  std::size_t inliers = 0;
  for (const Eigen::Vector3d& p : source.points) {
    double d2 = 0;
    if (tree.nearest(r.T_target_source * p, max_sq, &d2) < 0) continue;
    sum_sq += d2;
    ++inliers;
  }
  r.num_inliers = inliers;
  r.inlier_ratio = source.size() ? static_cast<double>(inliers) / source.size() : 0.0;
  r.rms_distance = inliers ? std::sqrt(sum_sq / inliers) : 0.0;
}
#endif

IcpFactorType factor_type(RegistrationMethod m) {
  switch (m) {
    case RegistrationMethod::kIcp:
      return IcpFactorType::kPointToPoint;
    case RegistrationMethod::kPointToPlane:
      return IcpFactorType::kPointToPlane;
    case RegistrationMethod::kPicp:
      return IcpFactorType::kPicp;
    case RegistrationMethod::kSemiPicp:
      return IcpFactorType::kSemiPicp;
    case RegistrationMethod::kNdt:
      return IcpFactorType::kNdt;
    default:
      return IcpFactorType::kGicp;  // gicp; pcl-* never get here
  }
}

// The clouds' search structures for one method: the target's surfaces (NDT: cells of
// ndt_resolution, each the 3x3x3 block of voxels a third of that size) and, for GICP, the
// source's (block mode: the target's voxel edge, as the source comes from the same sonar).
IcpProblem icp_problem(IcpFactorType type, PreparedCloud& target, PreparedCloud& source,
                       const RegistrationSettings& s) {
  SurfaceParams tp;
  tp.num_neighbors = s.num_neighbors;
  tp.plane_epsilon = s.plane_epsilon;
  tp.voxel = type == IcpFactorType::kNdt ? s.ndt_resolution / 3.0 : s.surface_voxel;
  tp.support_floor = s.surface_support_floor;
  IcpProblem problem;
  problem.target = &target.cloud().points;
  problem.target_tree = &target.tree();
  problem.target_surfaces = &target.surfaces(tp);
  problem.source = &source.cloud().points;
  if (type == IcpFactorType::kGicp) {
    SurfaceParams sp = tp;
    sp.voxel = problem.target_surfaces->voxel() > 0 ? problem.target_surfaces->voxel() : 0.0;
    sp.support_floor = 0;
    problem.source_surfaces = &source.surfaces(sp);
  }
  if ((type == IcpFactorType::kPicp || type == IcpFactorType::kSemiPicp) &&
      target.cloud().has_sensor_covariances() && source.cloud().has_sensor_covariances()) {
    problem.target_noise = &target.cloud().sensor_covariances;
    problem.source_noise = &source.cloud().sensor_covariances;
  }
  return problem;
}

RegistrationResult run_method(PreparedCloud& target, PreparedCloud& source,
                              const Eigen::Isometry3d& init, const RegistrationSettings& s) {
  RegistrationResult r;
  if (is_pcl_method(s.method)) {
#ifdef BATHYSLAM_WITH_PCL
    r = register_pcl(target.cloud(), source.cloud(), init, s);
    score_nearest_neighbours(target, source.cloud(), s.max_correspondence_distance, r);
    return r;
#else
    r.status = RegistrationStatus::kUnavailable;
    r.failure = std::string("method '") + enum_name(s.method) +
                "' needs a build with BATHYSLAM_WITH_PCL=ON";
    return r;
#endif
  }
  const IcpFactorType type = factor_type(s.method);
  const IcpProblem problem = icp_problem(type, target, source, s);
  if (type == IcpFactorType::kPicp || type == IcpFactorType::kSemiPicp) {
    // Coarse alignment first (the chi^2 gate only admits pairs that are already close):
    // point-to-plane on the same surfaces, then the probabilistic stage from its result.
    const RegistrationResult coarse =
        align_icp_family(IcpFactorType::kPointToPlane, problem, init, s);
    if (coarse.status != RegistrationStatus::kConverged && coarse.num_inliers == 0) return coarse;
    RegistrationResult fine = align_icp_family(type, problem, coarse.T_target_source, s);
    fine.iterations += coarse.iterations;
    return fine;
  }
  return align_icp_family(type, problem, init, s);
}

}  // namespace

const char* registration_status_name(RegistrationStatus status) {
  switch (status) {
    case RegistrationStatus::kConverged:
      return "converged";
    case RegistrationStatus::kIterationLimit:
      return "iteration-limit";
    case RegistrationStatus::kNotConverged:
      return "not-converged";
    case RegistrationStatus::kInvalidInput:
      return "invalid-input";
    case RegistrationStatus::kTooFewPoints:
      return "too-few-points";
    case RegistrationStatus::kNoOverlap:
      return "no-overlap";
    case RegistrationStatus::kTooFewCorrespondences:
      return "too-few-correspondences";
    case RegistrationStatus::kNumericalFailure:
      return "numerical-failure";
    case RegistrationStatus::kUnavailable:
      return "unavailable";
  }
  return "unknown";
}

bool registration_method_available(RegistrationMethod m) {
#ifdef BATHYSLAM_WITH_PCL
  (void)m;
  return true;
#else
  return !is_pcl_method(m);
#endif
}

std::vector<std::string> registration_methods() {
  std::vector<std::string> m;
  for (const auto& [method, name] : EnumNames<RegistrationMethod>::list())
    if (registration_method_available(method)) m.push_back(name);
  return m;
}

RegistrationResult register_prepared(PreparedCloud& target, PreparedCloud& source,
                                     const Eigen::Isometry3d& T_target_source_init,
                                     const RegistrationSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  auto finish = [&](RegistrationResult r) {
    r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.roll_pitch_held = settings.four_dof;
    if (!r.converged && r.failure.empty()) r.failure = "did not converge";
    return r;
  };
  RegistrationResult bad;
  bad.status = RegistrationStatus::kInvalidInput;
  bad.T_target_source = T_target_source_init;
  bad.covariance = Matrix6d::Identity() * settings.degenerate_variance;
  bad.failure = check_settings(settings);
  if (!bad.failure.empty()) return finish(bad);
  if (target.voxel_size() != settings.voxel_size || source.voxel_size() != settings.voxel_size) {
    bad.failure = "clouds prepared with voxel_size " +
                  std::to_string(target.voxel_size() != settings.voxel_size ? target.voxel_size()
                                                                            : source.voxel_size()) +
                  " m, registration asks for " + std::to_string(settings.voxel_size) + " m";
    return finish(bad);
  }
  if (target.input_size() == 0 || source.input_size() == 0) {
    bad.failure = std::string(target.input_size() == 0 ? "target" : "source") + " cloud is empty";
    return finish(bad);
  }
  for (const PreparedCloud* c : {&target, &source}) {
    if (c->first_non_finite() >= 0) {
      bad.failure = std::string(c == &target ? "target" : "source") +
                    " cloud has a non-finite point (index " +
                    std::to_string(c->first_non_finite()) + ")";
      return finish(bad);
    }
  }
  if (!T_target_source_init.matrix().allFinite()) {
    bad.failure = "initial guess is not finite";
    return finish(bad);
  }
  bad.target_points = target.size();
  bad.source_points = source.size();
  const std::size_t min_points = static_cast<std::size_t>(std::max(settings.min_points, 3));
  if (target.size() < min_points || source.size() < min_points) {
    bad.status = RegistrationStatus::kTooFewPoints;
    bad.failure = "too few points (target " + std::to_string(target.size()) + ", source " +
                  std::to_string(source.size()) + ", minimum " + std::to_string(min_points) + ")";
    return finish(bad);
  }
  RegistrationResult r = run_method(target, source, T_target_source_init, settings);
  r.target_points = target.size();
  r.source_points = source.size();
  if (!r.converged && r.status != RegistrationStatus::kIterationLimit) {
    // Failed before a solution: report the initial guess, not a half-optimised pose.
    if (r.num_inliers == 0) r.T_target_source = T_target_source_init;
    r.covariance = bad.covariance;
  }
  return finish(r);
}

RegistrationResult register_clouds(const PointCloud& target, const PointCloud& source,
                                   const Eigen::Isometry3d& T_target_source_init,
                                   const RegistrationSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  PreparedCloud t(target, settings.voxel_size), s(source, settings.voxel_size);
  RegistrationResult r = register_prepared(t, s, T_target_source_init, settings);
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace slam
