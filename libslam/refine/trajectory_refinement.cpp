#include "refine/trajectory_refinement.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <memory>

#include "core/parallel.hpp"
#include "core/pose.hpp"
#include "posegraph/solver_threads.hpp"
#include "refine/refine_factors.hpp"
#include "refine/trajectory_model.hpp"
#include "spatial/kdtree.hpp"

namespace slam {
namespace {

using refine_detail::SurfaceResidual;

// One sounding-to-surface correspondence: sounding b of the source swath against the plane
// of the target swath at its sounding a.
struct Correspondence {
  std::uint32_t ping_a = 0, ping_b = 0;
  SurfaceResidual residual;
};

// Soundings of every submap in the level vehicle frame of their own ping (DR poses undone).
std::vector<Eigen::Vector3d> vehicle_points(const Submap& m, const Survey& survey) {
  std::vector<Eigen::Vector3d> q(m.cloud.size());
  Eigen::Isometry3d T_vehicle_submap = Eigen::Isometry3d::Identity();
  std::uint32_t last = ~0u;
  for (std::size_t i = 0; i < q.size(); ++i) {
    const std::uint32_t p = m.ping_of_point[i];
    if (p != last) {
      T_vehicle_submap = vehicle_pose(interpolate_nav(survey.nav, survey.pings[p].time)).inverse() *
                         m.T_world_submap;
      last = p;
    }
    q[i] = T_vehicle_submap * m.cloud.points[i];
  }
  return q;
}

struct LocalPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< unit, z up; zero: no surface
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  int neighbours = 0;
};

// Plane of the k neighbours of `centre` in `tree`; no normal if they do not form a surface
// (fewer than 5 found, or no dominant plane).
LocalPlane local_plane(const KdTree& tree, const std::vector<Eigen::Vector3d>& pts,
                       const Eigen::Vector3d& centre, int k, double max_radius) {
  LocalPlane out;
  std::vector<int> idx(k);
  std::vector<double> d2(k);
  const int found = tree.knn(centre, k, idx.data(), d2.data());
  int used = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < found; ++i)
    if (d2[i] <= max_radius * max_radius) mean += pts[idx[i]], ++used;
  if (used < 5) return out;
  mean /= used;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int i = 0; i < found; ++i)
    if (d2[i] <= max_radius * max_radius)
      C += (pts[idx[i]] - mean) * (pts[idx[i]] - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  const Eigen::Vector3d ev = es.eigenvalues();  // ascending
  if (!(ev[1] > 0) || ev[0] > 0.3 * ev[1]) return out;
  const Eigen::Vector3d n = es.eigenvectors().col(0);
  out.normal = n.z() < 0 ? -n : n;
  out.centroid = mean;
  out.neighbours = used;
  return out;
}

Eigen::Matrix3d world_covariance(const Eigen::Vector3d& q, double yaw,
                                 const PointNoiseConfig& noise) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return R * sonar_covariance(q, noise) * R.transpose();
}

ceres::LossFunction* make_loss(const RefinementConfig& c) {
  if (c.loss == RefineLoss::kHuber) return new ceres::HuberLoss(c.loss_scale);
  return new ceres::CauchyLoss(c.loss_scale);
}

}  // namespace

