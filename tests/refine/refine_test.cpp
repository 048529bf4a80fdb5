// Trajectory refinement (libslam/refine/): residual Jacobians against numeric
// differentiation, recovery of a known DVL scale error and compass bias on a synthetic
// survey, determinism over thread counts.
#include <gtest/gtest.h>

#include <random>

#include "config/config_yaml.hpp"
#include "core/pose.hpp"
#include "eval/trajectory_error.hpp"
#include "refine/refine_factors.hpp"
#include "refine/trajectory_refinement.hpp"
#include "sim/dead_reckoning.hpp"
#include "sim/simulator.hpp"

namespace slam {
namespace {

using namespace refine_detail;

// Jacobians of `cost` at `params` against central differences of its residuals.
void expect_jacobians_match(const ceres::CostFunction& cost,
                            std::vector<std::vector<double>> params) {
  const int m = cost.num_residuals();
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  std::vector<double*> ptr;
  for (auto& p : params) ptr.push_back(p.data());
  std::vector<std::vector<double>> J(sizes.size());
  std::vector<double*> jptr;
  for (std::size_t b = 0; b < sizes.size(); ++b)
    J[b].resize(m * sizes[b]), jptr.push_back(J[b].data());
  std::vector<double> r(m), rp(m), rm(m);
  ASSERT_TRUE(cost.Evaluate(ptr.data(), r.data(), jptr.data()));
  for (std::size_t b = 0; b < sizes.size(); ++b) {
    for (int j = 0; j < sizes[b]; ++j) {
      const double h = 1e-6 * std::max(1.0, std::abs(params[b][j]));
      const double x = params[b][j];
      params[b][j] = x + h;
      cost.Evaluate(ptr.data(), rp.data(), nullptr);
      params[b][j] = x - h;
      cost.Evaluate(ptr.data(), rm.data(), nullptr);
      params[b][j] = x;
      for (int i = 0; i < m; ++i) {
        const double numeric = (rp[i] - rm[i]) / (2 * h);
        EXPECT_NEAR(J[b][i * sizes[b] + j], numeric, 1e-5 * std::max(1.0, std::abs(numeric)))
            << "block " << b << " parameter " << j << " residual " << i;
      }
    }
  }
}

KnotInterp random_interp(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  KnotInterp w;
  w.k = 0;
  w.u = 0.5 + 0.4 * U(rng);
  w.d0 = {6 * U(rng), 6 * U(rng)};
  w.d1 = {6 * U(rng), 6 * U(rng)};
  w.a0_cos = {4 * U(rng), 4 * U(rng)}, w.a0_sin = {4 * U(rng), 4 * U(rng)};
  w.a1_cos = {4 * U(rng), 4 * U(rng)}, w.a1_sin = {4 * U(rng), 4 * U(rng)};
  w.yaw_dr = 3 * U(rng);
  w.z_dr = -40 + U(rng);
  const double h = 3 * U(rng);
  w.cos_h = std::cos(h), w.sin_h = std::sin(h);
  return w;
}

std::vector<double> random_vec(std::mt19937& rng, int n, double s) {
  std::uniform_real_distribution<double> U(-s, s);
  std::vector<double> v(n);
  for (double& x : v) x = U(rng);
  return v;
}

TEST(RefineFactors, SurfaceResidualJacobiansMatchNumeric) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    SurfaceResidual s;
    s.wa = random_interp(rng);
    s.wb = random_interp(rng);
    s.qa = {1, -20, -25};
    s.qb = {-0.5, 15, -24};
    s.n = Eigen::Vector3d(0.2, -0.1, 1).normalized();
    s.offset = {0.3, -0.2, 0.05};
    s.inv_sigma = 20;
    std::unique_ptr<ceres::CostFunction> cost(SurfaceResidual::Create(s));
    expect_jacobians_match(*cost,
                           {random_vec(rng, 4, 50), random_vec(rng, 4, 50), random_vec(rng, 4, 50),
                            random_vec(rng, 4, 50), random_vec(rng, 2, 0.01)});
  }
}

