#include "refine/trajectory_refinement.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cstdio>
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
using refine_detail::TriangleResidual;

// One sounding-to-surface correspondence: sounding b of the source swath against the plane
// of the target swath at its sounding a (`residual`), or against a triangle of the target's
// soundings (`triangle`, refinement.surface_model: triangle).
struct Correspondence {
  std::uint32_t ping_a = 0, ping_b = 0;
  bool is_triangle = false;
  SurfaceResidual residual;
  TriangleResidual triangle;

  // Residual at the trajectory `m` (whitened) and its parameter blocks' knots.
  double value(const TrajectoryModel& m) const {
    double r = 0;
    const auto& k = m.knot;
    if (is_triangle) {
      const TriangleResidual& f = triangle;
      f(k[f.wv[0].k].data(), k[f.wv[0].k + 1].data(), k[f.wb.k].data(), k[f.wb.k + 1].data(),
        m.deviation.data(), &r);
    } else {
      const SurfaceResidual& f = residual;
      f(k[f.wa.k].data(), k[f.wa.k + 1].data(), k[f.wb.k].data(), k[f.wb.k + 1].data(),
        m.deviation.data(), &r);
    }
    return r;
  }
  double inv_sigma() const { return is_triangle ? triangle.inv_sigma : residual.inv_sigma; }
};

// Three soundings of a target swath around a position and its barycentric coordinates there.
struct SurfaceTriangle {
  int v[3] = {-1, -1, -1};
  Eigen::Vector3d l = Eigen::Vector3d::Zero();
  bool ok() const { return v[0] >= 0; }
};

// 2-D cross product of the horizontal parts.
double cross_xy(const Eigen::Vector3d& u, const Eigen::Vector3d& w) {
  return u.x() * w.y() - u.y() * w.x();
}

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

// The refinement's state: the trajectory model, per ping its interpolation weights, per
// submap its soundings in their ping's vehicle frame; the steps of refine_trajectory.
class Refiner {
 public:
  Refiner(const Survey& survey, const std::vector<Submap>& submaps,
          const std::vector<std::pair<int, int>>& overlaps, const std::vector<NavSample>& nav_init,
          const RefinementConfig& cfg, const PointNoiseConfig& noise, int threads);

  /// Every sounding of submap s in the world at the current trajectory.
  std::vector<Eigen::Vector3d> place_all(std::size_t s) const;
  /// Correspondences at the current trajectory, for every job (fixed slots: deterministic).
  std::vector<Correspondence> find_correspondences(double gate) const;
  /// [m] RMS point-to-plane distance of `cs` at the current trajectory.
  double surface_rms(const std::vector<Correspondence>& cs) const;
  /// [m] per held-out sounding (a fixed sample of both directions of every held-out pair),
  /// its point-to-plane distance at the current trajectory; NaN: nothing within `gate`.
  std::vector<double> holdout_distances(double gate) const;
  int holdout_pairs() const { return static_cast<int>(holdout_jobs_.size() / 2); }
  /// The held-out pairs join the residuals (after the test: the kept trajectory uses them).
  void restore_holdout() {
    jobs_.insert(jobs_.end(), holdout_jobs_.begin(), holdout_jobs_.end());
    holdout_jobs_.clear();
  }
  /// [m] distance of p from target a's surface (the configured model) near its sounding ia,
  /// `nearest` (the distance to ia) where the model has no surface there.
  double surface_distance(int a, const KdTree& tree_a, const std::vector<Eigen::Vector3d>& world_a,
                          int ia, const Eigen::Vector3d& p, double nearest) const;
  /// One solve of the trajectory against the correspondences `cs` and the fixes.
  ceres::Solver::Summary solve(const std::vector<Correspondence>& cs,
                               const std::vector<AbsoluteFix>& fixes,
                               ceres::LossFunction* surface_loss, ceres::LossFunction* fix_loss);

  TrajectoryModel model;

