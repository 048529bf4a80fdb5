#pragma once
// One compiled entry point for every pairwise registration method.
// Methods (by name): see registration_methods(). Templates and PCL stay in .cpp files.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/point_cloud.hpp"
#include "core/pose.hpp"
#include "registration/robust_kernel.hpp"

namespace slam {

/// The registration methods. The pcl-* baselines exist only in a build with
/// BATHYSLAM_WITH_PCL (registration_method_available).
enum class RegistrationMethod {
  kIcp,
  kPointToPlane,
  kGicp,
  kNdt,
  kPicp,
  kSemiPicp,
  kPclIcp,
  kPclGicp,
  kPclNdt
};
template <>
struct EnumNames<RegistrationMethod> {
  static const std::vector<std::pair<RegistrationMethod, const char*>>& list() {
    using M = RegistrationMethod;
    static const std::vector<std::pair<M, const char*>> l = {
        {M::kIcp, "icp"},        {M::kPointToPlane, "point-to-plane"},
        {M::kGicp, "gicp"},      {M::kNdt, "ndt"},
        {M::kPicp, "picp"},      {M::kSemiPicp, "semi-picp"},
        {M::kPclIcp, "pcl-icp"}, {M::kPclGicp, "pcl-gicp"},
        {M::kPclNdt, "pcl-ndt"}};
    return l;
  }
};
inline bool is_pcl_method(RegistrationMethod m) {
  return m == RegistrationMethod::kPclIcp || m == RegistrationMethod::kPclGicp ||
         m == RegistrationMethod::kPclNdt;
}
/// True if the method weighs points by their sensor covariance (submap/point_noise.hpp).
inline bool method_uses_point_covariances(RegistrationMethod m) {
  return m == RegistrationMethod::kPicp || m == RegistrationMethod::kSemiPicp;
}
/// False for the pcl-* baselines in a build without PCL.
bool registration_method_available(RegistrationMethod m);

/// Covariance of a registration: the Hessian of the point-to-plane cost at the solution
/// scaled by its residual variance, the method's own Gauss-Newton Hessian scaled the same
/// way, or Censi's (2007) closed form for point-to-plane.
enum class CovarianceModel { kCensi, kPointToPlane, kHessian };
template <>
struct EnumNames<CovarianceModel> {
  static const std::vector<std::pair<CovarianceModel, const char*>>& list() {
    static const std::vector<std::pair<CovarianceModel, const char*>> l = {
        {CovarianceModel::kCensi, "censi"},
        {CovarianceModel::kPointToPlane, "point-to-plane"},
        {CovarianceModel::kHessian, "hessian"}};
    return l;
  }
};

struct RegistrationSettings {
  RegistrationMethod method = RegistrationMethod::kGicp;  ///< see registration_methods()
  double max_correspondence_distance = 2.0;               ///< [m]
  int max_iterations = 50;                                ///< correspondence searches
  double translation_tolerance = 1e-4;                    ///< [m] convergence on the update
  double rotation_tolerance = 1e-5;                       ///< [rad] convergence on the update
  int num_neighbors = 20;   ///< for local covariance / normal estimation
  double voxel_size = 0.0;  ///< [m] downsampling before registration, 0 = off
  bool four_dof = false;    ///< estimate x, y, z, yaw only (roll, pitch held)
  RobustKernel robust_kernel = RobustKernel::kNone;  ///< none|huber|cauchy|geman-mcclure
  double kernel_scale = 1.0;                         ///< [m] or [sigma] for whitened residuals
  double trim_fraction = 1.0;  ///< least trimmed squares: keep this best fraction
  int num_threads = 2;         ///< answers identical for any count (fp noise)
  // --- extensions (issue 3) ---
  /// Local surfaces from the 3x3x3 voxel block around each point (fast) with this edge [m];
  /// < 0: edge chosen so that a block holds ~num_neighbors points; 0: exact kNN (slower).
  double surface_voxel = -1;
  int inner_iterations = 1;     ///< LM steps per correspondence search
  double plane_epsilon = 1e-3;  ///< GICP covariance eigenvalues (eps, 1, 1) per point
  /// A pair counts only if the source point lies over the matched target patch: in-plane
  /// Mahalanobis distance from the neighbourhood mean below this [sigma]; 0 = off. Stops
  /// points beyond the overlap edge from pulling the source towards more overlap.
  double surface_support_gate = 2.0;
  int min_points = 10;           ///< fewer points (after downsampling) -> failure
  int min_correspondences = 30;  ///< fewer inlier pairs -> failure
  CovarianceModel covariance_model = CovarianceModel::kCensi;  ///< censi|point-to-plane|hessian
  double covariance_scale = 1.0;  ///< extra multiplier on the covariance (NEES calibration)
  /// [-] blocks per horizontal axis of the overlap for the cluster-robust covariance
  /// (censi, point-to-plane: residuals measured block by block); 0 = off
  int covariance_blocks = 0;
  double degeneracy_ratio = 1e-3;    ///< eigenvalue / largest of the normalised information
  bool degeneracy_aware = true;      ///< never move along degenerate directions (keep the guess)
  double degenerate_variance = 100;  ///< [m^2] given to degenerate and unestimated directions
                                     ///< (rotations: divided by the squared cloud radius)
  /// Strip overlaps: when the matched pairs span less than this horizontally in one direction
  /// (sqrt(12) x their standard deviation along it: two short passes over one strip), the
  /// translation along that direction, yaw (and, 6-DOF, the tilt about the long axis) are not
  /// observable. They are held at the guess and given degenerate_variance; the vertical offset
  /// and the position across the strip are still estimated. 0 = off (narrow strips: ~5 m).
  double min_overlap_extent = 0.0;  ///< [m]
  /// Least in-plane standard deviation of a block patch for surface_support_gate: patches of
  /// stacked ping lines (centimetres of spread along track) otherwise reject points a
  /// decimetre beside them. 0 = off (narrow strips: about half the surface_voxel).
  double surface_support_floor = 0.0;  ///< [m]
  double ndt_resolution = 2.0;         ///< [m] NDT voxel edge
  double chi2_gate = 11.34;            ///< PICP Mahalanobis gate (chi^2, 3 dof, 99%)
};

/// How a registration ended. Only kConverged and kIterationLimit report an optimised pose;
/// every other outcome reports the initial guess and a degenerate covariance.
enum class RegistrationStatus {
  kConverged,
  kIterationLimit,         ///< max_iterations reached: the pose and covariance so far
  kNotConverged,           ///< a baseline (pcl-*) reported no convergence
  kInvalidInput,           ///< settings, an empty or non-finite cloud, a non-finite guess
  kTooFewPoints,           ///< after downsampling, below min_points
  kNoOverlap,              ///< no correspondence within max_correspondence_distance
  kTooFewCorrespondences,  ///< below min_correspondences
  kNumericalFailure,       ///< non-finite normal equations or closed-form solution
  kUnavailable,            ///< the method is not in this build
};

/// Stable short name ("iteration-limit").
const char* registration_status_name(RegistrationStatus status);

struct RegistrationResult {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  bool converged = false;  ///< status == kConverged
  RegistrationStatus status = RegistrationStatus::kNotConverged;
  int iterations = 0;
  std::size_t num_inliers = 0;    ///< correspondences used in the last iteration
  double inlier_ratio = 0;        ///< num_inliers / source points
  double final_error = 0;         ///< RMS of the (whitened, for GICP) residuals
  double rms_distance = 0;        ///< [m] RMS Euclidean distance of the inlier pairs
  Matrix6d H = Matrix6d::Zero();  ///< Gauss-Newton Hessian at the solution, order (x,y,z,rx,ry,rz)
  /// Covariance of the left perturbation T = exp(d) * T_hat, d = (x,y,z,rx,ry,rz)
  /// [m^2, rad^2]; directions not estimated (4-DOF) carry a large variance.
  Matrix6d covariance = Matrix6d::Identity();
  std::vector<Vector6d>
      degenerate_directions;  ///< unit eigenvectors of weakly constrained directions
  /// Horizontal extents of the matched pairs at the solution (sqrt(12) sigma along their
  /// principal axes, target frame) [m], and the short axis (unit, x-y).
  double overlap_length = 0, overlap_width = 0;
  Eigen::Vector2d overlap_short_axis = Eigen::Vector2d::UnitX();
  /// overlap_width < min_overlap_extent: translation along the short axis and yaw were held
  /// at the guess (they are among degenerate_directions).
  bool strip_degenerate = false;
  /// Estimated with four_dof: roll and pitch were held at the guess, and their covariance
  /// (rows 3 and 4, uncorrelated) is a placeholder, not a measurement.
  bool roll_pitch_held = false;
  std::string failure;            ///< empty on success, else why it failed (human text)
  double time_s = 0;              ///< [s] wall time (see register_clouds / register_prepared)
  double residual_variance = 0;   ///< variance that scaled the covariance (model units^2)
  std::size_t source_points = 0;  ///< after downsampling
  std::size_t target_points = 0;  ///< after downsampling
};

/// Names of the methods available in this build.
std::vector<std::string> registration_methods();

/// Registers source onto target starting from T_target_source_init.
/// Never throws for algorithmic failure: empty clouds, NaN points, too few points
/// or zero overlap give converged = false with `failure` set.
/// Prepares both clouds (registration/prepared_cloud.hpp) for this one call; time_s includes
/// the preparation.
RegistrationResult register_clouds(const PointCloud& target, const PointCloud& source,
                                   const Eigen::Isometry3d& T_target_source_init,
                                   const RegistrationSettings& settings);

class PreparedCloud;

/// The same on clouds prepared once (registration/prepared_cloud.hpp) with
/// settings.voxel_size, reusing their trees and the surfaces earlier registrations fitted;
/// the answer is the same as register_clouds'. Fills surfaces of both clouds in place: one
/// registration at a time per cloud. time_s excludes the preparation.
RegistrationResult register_prepared(PreparedCloud& target, PreparedCloud& source,
                                     const Eigen::Isometry3d& T_target_source_init,
                                     const RegistrationSettings& settings);

}  // namespace slam