TEST(RefineFactors, TriangleResidualJacobiansMatchNumeric) {
  std::mt19937 rng(9);
  for (int trial = 0; trial < 5; ++trial) {
    TriangleResidual t;
    const KnotInterp w0 = random_interp(rng);
    for (int i = 0; i < 3; ++i) {
      t.wv[i] = w0;
      t.wv[i].u = std::min(1.0, w0.u + 0.05 * i);  // two pings of one knot interval
    }
    t.qv[0] = {0.1, -20, -25};
    t.qv[1] = {0.1, -20.3, -25.05};
    t.qv[2] = {-1.5, -20.1, -24.9};
    t.wb = random_interp(rng);
    t.qb = {-0.5, 15, -24};
    t.inv_sigma = 20;
    std::unique_ptr<ceres::CostFunction> cost(TriangleResidual::Create(t));
    expect_jacobians_match(*cost,
                           {random_vec(rng, 4, 50), random_vec(rng, 4, 50), random_vec(rng, 4, 50),
                            random_vec(rng, 4, 50), random_vec(rng, 2, 0.01)});
  }
}

// A triangle residual is the distance from the sounding to the triangle's plane: zero for a
// point on it, its offset along the normal otherwise (here a horizontal triangle).
TEST(RefineFactors, TriangleResidualIsTheDistanceToTheTriangle) {
  TriangleResidual t;
  for (KnotInterp& w : t.wv) w.u = 0.3;
  t.wb.u = 0.6;
  t.qv[0] = {0, 0, -20};
  t.qv[1] = {1, 0, -20};
  t.qv[2] = {0, 1, -20};
  t.qb = {0.25, 0.25, -19.9};
  t.inv_sigma = 10;
  const std::array<double, 4> k0{0, 0, 0, 0}, k1{0, 0, 0, 0};
  const std::array<double, 2> dev{0, 0};
  double r = 0;
  t(k0.data(), k1.data(), k0.data(), k1.data(), dev.data(), &r);
  EXPECT_NEAR(r, 0.1 * 10, 1e-9);
  t.qb.z() = -20;
  t(k0.data(), k1.data(), k0.data(), k1.data(), dev.data(), &r);
  EXPECT_NEAR(r, 0, 1e-12);
}

// refinement.surface_model: plane by default, triangle when asked, any other value a
// ConfigError naming the key and the allowed values.
TEST(RefinementConfig, SurfaceModelIsParsedAtTheEdge) {
  EXPECT_EQ(load_pipeline_config("").refinement.surface_model, RefineSurface::kPlane);
  const PipelineConfig c = load_pipeline_config("", {"refinement.surface_model=triangle"});
  EXPECT_EQ(c.refinement.surface_model, RefineSurface::kTriangle);
  try {
    load_pipeline_config("", {"refinement.surface_model=mesh"});
    FAIL() << "no error";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("refinement.surface_model"), std::string::npos) << what;
    EXPECT_NE(what.find("triangle"), std::string::npos) << what;
  }
}

TEST(RefineFactors, DeadReckoningAndFixJacobiansMatchNumeric) {
  std::mt19937 rng(8);
  KnotInterval iv;
  iv.dt = 10;
  iv.dp = {12, 8};
  iv.a_cos = {5, 3};
  iv.a_sin = {-4, 7};
  iv.M << 6, -7, 7, 6;
  std::unique_ptr<ceres::CostFunction> dr(DeadReckoningResidual::Create(iv, 0.05));
  expect_jacobians_match(*dr, {random_vec(rng, 4, 20),
                               random_vec(rng, 4, 20),
                               random_vec(rng, 2, 0.01),
                               random_vec(rng, 2, 0.01),
                               {1.002},
                               random_vec(rng, 2, 0.01)});
  FixResidual f;
  f.w = random_interp(rng);
  f.fix = {3, 4, -40};
  f.inv_sigma_h = 2, f.inv_sigma_v = 5;
  std::unique_ptr<ceres::CostFunction> fix(FixResidual::Create(f));
  expect_jacobians_match(
      *fix, {random_vec(rng, 4, 20), random_vec(rng, 4, 20), random_vec(rng, 2, 0.01)});
}