 private:
  std::vector<Correspondence> job_correspondences(int a, int b, const KdTree& tree_a,
                                                  const std::vector<Eigen::Vector3d>& world_a,
                                                  const std::vector<Eigen::Vector3d>& world_b,
                                                  double gate) const;
  SurfaceTriangle triangle_at(int a, const KdTree& tree_a,
                              const std::vector<Eigen::Vector3d>& world_a, int ia,
                              const Eigen::Vector3d& p) const;
  void add_states(ceres::Problem& problem, bool free_gauge);
  void add_priors(ceres::Problem& problem);
  void add_motion_residuals(ceres::Problem& problem);
  void add_fix_residuals(ceres::Problem& problem, const std::vector<AbsoluteFix>& fixes,
                         ceres::LossFunction* loss);
  void add_surface_residuals(ceres::Problem& problem, const std::vector<Correspondence>& cs,
                             ceres::LossFunction* loss);

  const Survey& survey_;
  const std::vector<Submap>& submaps_;
  const RefinementConfig& cfg_;
  const PointNoiseConfig& noise_;
  const int threads_;
  std::vector<KnotInterp> ping_w_;               // per ping
  std::vector<std::vector<Eigen::Vector3d>> q_;  // per submap, per sounding: vehicle frame
  std::vector<std::pair<int, int>> jobs_;  // (target, source), both directions of every overlap
  std::vector<std::pair<int, int>> holdout_jobs_;  // the same for the held-out pairs
};

Refiner::Refiner(const Survey& survey, const std::vector<Submap>& submaps,
                 const std::vector<std::pair<int, int>>& overlaps,
                 const std::vector<NavSample>& nav_init, const RefinementConfig& cfg,
                 const PointNoiseConfig& noise, int threads)
    : model(survey.nav, cfg.knot_spacing),
      survey_(survey),
      submaps_(submaps),
      cfg_(cfg),
      noise_(noise),
      threads_(threads) {
  model.initialise(nav_init);
  ping_w_.resize(survey.pings.size());
  parallel_for(survey.pings.size(), threads,
               [&](std::size_t i) { ping_w_[i] = model.at(survey.pings[i].time); });
  q_.resize(submaps.size());
  parallel_chunks(submaps.size(), threads,
                  [&](std::size_t s) { q_[s] = vehicle_points(submaps[s], survey); });
  // Every holdout_every-th pair is held out of the residuals for the acceptance test.
  const int every = cfg.holdout_every;
  for (std::size_t i = 0; i < overlaps.size(); ++i) {
    const auto [a, b] = overlaps[i];
    auto& to = every > 0 && static_cast<int>(i % every) == every - 1 ? holdout_jobs_ : jobs_;
    to.emplace_back(a, b), to.emplace_back(b, a);
  }
}

std::vector<double> Refiner::holdout_distances(double gate) const {
  std::vector<std::vector<double>> per_job(holdout_jobs_.size());
  parallel_chunks(holdout_jobs_.size(), threads_, [&](std::size_t j) {
    const auto [a, b] = holdout_jobs_[j];
    const std::vector<Eigen::Vector3d> world_a = place_all(a), world_b = place_all(b);
    const std::size_t n = world_b.size();
    const std::size_t stride =
        std::max<std::size_t>(1, n / (2 * std::max(1, cfg_.points_per_pair)));
    if (world_a.empty()) {
      per_job[j].assign((n + stride - 1) / stride, std::nan(""));
      return;
    }
    const KdTree tree(world_a);
    for (std::size_t i = 0; i < n; i += stride) {
      double d2 = 0, d = std::nan("");
      const int m = tree.nearest(world_b[i], gate * gate, &d2);
      if (m >= 0) d = surface_distance(a, tree, world_a, m, world_b[i], std::sqrt(d2));
      per_job[j].push_back(d);
    }
  });
  std::vector<double> all;
  for (const auto& v : per_job) all.insert(all.end(), v.begin(), v.end());
  return all;
}

std::vector<Eigen::Vector3d> Refiner::place_all(std::size_t s) const {
  std::vector<Eigen::Vector3d> w(q_[s].size());
  for (std::size_t i = 0; i < w.size(); ++i)
    w[i] = model.place(ping_w_[submaps_[s].ping_of_point[i]], q_[s][i]);
  return w;
}