RefinementResult refine_trajectory(const Survey& survey, const std::vector<Submap>& submaps,
                                   const std::vector<std::pair<int, int>>& overlaps,
                                   const std::vector<NavSample>& nav_init,
                                   const std::vector<AbsoluteFix>& fixes,
                                   const RefinementConfig& cfg, const PointNoiseConfig& noise,
                                   int threads) {
  const auto start = std::chrono::steady_clock::now();
  RefinementResult out;
  if (survey.nav.size() < 2 || submaps.empty()) {
    out.message = "too little navigation or no submaps";
    return out;
  }
  TrajectoryModel model(survey.nav, cfg.knot_spacing);
  model.initialise(nav_init);
  out.knots = model.knots();

  // Pose weights of every ping, soundings in their ping's vehicle frame.
  std::vector<KnotInterp> ping_w(survey.pings.size());
  parallel_for(survey.pings.size(), threads,
               [&](std::size_t i) { ping_w[i] = model.at(survey.pings[i].time); });
  std::vector<std::vector<Eigen::Vector3d>> q(submaps.size());
  parallel_chunks(submaps.size(), threads,
                  [&](std::size_t s) { q[s] = vehicle_points(submaps[s], survey); });
  auto place_all = [&](std::size_t s) {
    std::vector<Eigen::Vector3d> w(q[s].size());
    for (std::size_t i = 0; i < w.size(); ++i)
      w[i] = model.place(ping_w[submaps[s].ping_of_point[i]], q[s][i]);
    return w;
  };
  std::vector<std::pair<int, int>> jobs;  // (target, source), both directions of every overlap
  for (const auto& [a, b] : overlaps) jobs.emplace_back(a, b), jobs.emplace_back(b, a);

  // Correspondences at the current trajectory, for every job (fixed slots: deterministic).
  auto find_correspondences = [&](double gate) {
    std::vector<std::vector<Eigen::Vector3d>> world(submaps.size());
    parallel_chunks(submaps.size(), threads, [&](std::size_t s) { world[s] = place_all(s); });
    std::vector<std::unique_ptr<KdTree>> tree(submaps.size());
    parallel_chunks(submaps.size(), threads, [&](std::size_t s) {
      if (!world[s].empty()) tree[s] = std::make_unique<KdTree>(world[s]);
    });
    std::vector<std::vector<Correspondence>> per_job(jobs.size());
    parallel_chunks(jobs.size(), threads, [&](std::size_t j) {
      const auto [a, b] = jobs[j];
      if (!tree[a] || world[b].empty()) return;
      const std::size_t n = world[b].size();
      const std::size_t stride =
          std::max<std::size_t>(1, n / (8 * std::max(1, cfg.points_per_pair)));
      std::vector<std::pair<std::size_t, int>> matched;
      const double max_d2 = gate * gate;
      for (std::size_t i = 0; i < n; i += stride) {
        double d2 = 0;
        const int m = tree[a]->nearest(world[b][i], max_d2, &d2);
        if (m >= 0) matched.emplace_back(i, m);
      }
      const std::size_t take = std::min<std::size_t>(matched.size(), cfg.points_per_pair);
      for (std::size_t r = 0; r < take; ++r) {
        const auto [ib, ia] = matched[r * matched.size() / take];
        Correspondence c;
        c.ping_a = submaps[a].ping_of_point[ia];
        c.ping_b = submaps[b].ping_of_point[ib];
        const KnotInterp &wa = ping_w[c.ping_a], &wb = ping_w[c.ping_b];
        if (std::abs(wa.k - wb.k) <= 1) continue;  // would share a knot block (same stretch)
        const LocalPlane plane = local_plane(*tree[a], world[a], world[a][ia], cfg.normal_neighbors,
                                             4 * cfg.max_correspondence);
        if (plane.neighbours == 0) continue;
        const Eigen::Vector3d& nrm = plane.normal;
        const Eigen::Matrix3d S = world_covariance(q[a][ia], wa.yaw_dr, noise) / plane.neighbours +
                                  world_covariance(q[b][ib], wb.yaw_dr, noise);
        c.residual = {wa,
                      wb,
                      q[a][ia],
                      q[b][ib],
                      nrm,
                      plane.centroid - world[a][ia],
                      1.0 / std::sqrt(nrm.dot(S * nrm) + cfg.surface_sigma * cfg.surface_sigma)};
        per_job[j].push_back(c);
      }
    });
    std::vector<Correspondence> all;
    for (auto& v : per_job) all.insert(all.end(), v.begin(), v.end());
    return all;
  };
  auto surface_rms = [&](const std::vector<Correspondence>& cs) {
    double s = 0;
    for (const Correspondence& c : cs) {
      double r = 0;
      const auto &ka = model.knot, &kb = model.knot;
      const SurfaceResidual& f = c.residual;
      f(ka[f.wa.k].data(), ka[f.wa.k + 1].data(), kb[f.wb.k].data(), kb[f.wb.k + 1].data(),
        model.deviation.data(), &r);
      s += r * r / (f.inv_sigma * f.inv_sigma);
    }
    return cs.empty() ? 0.0 : std::sqrt(s / static_cast<double>(cs.size()));
  };

  std::vector<Correspondence> cs;
  const std::unique_ptr<ceres::LossFunction> surface_loss(make_loss(cfg));
  const std::unique_ptr<ceres::LossFunction> fix_loss(new ceres::CauchyLoss(cfg.fix_loss_scale));
  const int outers = std::max(1, cfg.outer_iterations);
  for (int outer = 0; outer < outers; ++outer) {
    const double f = outers == 1 ? 1.0 : static_cast<double>(outer) / (outers - 1);
    cs = find_correspondences(
        cfg.max_correspondence *
        std::pow(std::min(1.0, cfg.min_correspondence / cfg.max_correspondence), f));
    if (outer == 0) out.surface_rms_before = surface_rms(cs);

    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    const int K = model.knots();
    for (int k = 0; k < K; ++k) {
      problem.AddParameterBlock(model.knot[k].data(), kKnotSize);
      problem.AddParameterBlock(model.velocity_bias[k].data(), 2);
    }
    // The velocity bias starts from zero (a constant forward bias is the scale factor).
    problem.SetParameterBlockConstant(model.velocity_bias[0].data());
    // Gauge: without fixes the problem is invariant to a horizontal shift and a rotation of
    // everything; the first knot keeps the submap graph's position and heading.
    if (fixes.empty())
      problem.SetManifold(model.knot[0].data(), new ceres::SubsetManifold(kKnotSize, {0, 1, 3}));
    double* dev = model.deviation.data();
    problem.AddResidualBlock(refine_detail::PriorResidual<1>::Create(1.0, cfg.scale_prior), nullptr,
                             &model.scale);
    problem.AddResidualBlock(refine_detail::PriorResidual<1>::Create(0.0, cfg.depth_offset_prior),
                             nullptr, &model.depth_offset);
    problem.AddResidualBlock(
        refine_detail::PriorResidual<2>::Create(0.0, deg2rad(cfg.deviation_prior)), nullptr, dev);
    for (int k = 0; k + 1 < K; ++k) {
      const KnotInterval& iv = model.interval(k);
      const double dt = std::max(iv.dt, 1e-3);
      double* k0 = model.knot[k].data();
      double* k1 = model.knot[k + 1].data();
      problem.AddResidualBlock(refine_detail::DeadReckoningResidual::Create(
                                   iv, std::max(1e-3, cfg.velocity_noise * std::sqrt(dt))),
                               nullptr, k0, k1, model.velocity_bias[k].data(),
                               model.velocity_bias[k + 1].data(), &model.scale, dev);
      problem.AddResidualBlock(refine_detail::KnotWalkResidual::Create(
                                   std::max(1e-4, cfg.depth_walk * std::sqrt(dt)),
                                   std::max(1e-6, deg2rad(cfg.heading_bias_walk) * std::sqrt(dt))),
                               nullptr, k0, k1);
      problem.AddResidualBlock(refine_detail::VelocityWalkResidual::Create(
                                   std::max(1e-6, cfg.velocity_random_walk * std::sqrt(dt))),
                               nullptr, model.velocity_bias[k].data(),
                               model.velocity_bias[k + 1].data());
    }
    for (int k = 0; k < K; ++k)
      problem.AddResidualBlock(refine_detail::DepthResidual::Create(cfg.depth_sigma), nullptr,
                               model.knot[k].data(), &model.depth_offset);
    for (const AbsoluteFix& f : fixes) {
      if (f.time < survey.nav.front().time || f.time > survey.nav.back().time) continue;
      refine_detail::FixResidual r;
      r.w = model.at(f.time);
      r.fix = {f.x, f.y, std::isnan(f.depth) ? 0.0 : -f.depth};
      r.inv_sigma_h = 1.0 / f.sigma_h;
      r.inv_sigma_v = std::isnan(f.depth) ? 0.0 : 1.0 / f.sigma_v;
      problem.AddResidualBlock(refine_detail::FixResidual::Create(r), fix_loss.get(),
                               model.knot[r.w.k].data(), model.knot[r.w.k + 1].data(), dev);
    }
    for (const Correspondence& c : cs) {
      const SurfaceResidual& f = c.residual;
      problem.AddResidualBlock(SurfaceResidual::Create(f), surface_loss.get(),
                               model.knot[f.wa.k].data(), model.knot[f.wa.k + 1].data(),
                               model.knot[f.wb.k].data(), model.knot[f.wb.k + 1].data(), dev);
    }

    ceres::Solver::Options so;
    so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
    so.max_num_iterations = cfg.max_iterations;
    // Single-threaded evaluation: Ceres sums over threads in a run-dependent order (see
    // posegraph/pose_graph.cpp); the CHOLMOD threads are capped as there.
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    {
      const ScopedSolverThreads cholmod_threads(threads);
      ceres::Solve(so, &problem, &summary);
    }
    if (outer == 0) out.initial_cost = summary.initial_cost;
    out.final_cost = summary.final_cost;
    out.converged = summary.termination_type == ceres::CONVERGENCE;
    out.solver_iterations += static_cast<int>(summary.iterations.size()) - 1;
    out.message = summary.BriefReport();
    out.outer_iterations = outer + 1;
  }
  out.surface_residuals = cs.size();
  out.surface_rms_after = surface_rms(cs);

  // Fixes the robust loss treated as outliers.
  out.fixes_used = static_cast<int>(fixes.size());
  for (const AbsoluteFix& f : fixes) {
    const NavSample n = model.nav_at(f.time);
    double e2 = ((n.x - f.x) * (n.x - f.x) + (n.y - f.y) * (n.y - f.y)) / (f.sigma_h * f.sigma_h);
    if (!std::isnan(f.depth))
      e2 += (n.depth - f.depth) * (n.depth - f.depth) / (f.sigma_v * f.sigma_v);
    out.fix_outliers += std::sqrt(e2) > cfg.fix_loss_scale;
  }

  // Outputs: navigation, every sounding, anchor poses, the error model.
  out.nav.reserve(survey.nav.size());
  for (const NavSample& n : survey.nav) out.nav.push_back(model.nav_at(n.time));
  out.world_points.resize(submaps.size());
  parallel_chunks(submaps.size(), threads,
                  [&](std::size_t s) { out.world_points[s] = place_all(s); });
  for (const Submap& m : submaps)
    out.T_world_submap.push_back(vehicle_pose(model.nav_at(m.anchor_time)));
  DeadReckoningEstimate& e = out.estimate;
  e.dvl_scale_error = 1.0 / model.scale - 1.0;
  double beta_sum = 0, u2 = 0;
  for (int k = 0; k < model.knots(); ++k) {
    beta_sum += model.knot[k][3];
    u2 += model.velocity_bias[k][0] * model.velocity_bias[k][0] +
          model.velocity_bias[k][1] * model.velocity_bias[k][1];
  }
  e.heading_bias_deg = rad2deg(beta_sum / model.knots());
  e.heading_bias_start_deg = rad2deg(model.knot.front()[3]);
  e.heading_bias_end_deg = rad2deg(model.knot.back()[3]);
  e.deviation_cos_deg = rad2deg(model.deviation[0]);
  e.deviation_sin_deg = rad2deg(model.deviation[1]);
  e.depth_offset = model.depth_offset;
  e.velocity_bias_rms = std::sqrt(u2 / model.knots());
  out.ran = true;
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace slam