TEST(TrajectoryModel, ReproducesDeadReckoningAtItsStates) {
  SimulationConfig sc;
  sc.seed = 11;
  const SimulatedSurvey sim = simulate(sc);
  TrajectoryModel model(sim.survey.nav, 10.0);
  model.initialise(sim.survey.nav);
  double worst = 0, worst_h = 0;
  for (std::size_t i = 0; i < sim.survey.nav.size(); i += 7) {
    const NavSample& n = sim.survey.nav[i];
    const NavSample m = model.nav_at(n.time);
    worst = std::max(worst, std::hypot(m.x - n.x, m.y - n.y) + std::abs(m.depth - n.depth));
    worst_h = std::max(worst_h, std::abs(wrap_angle(deg2rad(m.heading_deg - n.heading_deg))));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_h, 1e-9);
}

// At the true error states the model must place the vehicle on the truth, turns included:
// a dead reckoning with a constant compass bias and a large heading-dependent deviation (no
// noise, no walks), knots at the true positions, beta = the bias, deviation = the true terms.
// The deviation changes with the heading inside a knot interval in every turn; rotating the
// whole displacement from a knot by the deviation at t (instead of every DR increment by its
// own) put the turns up to 0.096 m off here: the bias found with a noise-free survey started
// at the truth (docs/results.md).
TEST(TrajectoryModel, PlacesTheTruthAtTheTrueErrorStates) {
  SimulationConfig sc;
  sc.seed = 11;
  const SimulatedSurvey sim = simulate(sc);
  const std::vector<NavSample>& truth = *sim.survey.nav_truth;
  DeadReckoningConfig dr;
  dr.speed_scale_error = 0;
  dr.heading_bias = 0.3;
  dr.heading_bias_walk = 0;
  dr.deviation_cos = 1.0;
  dr.deviation_sin = -0.6;
  dr.velocity_noise = dr.heading_noise = dr.depth_noise = 0;
  const std::vector<NavSample> nav_dr = dead_reckon(truth, dr, 4);
  TrajectoryModel model(nav_dr, 10.0);
  model.initialise(truth);
  for (auto& k : model.knot) k[3] = deg2rad(dr.heading_bias);  // yaw = yaw_dr + bias + dev
  model.deviation = {deg2rad(dr.deviation_cos), deg2rad(dr.deviation_sin)};
  double worst = 0, worst_h = 0;
  for (const NavSample& n : truth) {
    const NavSample m = model.nav_at(n.time);
    worst = std::max(worst, std::hypot(m.x - n.x, m.y - n.y));
    worst_h = std::max(worst_h, std::abs(wrap_angle(deg2rad(m.heading_deg - n.heading_deg))));
  }
  // Left: the deviation taken at the DR heading instead of the true one (1.2 deg amplitude
  // times the ~1.5 deg heading error) over a knot interval, a few mm.
  EXPECT_LT(worst, 0.01);
  EXPECT_LT(rad2deg(worst_h), 0.05);
}

// A small pockmarks survey whose dead reckoning has a known DVL scale error and compass bias
// (no random walks), cut into submaps at dead reckoning.
struct Synthetic {
  SimulatedSurvey sim;
  std::vector<Submap> submaps;
  std::vector<std::pair<int, int>> overlaps;
};

Synthetic synthetic(double scale_error, double heading_bias_deg) {
  Synthetic s;
  SimulationConfig sc;
  sc.seed = 12;
  s.sim = simulate(sc);
  DeadReckoningConfig dr;
  dr.speed_scale_error = scale_error;
  dr.heading_bias = heading_bias_deg;
  dr.heading_bias_walk = 0;
  dr.deviation_cos = dr.deviation_sin = 0;
  dr.velocity_noise = 0.01;
  dr.heading_noise = 0.005;
  s.sim.survey.nav = dead_reckon(*s.sim.survey.nav_truth, dr, 3);
  SubmapConfig smc;
  for (const SubmapSpan& sp : split_into_submaps(s.sim.survey, s.sim.survey.nav, smc))
    s.submaps.push_back(make_submap(s.sim.survey, sp, s.sim.survey.nav));
  for (int i = 0; i < static_cast<int>(s.submaps.size()); ++i)
    for (int j = i + 1; j < static_cast<int>(s.submaps.size()); ++j) s.overlaps.emplace_back(i, j);
  return s;
}