std::vector<Correspondence> Refiner::find_correspondences(double gate) const {
  std::vector<std::vector<Eigen::Vector3d>> world(submaps_.size());
  parallel_chunks(submaps_.size(), threads_, [&](std::size_t s) { world[s] = place_all(s); });
  std::vector<std::unique_ptr<KdTree>> tree(submaps_.size());
  parallel_chunks(submaps_.size(), threads_, [&](std::size_t s) {
    if (!world[s].empty()) tree[s] = std::make_unique<KdTree>(world[s]);
  });
  std::vector<std::vector<Correspondence>> per_job(jobs_.size());
  parallel_chunks(jobs_.size(), threads_, [&](std::size_t j) {
    const auto [a, b] = jobs_[j];
    if (!tree[a] || world[b].empty()) return;
    per_job[j] = job_correspondences(a, b, *tree[a], world[a], world[b], gate);
  });
  std::vector<Correspondence> all;
  for (auto& v : per_job) all.insert(all.end(), v.begin(), v.end());
  return all;
}

// Source b's soundings against target a's surface: the nearest target sounding within
// `gate` of every stride-th source sounding, points_per_pair of those taken evenly; each
// kept if its pings are more than a knot apart and the target has a plane there, weighted
// by both soundings' noise across that plane.
std::vector<Correspondence> Refiner::job_correspondences(
    int a, int b, const KdTree& tree_a, const std::vector<Eigen::Vector3d>& world_a,
    const std::vector<Eigen::Vector3d>& world_b, double gate) const {
  const std::size_t n = world_b.size();
  const std::size_t stride = std::max<std::size_t>(1, n / (8 * std::max(1, cfg_.points_per_pair)));
  std::vector<std::pair<std::size_t, int>> matched;
  const double max_d2 = gate * gate;
  for (std::size_t i = 0; i < n; i += stride) {
    double d2 = 0;
    const int m = tree_a.nearest(world_b[i], max_d2, &d2);
    if (m >= 0) matched.emplace_back(i, m);
  }
  std::vector<Correspondence> out;
  const std::size_t take = std::min<std::size_t>(matched.size(), cfg_.points_per_pair);
  for (std::size_t r = 0; r < take; ++r) {
    const auto [ib, ia] = matched[r * matched.size() / take];
    Correspondence c;
    c.ping_a = submaps_[a].ping_of_point[ia];
    c.ping_b = submaps_[b].ping_of_point[ib];
    const KnotInterp &wa = ping_w_[c.ping_a], &wb = ping_w_[c.ping_b];
    if (std::abs(wa.k - wb.k) <= 1) continue;  // would share a knot block (same stretch)
    if (cfg_.surface_model == RefineSurface::kTriangle) {
      const SurfaceTriangle t = triangle_at(a, tree_a, world_a, ia, world_b[ib]);
      if (!t.ok()) continue;
      const Eigen::Vector3d &v0 = world_a[t.v[0]], &v1 = world_a[t.v[1]], &v2 = world_a[t.v[2]];
      const Eigen::Vector3d nrm = (v1 - v0).cross(v2 - v0).normalized();
      c.is_triangle = true;
      TriangleResidual& f = c.triangle;
      double var = nrm.dot(world_covariance(q_[b][ib], wb.yaw_dr, noise_) * nrm) +
                   cfg_.surface_sigma * cfg_.surface_sigma;
      for (int i = 0; i < 3; ++i) {
        const KnotInterp& wv = ping_w_[submaps_[a].ping_of_point[t.v[i]]];
        f.wv[i] = wv;
        f.qv[i] = q_[a][t.v[i]];
        var += t.l[i] * t.l[i] * nrm.dot(world_covariance(f.qv[i], wv.yaw_dr, noise_) * nrm);
      }
      f.wb = wb;
      f.qb = q_[b][ib];
      f.inv_sigma = 1.0 / std::sqrt(var);
      out.push_back(c);
      continue;
    }
    const LocalPlane plane = local_plane(tree_a, world_a, world_a[ia], cfg_.normal_neighbors,
                                         4 * cfg_.max_correspondence);
    if (plane.neighbours == 0) continue;
    const Eigen::Vector3d& nrm = plane.normal;
    const Eigen::Matrix3d S = world_covariance(q_[a][ia], wa.yaw_dr, noise_) / plane.neighbours +
                              world_covariance(q_[b][ib], wb.yaw_dr, noise_);
    c.residual = {wa,
                  wb,
                  q_[a][ia],
                  q_[b][ib],
                  nrm,
                  plane.centroid - world_a[ia],
                  1.0 / std::sqrt(nrm.dot(S * nrm) + cfg_.surface_sigma * cfg_.surface_sigma)};
    out.push_back(c);
  }
  return out;
}

