#include "registration/pcl_baselines.hpp"

// PCL's inlined Eigen/SSE code trips GCC 12's -Warray-bounds; not ours to fix.
#pragma GCC diagnostic ignored "-Warray-bounds"
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/gicp.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/ndt.h>

#include <cmath>
#include <memory>

namespace slam {
namespace {

using P = pcl::PointXYZ;

// Float clouds: the target is shifted by `shift` so that PCL's single precision does not
// bite on large coordinates.
pcl::PointCloud<P>::Ptr to_pcl(const PointCloud& c, const Eigen::Vector3d& shift) {
  pcl::PointCloud<P>::Ptr out(new pcl::PointCloud<P>);
  out->reserve(c.size());
  for (const auto& p : c.points) {
    const Eigen::Vector3d q = p - shift;
    out->push_back(
        P(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())));
  }
  return out;
}

}  // namespace

RegistrationResult register_pcl(const PointCloud& target, const PointCloud& source,
                                const Eigen::Isometry3d& T_init, const RegistrationSettings& s) {
  RegistrationResult r;
  r.T_target_source = T_init;
  r.covariance = Matrix6d::Identity() * s.degenerate_variance;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : target.points) c += p;
  c /= static_cast<double>(target.size());
  const auto t = to_pcl(target, c);
  const auto src = to_pcl(source, Eigen::Vector3d::Zero());
  std::unique_ptr<pcl::Registration<P, P, float>> reg;
  if (s.method == RegistrationMethod::kPclIcp) {
    reg = std::make_unique<pcl::IterativeClosestPoint<P, P>>();
  } else if (s.method == RegistrationMethod::kPclGicp) {
    auto g = std::make_unique<pcl::GeneralizedIterativeClosestPoint<P, P>>();
    g->setCorrespondenceRandomness(s.num_neighbors);
    reg = std::move(g);
  } else if (s.method == RegistrationMethod::kPclNdt) {
    auto n = std::make_unique<pcl::NormalDistributionsTransform<P, P>>();
    n->setResolution(static_cast<float>(s.ndt_resolution));
    n->setStepSize(0.1);
    reg = std::move(n);
  } else {
    r.status = RegistrationStatus::kInvalidInput;
    r.failure = std::string("not a PCL method: '") + enum_name(s.method) + "'";
    return r;
  }
  reg->setInputTarget(t);
  reg->setInputSource(src);
  reg->setMaxCorrespondenceDistance(s.max_correspondence_distance);
  reg->setMaximumIterations(s.max_iterations);
  reg->setTransformationEpsilon(s.translation_tolerance * s.translation_tolerance);
  Eigen::Isometry3d T_shifted = T_init;
  T_shifted.translation() -= c;
  pcl::PointCloud<P> aligned;
  reg->align(aligned, T_shifted.matrix().cast<float>());
  Eigen::Isometry3d T(reg->getFinalTransformation().cast<double>());
  // Re-orthonormalise the float rotation.
  T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  T.translation() += c;
  r.T_target_source = T;
  r.converged = reg->hasConverged();
  r.status = r.converged ? RegistrationStatus::kConverged : RegistrationStatus::kNotConverged;
  const double fitness = reg->getFitnessScore(s.max_correspondence_distance);
  r.rms_distance = std::isfinite(fitness) ? std::sqrt(fitness) : 0;
  r.final_error = r.rms_distance;
  if (!r.converged) r.failure = std::string(enum_name(s.method)) + " did not converge";
  return r;
}

}  // namespace slam