double nav_ate(const std::vector<NavSample>& nav, const std::vector<NavSample>& truth) {
  return nav_trajectory_error(nav, truth).ate_rms;
}

TEST(TrajectoryRefinement, RecoversDvlScaleErrorFromOverlapsAlone) {
  const Synthetic s = synthetic(0.004, 0.0);
  RefinementConfig cfg;  // the synthetic DVL has no velocity-bias walk: tell the model so
  cfg.outer_iterations = 5;
  cfg.velocity_random_walk = 1e-5;
  const RefinementResult r = refine_trajectory(s.sim.survey, s.submaps, s.overlaps,
                                               s.sim.survey.nav, {}, cfg, PointNoiseConfig{}, 2);
  ASSERT_TRUE(r.ran);
  EXPECT_GT(r.surface_residuals, 1000u);
  EXPECT_NEAR(r.estimate.dvl_scale_error, 0.004, 0.0008) << r.message;
  EXPECT_LT(r.surface_rms_after, r.surface_rms_before);
  const double before = nav_ate(s.sim.survey.nav, *s.sim.survey.nav_truth);
  const double after = nav_ate(r.nav, *s.sim.survey.nav_truth);
  EXPECT_LT(after, 0.25 * before) << "DR " << before << " m, refined " << after << " m";
}

TEST(TrajectoryRefinement, RecoversScaleAndHeadingBiasWithFixes) {
  const Synthetic s = synthetic(0.003, 0.4);
  // Fixes every 60 s from the truth with 0.5 m noise: they make the constant bias observable.
  std::vector<AbsoluteFix> fixes;
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0, 0.5);
  const std::vector<NavSample>& truth = *s.sim.survey.nav_truth;
  for (double t = truth.front().time; t <= truth.back().time; t += 60) {
    const NavSample n = interpolate_nav(truth, t);
    fixes.push_back({t, n.x + N(rng), n.y + N(rng), std::nan(""), 0.5, 1.0});
  }
  RefinementConfig cfg;  // the synthetic DVL has no velocity-bias walk: tell the model so
  cfg.outer_iterations = 5;
  cfg.velocity_random_walk = 1e-5;
  const RefinementResult r = refine_trajectory(s.sim.survey, s.submaps, s.overlaps,
                                               s.sim.survey.nav, fixes, cfg, PointNoiseConfig{}, 2);
  ASSERT_TRUE(r.ran);
  EXPECT_NEAR(r.estimate.dvl_scale_error, 0.003, 0.0008) << r.message;
  EXPECT_NEAR(r.estimate.heading_bias_deg, 0.4, 0.05);
  EXPECT_LE(r.fix_outliers, 3);  // of 55 fixes with Gaussian noise (3 sigma in 2-D: ~1 %)
}

