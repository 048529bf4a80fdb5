// bathyslam register --target A --source B [--method M] [--init x,y,z,roll,pitch,yaw]
//                    [--config FILE] [--set key=value ...]
// Registers two point clouds (PLY, PCD, or CSV with x, y, z columns) and prints the
// estimated T_target_source, its covariance, convergence, inliers, degenerate directions
// and the time taken. The initial guess is in metres and degrees.
#include <cstdio>
#include <sstream>

#include "command.hpp"
#include "config/config_yaml.hpp"
#include "core/error.hpp"
#include "io/cloud_io.hpp"
#include "registration/registration.hpp"
#include "submap/point_noise.hpp"

namespace bathyslam_app {
namespace {

struct RegisterArgs {
  std::string target, source, method, init, config;
  std::vector<std::string> overrides;
  int threads = 0;
};

Eigen::Isometry3d parse_init(const std::string& s) {
  if (s.empty()) return Eigen::Isometry3d::Identity();
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double d = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0')
      throw slam::InputError("--init: bad number '" + item + "' (expected x,y,z,roll,pitch,yaw)");
    v.push_back(d);
  }
  if (v.size() != 6)
    throw slam::InputError("--init: expected 6 values x,y,z,roll,pitch,yaw, got " +
                           std::to_string(v.size()));
  return slam::make_pose(v[0], v[1], v[2], slam::deg2rad(v[3]), slam::deg2rad(v[4]),
                         slam::deg2rad(v[5]));
}

int run_register(const RegisterArgs& a) {
  // --method is parsed (and refused with the allowed names) like registration.method.
  std::vector<std::string> overrides = a.overrides;
  if (!a.method.empty()) overrides.push_back("registration.method=" + a.method);
  slam::RegistrationSettings s =
      slam::with_threads(slam::load_pipeline_config(a.config, overrides)).registration;
  if (a.threads > 0) s.num_threads = a.threads;
  const Eigen::Isometry3d init = parse_init(a.init);
  const slam::PointCloud target = slam::read_point_cloud(a.target);
  const slam::PointCloud source = slam::read_point_cloud(a.source);
  const slam::RegistrationResult r = slam::register_clouds(target, source, init, s);

  const slam::Vector6d v = slam::pose_vector(r.T_target_source);
  std::printf("method            %s\n", slam::enum_name(s.method));
  std::printf("points            target %zu, source %zu (after downsampling %zu, %zu)\n",
              target.size(), source.size(), r.target_points, r.source_points);
  std::printf("point covariances %s\n",
              target.has_sensor_covariances() && source.has_sensor_covariances()
                  ? (slam::method_uses_point_covariances(s.method)
                         ? "read from both files, used"
                         : "read from both files, not used by this method")
                  : "none (picp / semi-picp then take the noise from the data)");
  std::printf("converged         %s%s%s\n", r.converged ? "yes" : "no",
              r.failure.empty() ? "" : ": ", r.failure.c_str());
  std::printf("iterations        %d\n", r.iterations);
  std::printf("T_target_source   x %.4f y %.4f z %.4f m, roll %.4f pitch %.4f yaw %.4f deg\n", v[0],
              v[1], v[2], slam::rad2deg(v[3]), slam::rad2deg(v[4]), slam::rad2deg(v[5]));
  std::printf("matrix\n");
  for (int i = 0; i < 4; ++i)
    std::printf("  %12.8f %12.8f %12.8f %14.6f\n", r.T_target_source(i, 0), r.T_target_source(i, 1),
                r.T_target_source(i, 2), r.T_target_source(i, 3));
  std::printf("inliers           %zu (ratio %.3f), rms distance %.4f m, final error %.4f\n",
              r.num_inliers, r.inlier_ratio, r.rms_distance, r.final_error);
  std::printf("sigma             x %.4f y %.4f z %.4f m, roll %.4f pitch %.4f yaw %.4f deg\n",
              std::sqrt(r.covariance(0, 0)), std::sqrt(r.covariance(1, 1)),
              std::sqrt(r.covariance(2, 2)), slam::rad2deg(std::sqrt(r.covariance(3, 3))),
              slam::rad2deg(std::sqrt(r.covariance(4, 4))),
              slam::rad2deg(std::sqrt(r.covariance(5, 5))));
  std::printf(
      "covariance        (x, y, z [m], rx, ry, rz [rad]; left perturbation at the target "
      "origin)\n");
  for (int i = 0; i < 6; ++i) {
    std::printf(" ");
    for (int j = 0; j < 6; ++j) std::printf(" %12.4e", r.covariance(i, j));
    std::printf("\n");
  }
  std::printf("degenerate        %zu direction(s)\n", r.degenerate_directions.size());
  for (const auto& d : r.degenerate_directions)
    std::printf("  (%.3f, %.3f, %.3f, %.3f, %.3f, %.3f)\n", d[0], d[1], d[2], d[3], d[4], d[5]);
  std::printf("time              %.3f s\n", r.time_s);
  return r.converged ? 0 : 3;
}

RegisterCommand reg(
    "register", "Register two point clouds (PLY, PCD, CSV) and print T_target_source",
    [](CLI::App& sub) {
      auto a = std::make_shared<RegisterArgs>();
      sub.add_option("--target", a->target, "target cloud (ply, pcd, csv)")->required();
      sub.add_option("--source", a->source, "source cloud (ply, pcd, csv)")->required();
      std::string methods;
      for (const auto& m : slam::registration_methods())
        methods += (methods.empty() ? "" : ", ") + m;
      sub.add_option("--method", a->method, "registration method: " + methods);
      sub.add_option("--init", a->init, "initial T_target_source: x,y,z,roll,pitch,yaw [m, deg]");
      sub.add_option("--config", a->config, "pipeline YAML; its registration: section is used");
      sub.add_option("--set", a->overrides,
                     "override a config key, e.g. registration.trim_fraction=0.9");
      sub.add_option("--threads", a->threads, "threads (default: config)");
      return [a] { return run_register(*a); };
    });

}  // namespace
}  // namespace bathyslam_app