// The triangle of target a's soundings under position p, ia the sounding nearest to p:
// among the nearest soundings of p on ia's ping and on the nearest other ping of the same
// knot interval (adjacent beams of adjacent pings), the three, on both pings, whose
// horizontal triangle contains p best (largest smallest barycentric coordinate; p a
// quarter of the triangle outside it at most). None if the swath has no such triangle.
SurfaceTriangle Refiner::triangle_at(int a, const KdTree& tree_a,
                                     const std::vector<Eigen::Vector3d>& world_a, int ia,
                                     const Eigen::Vector3d& p) const {
  constexpr int kCandidates = 12;
  int idx[kCandidates];
  double d2[kCandidates];
  const int found = tree_a.knn(p, kCandidates, idx, d2);
  const std::vector<std::uint32_t>& ping = submaps_[a].ping_of_point;
  const std::uint32_t pa = ping[ia];
  const int ka = ping_w_[pa].k;
  std::int64_t other = -1;
  for (int i = 0; i < found && other < 0; ++i)
    if (ping[idx[i]] != pa && ping_w_[ping[idx[i]]].k == ka) other = ping[idx[i]];
  SurfaceTriangle best;
  if (other < 0) return best;
  std::vector<int> cand;
  for (int i = 0; i < found; ++i)
    if (ping[idx[i]] == pa || ping[idx[i]] == other) cand.push_back(idx[i]);
  double best_score = -0.25;
  const std::size_t n = cand.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        const int v[3] = {cand[i], cand[j], cand[k]};
        const bool on_pa = ping[v[0]] == pa || ping[v[1]] == pa || ping[v[2]] == pa;
        const bool on_other = ping[v[0]] == other || ping[v[1]] == other || ping[v[2]] == other;
        if (!on_pa || !on_other) continue;
        const Eigen::Vector3d &A = world_a[v[0]], &B = world_a[v[1]], &C = world_a[v[2]];
        const double d = cross_xy(B - A, C - A);
        if (std::abs(d) < 1e-3) continue;  // [m^2] degenerate (beams of one ping in a line)
        const double lb = cross_xy(p - A, C - A) / d, lc = cross_xy(B - A, p - A) / d;
        const Eigen::Vector3d l(1 - lb - lc, lb, lc);
        if (l.minCoeff() <= best_score) continue;
        best_score = l.minCoeff();
        // Counter-clockwise seen from above: the normal points up.
        best.v[0] = v[0], best.v[1] = d > 0 ? v[1] : v[2], best.v[2] = d > 0 ? v[2] : v[1];
        best.l = d > 0 ? l : Eigen::Vector3d(l[0], l[2], l[1]);
      }
  return best;
}

double Refiner::surface_distance(int a, const KdTree& tree_a,
                                 const std::vector<Eigen::Vector3d>& world_a, int ia,
                                 const Eigen::Vector3d& p, double nearest) const {
  if (cfg_.surface_model == RefineSurface::kTriangle) {
    const SurfaceTriangle t = triangle_at(a, tree_a, world_a, ia, p);
    if (!t.ok()) return nearest;
    const Eigen::Vector3d &v0 = world_a[t.v[0]], &v1 = world_a[t.v[1]], &v2 = world_a[t.v[2]];
    return std::abs((v1 - v0).cross(v2 - v0).normalized().dot(p - v0));
  }
  const LocalPlane plane =
      local_plane(tree_a, world_a, world_a[ia], cfg_.normal_neighbors, 4 * cfg_.max_correspondence);
  return plane.neighbours == 0 ? nearest : std::abs(plane.normal.dot(p - plane.centroid));
}

