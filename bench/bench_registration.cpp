// Registration speed and accuracy on simulated MBES submap pairs with known truth:
// crossing and parallel swaths over a seabed with +-2 m relief, points ~0.5 m apart.
// Prints time (preprocessing included) and error of each method side by side, then "prepare
// once, align many": a pair registered 5 times (the pipeline's prediction, the basin test's
// two restarts, a pose-vote restart, a refinement pass) with register_clouds each time
// against PreparedClouds built once, CPU and wall time side by side, answers compared.
//   bench_registration [--threads N] [--methods a,b,...] [--points-scale S] [--repeats R]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/pose.hpp"
#include "registration/prepared_cloud.hpp"
#include "registration/registration.hpp"

using namespace slam;

namespace {

struct Terrain {
  struct Bump {
    double x, y, a, s;
  };
  std::vector<Bump> bumps;
  explicit Terrain(unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(-50, 350), ua(-2, 1), us(3, 12);
    for (int i = 0; i < 400; ++i) bumps.push_back({ux(rng), ux(rng), ua(rng), us(rng)});
  }
  double z(double x, double y) const {
    double h = -30 + 0.3 * std::sin(x / 40.0) + 0.3 * std::cos(y / 55.0);
    for (const Bump& b : bumps) {
      const double r2 = (x - b.x) * (x - b.x) + (y - b.y) * (y - b.y);
      if (r2 < 16 * b.s * b.s) h += b.a * std::exp(-r2 / (2 * b.s * b.s));
    }
    return h;
  }
};

// A swath of `length` x `width` m centred at (cx, cy) along heading yaw, sampled every
// `spacing` m (jittered) with `noise` [m], returned in a frame at its centre.
PointCloud swath(const Terrain& t, double cx, double cy, double yaw, double length, double width,
                 double spacing, double noise, const Eigen::Isometry3d& T_world_frame,
                 std::mt19937& rng) {
  std::uniform_real_distribution<double> j(-0.5 * spacing, 0.5 * spacing);
  std::normal_distribution<double> n(0, noise);
  const Eigen::Isometry3d T_frame_world = T_world_frame.inverse();
  PointCloud c;
  const double cyaw = std::cos(yaw), syaw = std::sin(yaw);
  for (double a = -length / 2; a <= length / 2; a += spacing)
    for (double b = -width / 2; b <= width / 2; b += spacing) {
      const double u = a + j(rng), v = b + j(rng);
      const double x = cx + cyaw * u - syaw * v, y = cy + syaw * u + cyaw * v;
      c.points.push_back(T_frame_world *
                         Eigen::Vector3d(x + n(rng), y + n(rng), t.z(x, y) + n(rng)));
    }
  return c;
}

struct Scene {
  std::string name;
  PointCloud target, source;
  Eigen::Isometry3d T_true, T_init;  // T_target_source
};

Scene make_scene(const std::string& kind, double scale, unsigned seed) {
  Terrain terrain(seed);
  std::mt19937 rng(seed + 1);
  Scene s;
  s.name = kind;
  // 40k points per swath for the pairs, 100k for "100k".
  double sp = (kind == "100k" ? 0.5 : 0.707) / std::sqrt(scale);
  const Eigen::Isometry3d T_wt = make_pose(150, 150, -30, 0, 0, 0);
  Eigen::Isometry3d T_ws;
  double len = 200, wid = 100;
  if (kind == "crossing") {
    T_ws = make_pose(150, 150, -30, 0, 0, kPi / 2);
  } else if (kind == "parallel") {
    T_ws = make_pose(150, 200, -30, 0, 0, 0);
  } else {  // "100k": 100k vs 100k points, 60% overlap
    len = 250, wid = 100;
    T_ws = make_pose(150, 190, -30, 0, 0, 0);
  }
  s.target = swath(terrain, 150, 150, 0, len, wid, sp, 0.05, T_wt, rng);
  const Eigen::Vector3d c = T_ws.translation();
  s.source =
      swath(terrain, c.x(), c.y(), kind == "crossing" ? kPi / 2 : 0, len, wid, sp, 0.05, T_ws, rng);
  s.T_true = T_wt.inverse() * T_ws;
  // DR-like initial error: 2.5 m horizontal, 0.3 m vertical, 1 degree of yaw.
  s.T_init = make_pose(1.8, -1.7, 0.3, 0, 0, deg2rad(1.0)) * s.T_true;
  return s;
}

Vector6d pose_error(const Eigen::Isometry3d& T_true, const Eigen::Isometry3d& T_est) {
  const Eigen::Matrix3d dR = T_true.linear() * T_est.linear().transpose();
  Vector6d d;
  d.head<3>() = T_true.translation() - dR * T_est.translation();
  const Eigen::AngleAxisd aa(dR);
  d.tail<3>() = aa.angle() * aa.axis();
  return d;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }
double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// One pair registered from 5 starts (the prediction, two basin restarts 1.5 m away, a vote
// restart, a refinement pass from the first answer), each way; gicp, 0.5 m voxels as the
// pipeline's defaults.
void reuse_table(int threads, double scale) {
  std::printf("\nprepare once, align many (gicp, voxel 0.5 m, 5 registrations of one pair)\n");
  std::printf("%-9s %-10s %8s %8s %8s %s\n", "scene", "way", "cpu_s", "wall_s", "per_reg",
              "same answers");
  for (const std::string kind : {"crossing", "parallel", "100k"}) {
    const Scene sc = make_scene(kind, scale, 42);
    RegistrationSettings s;
    s.num_threads = threads;
    s.max_correspondence_distance = 3.0;
    s.voxel_size = 0.5;
    std::vector<Eigen::Isometry3d> starts(4, sc.T_init);
    starts[1].pretranslate(Eigen::Vector3d(1.5, 1.5, 0));
    starts[2].pretranslate(Eigen::Vector3d(-1.5, 1.5, 0));
    starts[3].pretranslate(Eigen::Vector3d(0.5, -0.8, 0));
    std::vector<RegistrationResult> each, once;
    double c0 = cpu_seconds(), w0 = wall_seconds();
    for (const Eigen::Isometry3d& T : starts)
      each.push_back(register_clouds(sc.target, sc.source, T, s));
    each.push_back(register_clouds(sc.target, sc.source, each[0].T_target_source, s));
    const double cpu_each = cpu_seconds() - c0, wall_each = wall_seconds() - w0;
    c0 = cpu_seconds(), w0 = wall_seconds();
    PreparedCloud target(sc.target, s.voxel_size), source(sc.source, s.voxel_size);
    for (const Eigen::Isometry3d& T : starts)
      once.push_back(register_prepared(target, source, T, s));
    once.push_back(register_prepared(target, source, once[0].T_target_source, s));
    const double cpu_once = cpu_seconds() - c0, wall_once = wall_seconds() - w0;
    bool same = true;
    for (std::size_t k = 0; k < each.size(); ++k)
      same = same && each[k].T_target_source.matrix() == once[k].T_target_source.matrix();
    std::printf("%-9s %-10s %8.3f %8.3f %8.3f\n", kind.c_str(), "each", cpu_each, wall_each,
                wall_each / each.size());
    std::printf("%-9s %-10s %8.3f %8.3f %8.3f %s\n", kind.c_str(), "once", cpu_once, wall_once,
                wall_once / once.size(), same ? "yes" : "NO");
  }
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 2, repeats = 3;
  double scale = 1.0;
  std::vector<std::string> methods = {"gicp", "point-to-plane", "icp"};
  for (const std::string& m : registration_methods())
    if (m.rfind("pcl-gicp", 0) == 0) methods.push_back(m);
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--threads")
      threads = std::atoi(argv[i + 1]);
    else if (a == "--methods")
      methods = split(argv[i + 1]);
    else if (a == "--points-scale")
      scale = std::atof(argv[i + 1]);
    else if (a == "--repeats")
      repeats = std::atoi(argv[i + 1]);
  }
  std::printf("%-9s %-15s %8s %8s %7s %9s %9s %6s %5s %s\n", "scene", "method", "target", "source",
              "time_s", "err_t_m", "err_r_deg", "inlier", "conv", "degenerate");
  for (const std::string kind : {"crossing", "parallel", "100k"}) {
    const Scene sc = make_scene(kind, scale, 42);
    for (const std::string& m : methods) {
      RegistrationSettings s;
      if (!parse_enum(m, &s.method) || !registration_method_available(s.method)) {
        std::fprintf(stderr, "bench_registration: unknown method '%s' (known: %s)\n", m.c_str(),
                     enum_choices<RegistrationMethod>().c_str());
        return 2;
      }
      s.num_threads = threads;
      s.max_correspondence_distance = 3.0;
      RegistrationResult best;
      double best_time = 1e9;
      for (int r = 0; r < repeats; ++r) {
        const RegistrationResult res = register_clouds(sc.target, sc.source, sc.T_init, s);
        if (res.time_s < best_time) best_time = res.time_s, best = res;
      }
      const Vector6d e = pose_error(sc.T_true, best.T_target_source);
      std::printf("%-9s %-15s %8zu %8zu %7.3f %9.4f %9.4f %6.3f %5d %zu %s\n", kind.c_str(),
                  m.c_str(), sc.target.size(), sc.source.size(), best_time, e.head<3>().norm(),
                  rad2deg(e.tail<3>().norm()), best.inlier_ratio, best.converged ? 1 : 0,
                  best.degenerate_directions.size(), best.failure.c_str());
    }
  }
  reuse_table(threads, scale);
  return 0;
}