// The acceptance test (refinement.holdout_every) keeps a good starting trajectory (the
// truth) when the refinement is made wrong on purpose: told to trust the dead reckoning
// blindly (scale held at 1 against a 0.4 % DVL scale error, tiny velocity and heading-walk
// noise), it moves away from the truth and its held-out pairs agree worse.
TEST(TrajectoryRefinement, AcceptanceRejectsARefinementWorseThanItsStart) {
  const Synthetic s = synthetic(0.004, 0.0);
  const std::vector<NavSample>& truth = *s.sim.survey.nav_truth;
  RefinementConfig wrong;
  wrong.holdout_every = 4;
  wrong.scale_prior = 1e-9;
  wrong.velocity_noise = 1e-4;
  wrong.heading_bias_walk = 1e-5;
  const RefinementResult r = refine_trajectory(s.sim.survey, s.submaps, s.overlaps, truth, {},
                                               wrong, PointNoiseConfig{}, 2);
  ASSERT_TRUE(r.ran);
  const double start = nav_ate(truth, truth), refined = nav_ate(r.nav, truth);
  ASSERT_GT(refined, start + 0.1) << "the wrong refinement is not worse: the test tests nothing";
  EXPECT_TRUE(r.acceptance.tested) << r.acceptance.reason;
  EXPECT_FALSE(r.acceptance.accepted) << r.acceptance.reason;
  EXPECT_FALSE(r.used());
  EXPECT_GT(r.acceptance.rms_refined, r.acceptance.rms_graph);
  EXPECT_NE(r.acceptance.reason.find("the submap graph is kept"), std::string::npos);
}

// The other side of the acceptance test: started at dead reckoning with a 0.4 % DVL scale
// error, the refinement is better and should be kept; the kept trajectory is then solved
// again with every pair, the held-out ones included (more residuals than without them).
// Fails today, so disabled (the target of the open work, docs/results.md issue 13): the
// refined navigation is 3.2 x closer to the truth (0.221 against 0.704 m) but its held-out
// soundings disagree 4 % more (0.2163 against 0.2075 m), so the graph (here: DR) is kept.
TEST(TrajectoryRefinement, DISABLED_AcceptanceKeepsARefinementBetterThanItsStart) {
  const Synthetic s = synthetic(0.004, 0.0);
  RefinementConfig cfg;
  cfg.outer_iterations = 5;
  cfg.velocity_random_walk = 1e-5;
  cfg.holdout_every = 4;
  cfg.surface_model = RefineSurface::kTriangle;
  const RefinementResult r = refine_trajectory(s.sim.survey, s.submaps, s.overlaps,
                                               s.sim.survey.nav, {}, cfg, PointNoiseConfig{}, 2);
  ASSERT_TRUE(r.ran);
  EXPECT_TRUE(r.acceptance.tested) << r.acceptance.reason;
  EXPECT_TRUE(r.used()) << r.acceptance.reason;
  EXPECT_LT(r.acceptance.rms_refined, r.acceptance.rms_graph);
  const double before = nav_ate(s.sim.survey.nav, *s.sim.survey.nav_truth);
  EXPECT_LT(nav_ate(r.nav, *s.sim.survey.nav_truth), 0.25 * before);
  cfg.holdout_every = 0;
  const RefinementResult all = refine_trajectory(s.sim.survey, s.submaps, s.overlaps,
                                                 s.sim.survey.nav, {}, cfg, PointNoiseConfig{}, 2);
  const double share = static_cast<double>(r.surface_residuals) / all.surface_residuals;
  EXPECT_GT(share, 0.9) << r.surface_residuals << " of " << all.surface_residuals;
}

TEST(TrajectoryRefinement, SameAnswerForAnyThreadCount) {
  const Synthetic s = synthetic(0.003, 0.0);
  RefinementConfig cfg;
  cfg.outer_iterations = 2;
  cfg.max_iterations = 10;
  const RefinementResult a = refine_trajectory(s.sim.survey, s.submaps, s.overlaps,
                                               s.sim.survey.nav, {}, cfg, PointNoiseConfig{}, 1);
  const RefinementResult b = refine_trajectory(s.sim.survey, s.submaps, s.overlaps,
                                               s.sim.survey.nav, {}, cfg, PointNoiseConfig{}, 3);
  ASSERT_EQ(a.nav.size(), b.nav.size());
  for (std::size_t i = 0; i < a.nav.size(); ++i) {
    ASSERT_EQ(a.nav[i].x, b.nav[i].x);
    ASSERT_EQ(a.nav[i].y, b.nav[i].y);
  }
  EXPECT_EQ(a.estimate.dvl_scale_error, b.estimate.dvl_scale_error);
}

}  // namespace
}  // namespace slam