double Refiner::surface_rms(const std::vector<Correspondence>& cs) const {
  double s = 0;
  for (const Correspondence& c : cs) {
    const double r = c.value(model);
    s += r * r / (c.inv_sigma() * c.inv_sigma());
  }
  return cs.empty() ? 0.0 : std::sqrt(s / static_cast<double>(cs.size()));
}

ceres::Solver::Summary Refiner::solve(const std::vector<Correspondence>& cs,
                                      const std::vector<AbsoluteFix>& fixes,
                                      ceres::LossFunction* surface_loss,
                                      ceres::LossFunction* fix_loss) {
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  add_states(problem, fixes.empty());
  add_priors(problem);
  add_motion_residuals(problem);
  add_fix_residuals(problem, fixes, fix_loss);
  add_surface_residuals(problem, cs, surface_loss);

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  so.max_num_iterations = cfg_.max_iterations;
  // Single-threaded evaluation: Ceres sums over threads in a run-dependent order (see
  // posegraph/pose_graph.cpp); the CHOLMOD threads are capped as there.
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  {
    const ScopedSolverThreads cholmod_threads(threads_);
    ceres::Solve(so, &problem, &summary);
  }
  return summary;
}

// Knot states and velocity biases; the velocity bias starts from zero (a constant forward
// bias is the scale factor). Gauge: without fixes (`free_gauge`) the problem is invariant
// to a horizontal shift and a rotation of everything; the first knot keeps the submap
// graph's position and heading.
void Refiner::add_states(ceres::Problem& problem, bool free_gauge) {
  const int K = model.knots();
  for (int k = 0; k < K; ++k) {
    problem.AddParameterBlock(model.knot[k].data(), kKnotSize);
    problem.AddParameterBlock(model.velocity_bias[k].data(), 2);
  }
  problem.SetParameterBlockConstant(model.velocity_bias[0].data());
  if (free_gauge)
    problem.SetManifold(model.knot[0].data(), new ceres::SubsetManifold(kKnotSize, {0, 1, 3}));
}

// Priors on the global states: scale, depth offset, compass deviation.
void Refiner::add_priors(ceres::Problem& problem) {
  problem.AddResidualBlock(refine_detail::PriorResidual<1>::Create(1.0, cfg_.scale_prior), nullptr,
                           &model.scale);
  problem.AddResidualBlock(refine_detail::PriorResidual<1>::Create(0.0, cfg_.depth_offset_prior),
                           nullptr, &model.depth_offset);
  problem.AddResidualBlock(
      refine_detail::PriorResidual<2>::Create(0.0, deg2rad(cfg_.deviation_prior)), nullptr,
      model.deviation.data());
}

// Per knot interval: the dead reckoning, the random walks of the knot corrections and of
// the velocity bias (sigmas growing with sqrt(dt)); per knot: the depth sensor.
void Refiner::add_motion_residuals(ceres::Problem& problem) {
  const int K = model.knots();
  double* dev = model.deviation.data();
  for (int k = 0; k + 1 < K; ++k) {
    const KnotInterval& iv = model.interval(k);
    const double dt = std::max(iv.dt, 1e-3);
    double* k0 = model.knot[k].data();
    double* k1 = model.knot[k + 1].data();
    problem.AddResidualBlock(refine_detail::DeadReckoningResidual::Create(
                                 iv, std::max(1e-3, cfg_.velocity_noise * std::sqrt(dt))),
                             nullptr, k0, k1, model.velocity_bias[k].data(),
                             model.velocity_bias[k + 1].data(), &model.scale, dev);
    problem.AddResidualBlock(refine_detail::KnotWalkResidual::Create(
                                 std::max(1e-4, cfg_.depth_walk * std::sqrt(dt)),
                                 std::max(1e-6, deg2rad(cfg_.heading_bias_walk) * std::sqrt(dt))),
                             nullptr, k0, k1);
    problem.AddResidualBlock(refine_detail::VelocityWalkResidual::Create(
                                 std::max(1e-6, cfg_.velocity_random_walk * std::sqrt(dt))),
                             nullptr, model.velocity_bias[k].data(),
                             model.velocity_bias[k + 1].data());
  }
  for (int k = 0; k < K; ++k)
    problem.AddResidualBlock(refine_detail::DepthResidual::Create(cfg_.depth_sigma), nullptr,
                             model.knot[k].data(), &model.depth_offset);
}

