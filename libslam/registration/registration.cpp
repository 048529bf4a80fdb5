#include "registration/registration.hpp"

#include <chrono>
#include <cmath>
#include <memory>

#include "registration/icp_family.hpp"
#include "registration/pcl_baselines.hpp"
#include "registration/point_features.hpp"
#include "registration/robust_kernel.hpp"
#include "spatial/kdtree.hpp"

namespace slam {
namespace {

// Index of the first non-finite point, or -1.
long first_non_finite(const PointCloud& c) {
  for (std::size_t i = 0; i < c.size(); ++i)
    if (!c.points[i].allFinite()) return static_cast<long>(i);
  return -1;
}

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
void score_nearest_neighbours(const PointCloud& target, const PointCloud& source,
                              double max_distance, RegistrationResult& r) {
  const KdTree tree(target.points);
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

RegistrationResult run_method(const PointCloud& target, const PointCloud& source,
                              const Eigen::Isometry3d& init, const RegistrationSettings& s) {
  RegistrationResult r;
  if (is_pcl_method(s.method)) {
#ifdef BATHYSLAM_WITH_PCL
    r = register_pcl(target, source, init, s);
    score_nearest_neighbours(target, source, s.max_correspondence_distance, r);
    return r;
#else
    r.status = RegistrationStatus::kUnavailable;
    r.failure = std::string("method '") + enum_name(s.method) +
                "' needs a build with BATHYSLAM_WITH_PCL=ON";
    return r;
#endif
  }
  IcpFactorType type = IcpFactorType::kGicp;
  switch (s.method) {
    case RegistrationMethod::kIcp:
      type = IcpFactorType::kPointToPoint;
      break;
    case RegistrationMethod::kPointToPlane:
      type = IcpFactorType::kPointToPlane;
      break;
    case RegistrationMethod::kGicp:
      type = IcpFactorType::kGicp;
      break;
    case RegistrationMethod::kPicp:
      type = IcpFactorType::kPicp;
      break;
    case RegistrationMethod::kSemiPicp:
      type = IcpFactorType::kSemiPicp;
      break;
    case RegistrationMethod::kNdt:
      type = IcpFactorType::kNdt;
      break;
    default:
      break;  // pcl-* handled above
  }
  const KdTree target_tree(target.points);
  // NDT: cells of ndt_resolution, each the 3x3x3 block of voxels a third of that size.
  SurfaceModel target_surfaces(
      target.points, target_tree, s.num_neighbors, s.plane_epsilon,
      type == IcpFactorType::kNdt ? s.ndt_resolution / 3.0 : s.surface_voxel,
      s.surface_support_floor);
  std::unique_ptr<KdTree> source_tree;
  std::unique_ptr<SurfaceModel> source_surfaces;
  if (type == IcpFactorType::kGicp) {
    if (target_surfaces.voxel() > 0) {
      // Block mode: the source (same sonar) uses the target's voxel edge; no source tree.
      source_surfaces = std::make_unique<SurfaceModel>(source.points, target_tree, s.num_neighbors,
                                                       s.plane_epsilon, target_surfaces.voxel());
    } else {
      source_tree = std::make_unique<KdTree>(source.points);
      source_surfaces = std::make_unique<SurfaceModel>(source.points, *source_tree, s.num_neighbors,
                                                       s.plane_epsilon, 0.0);
    }
  }
  IcpProblem problem;
  problem.target = &target.points;
  problem.target_tree = &target_tree;
  problem.target_surfaces = &target_surfaces;
  problem.source = &source.points;
  problem.source_surfaces = source_surfaces.get();
  if (type == IcpFactorType::kPicp || type == IcpFactorType::kSemiPicp) {
    if (target.has_sensor_covariances() && source.has_sensor_covariances()) {
      problem.target_noise = &target.sensor_covariances;
      problem.source_noise = &source.sensor_covariances;
    }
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

RegistrationResult register_clouds(const PointCloud& target, const PointCloud& source,
                                   const Eigen::Isometry3d& T_target_source_init,
                                   const RegistrationSettings& settings) {
  const auto t0 = std::chrono::steady_clock::now();
  auto finish = [&](RegistrationResult r) {
    r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!r.converged && r.failure.empty()) r.failure = "did not converge";
    return r;
  };
  RegistrationResult bad;
  bad.status = RegistrationStatus::kInvalidInput;
  bad.T_target_source = T_target_source_init;
  bad.covariance = Matrix6d::Identity() * settings.degenerate_variance;
  bad.failure = check_settings(settings);
  if (!bad.failure.empty()) return finish(bad);
  if (target.empty() || source.empty()) {
    bad.failure = std::string(target.empty() ? "target" : "source") + " cloud is empty";
    return finish(bad);
  }
  for (const auto* c : {&target, &source}) {
    const long i = first_non_finite(*c);
    if (i >= 0) {
      bad.failure = std::string(c == &target ? "target" : "source") +
                    " cloud has a non-finite point (index " + std::to_string(i) + ")";
      return finish(bad);
    }
  }
  if (!T_target_source_init.matrix().allFinite()) {
    bad.failure = "initial guess is not finite";
    return finish(bad);
  }
  const PointCloud target_ds = voxel_downsample(target, settings.voxel_size);
  const PointCloud source_ds = voxel_downsample(source, settings.voxel_size);
  bad.target_points = target_ds.size();
  bad.source_points = source_ds.size();
  const std::size_t min_points = static_cast<std::size_t>(std::max(settings.min_points, 3));
  if (target_ds.size() < min_points || source_ds.size() < min_points) {
    bad.status = RegistrationStatus::kTooFewPoints;
    bad.failure = "too few points (target " + std::to_string(target_ds.size()) + ", source " +
                  std::to_string(source_ds.size()) + ", minimum " + std::to_string(min_points) +
                  ")";
    return finish(bad);
  }
  RegistrationResult r = run_method(target_ds, source_ds, T_target_source_init, settings);
  r.target_points = target_ds.size();
  r.source_points = source_ds.size();
  if (!r.converged && r.status != RegistrationStatus::kIterationLimit) {
    // Failed before a solution: report the initial guess, not a half-optimised pose.
    if (r.num_inliers == 0) r.T_target_source = T_target_source_init;
    r.covariance = bad.covariance;
  }
  return finish(r);
}

}  // namespace slam