// The absolute fixes within the navigation's span (a fix without depth: horizontal only).
void Refiner::add_fix_residuals(ceres::Problem& problem, const std::vector<AbsoluteFix>& fixes,
                                ceres::LossFunction* loss) {
  for (const AbsoluteFix& f : fixes) {
    if (f.time < survey_.nav.front().time || f.time > survey_.nav.back().time) continue;
    refine_detail::FixResidual r;
    r.w = model.at(f.time);
    r.fix = {f.x, f.y, std::isnan(f.depth) ? 0.0 : -f.depth};
    r.inv_sigma_h = 1.0 / f.sigma_h;
    r.inv_sigma_v = std::isnan(f.depth) ? 0.0 : 1.0 / f.sigma_v;
    problem.AddResidualBlock(refine_detail::FixResidual::Create(r), loss, model.knot[r.w.k].data(),
                             model.knot[r.w.k + 1].data(), model.deviation.data());
  }
}

void Refiner::add_surface_residuals(ceres::Problem& problem, const std::vector<Correspondence>& cs,
                                    ceres::LossFunction* loss) {
  for (const Correspondence& c : cs) {
    if (c.is_triangle) {
      const TriangleResidual& f = c.triangle;
      problem.AddResidualBlock(TriangleResidual::Create(f), loss, model.knot[f.wv[0].k].data(),
                               model.knot[f.wv[0].k + 1].data(), model.knot[f.wb.k].data(),
                               model.knot[f.wb.k + 1].data(), model.deviation.data());
      continue;
    }
    const SurfaceResidual& f = c.residual;
    problem.AddResidualBlock(SurfaceResidual::Create(f), loss, model.knot[f.wa.k].data(),
                             model.knot[f.wa.k + 1].data(), model.knot[f.wb.k].data(),
                             model.knot[f.wb.k + 1].data(), model.deviation.data());
  }
}

// Fixes the robust loss treated as outliers: whitened residual above fix_loss_scale.
int count_fix_outliers(const TrajectoryModel& model, const std::vector<AbsoluteFix>& fixes,
                       const RefinementConfig& cfg) {
  int outliers = 0;
  for (const AbsoluteFix& f : fixes) {
    const NavSample n = model.nav_at(f.time);
    double e2 = ((n.x - f.x) * (n.x - f.x) + (n.y - f.y) * (n.y - f.y)) / (f.sigma_h * f.sigma_h);
    if (!std::isnan(f.depth))
      e2 += (n.depth - f.depth) * (n.depth - f.depth) / (f.sigma_v * f.sigma_v);
    outliers += std::sqrt(e2) > cfg.fix_loss_scale;
  }
  return outliers;
}

// The error model the refined trajectory implies.
DeadReckoningEstimate dead_reckoning_estimate(const TrajectoryModel& model) {
  DeadReckoningEstimate e;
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
  return e;
}

// The held-out soundings at the graph's and the refined trajectory: those matched at either,
// each distance clamped at `gate`; the refined one is kept if its RMS is not larger.
RefinementAcceptance accept(const std::vector<double>& graph, const std::vector<double>& refined,
                            int pairs, double gate) {
  RefinementAcceptance a;
  a.holdout_pairs = pairs;
  double sg = 0, sr = 0;
  for (std::size_t i = 0; i < graph.size() && i < refined.size(); ++i) {
    if (std::isnan(graph[i]) && std::isnan(refined[i])) continue;
    const double g = std::isnan(graph[i]) ? gate : std::min(graph[i], gate);
    const double r = std::isnan(refined[i]) ? gate : std::min(refined[i], gate);
    sg += g * g, sr += r * r, ++a.holdout_soundings;
  }
  if (a.holdout_soundings < 50) {
    a.accepted = false;
    a.reason = "too few held-out soundings to test (" + std::to_string(a.holdout_soundings) +
               " in " + std::to_string(pairs) + " held-out pairs): the submap graph is kept";
    return a;
  }
  a.tested = true;
  a.rms_graph = std::sqrt(sg / static_cast<double>(a.holdout_soundings));
  a.rms_refined = std::sqrt(sr / static_cast<double>(a.holdout_soundings));
  a.accepted = a.rms_refined <= a.rms_graph;
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "held-out soundings %.4f m refined vs %.4f m graph (%zu in %d pairs)",
                a.rms_refined, a.rms_graph, a.holdout_soundings, pairs);
  a.reason = std::string(buf) +
             (a.accepted ? ": refined trajectory kept" : ": worse, the submap graph is kept");
  return a;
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
  Refiner refiner(survey, submaps, overlaps, nav_init, cfg, noise, threads);
  TrajectoryModel& model = refiner.model;
  out.knots = model.knots();

  const bool test = cfg.holdout_every > 0;
  const std::vector<double> holdout_graph =
      test ? refiner.holdout_distances(cfg.min_correspondence) : std::vector<double>{};

  // Outer iterations: correspondences found again at the current trajectory, their gate
  // shrinking geometrically from max_correspondence to min_correspondence, then a solve.
  std::vector<Correspondence> cs;
  const std::unique_ptr<ceres::LossFunction> surface_loss(make_loss(cfg));
  const std::unique_ptr<ceres::LossFunction> fix_loss(new ceres::CauchyLoss(cfg.fix_loss_scale));
  const int outers = std::max(1, cfg.outer_iterations);
  for (int outer = 0; outer < outers; ++outer) {
    const double f = outers == 1 ? 1.0 : static_cast<double>(outer) / (outers - 1);
    cs = refiner.find_correspondences(
        cfg.max_correspondence *
        std::pow(std::min(1.0, cfg.min_correspondence / cfg.max_correspondence), f));
    if (outer == 0) out.surface_rms_before = refiner.surface_rms(cs);
    const ceres::Solver::Summary summary =
        refiner.solve(cs, fixes, surface_loss.get(), fix_loss.get());
    if (outer == 0) out.initial_cost = summary.initial_cost;
    out.final_cost = summary.final_cost;
    out.converged = summary.termination_type == ceres::CONVERGENCE;
    out.solver_iterations += static_cast<int>(summary.iterations.size()) - 1;
    out.message = summary.BriefReport();
    out.outer_iterations = outer + 1;
  }
  out.surface_residuals = cs.size();
  out.surface_rms_after = refiner.surface_rms(cs);
  out.fixes_used = static_cast<int>(fixes.size());
  out.fix_outliers = count_fix_outliers(model, fixes, cfg);
  if (test) {
    out.acceptance = accept(holdout_graph, refiner.holdout_distances(cfg.min_correspondence),
                            refiner.holdout_pairs(), cfg.min_correspondence);
    // Kept: solved again with every pair (as cross-validation refits on all the data),
    // from the tested trajectory, at the final gate.
    if (out.acceptance.accepted) {
      refiner.restore_holdout();
      for (int again = 0; again < 2; ++again) {
        cs = refiner.find_correspondences(cfg.min_correspondence);
        const ceres::Solver::Summary summary =
            refiner.solve(cs, fixes, surface_loss.get(), fix_loss.get());
        out.final_cost = summary.final_cost;
        out.converged = summary.termination_type == ceres::CONVERGENCE;
        out.solver_iterations += static_cast<int>(summary.iterations.size()) - 1;
        out.message = summary.BriefReport();
      }
      out.surface_residuals = cs.size();
      out.surface_rms_after = refiner.surface_rms(cs);
      out.fix_outliers = count_fix_outliers(model, fixes, cfg);
    }
  }

  // Outputs: navigation, every sounding, anchor poses, the error model.
  out.nav.reserve(survey.nav.size());
  for (const NavSample& n : survey.nav) out.nav.push_back(model.nav_at(n.time));
  out.world_points.resize(submaps.size());
  parallel_chunks(submaps.size(), threads,
                  [&](std::size_t s) { out.world_points[s] = refiner.place_all(s); });
  for (const Submap& m : submaps)
    out.T_world_submap.push_back(vehicle_pose(model.nav_at(m.anchor_time)));
  out.estimate = dead_reckoning_estimate(model);
  out.ran = true;
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace slam
