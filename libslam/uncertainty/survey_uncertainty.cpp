#include "uncertainty/survey_uncertainty.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/free_memory.hpp"
#include "uncertainty/horizontal_95.hpp"

namespace slam {
namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}
double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

template <class T>
double median_of(const std::vector<T>& v) {
  return median(std::vector<double>(v.begin(), v.end()));
}

// The graph of dead reckoning: the same nodes at their DR poses, only the odometry edges.
PoseGraph dead_reckoning_graph(const PoseGraph& graph, const std::vector<Eigen::Isometry3d>& T_dr) {
  PoseGraph g = graph;
  for (std::size_t i = 0; i < g.nodes.size() && i < T_dr.size(); ++i)
    g.nodes[i].T_world_node = T_dr[i];
  for (PoseGraphEdge& e : g.edges) e.enabled = e.enabled && !e.is_loop;
  return g;
}

// Per-sounding errors against the truth: the same sounding placed with the true navigation
// (T_world_vehicle_truth * T_world_vehicle_dr^-1 applied to its DR world position), in the
// gauge of the covariances: the truth moved rigidly so that the fixed first submap is where
// the solution holds it (its own dead-reckoning error is not part of the stated uncertainty).
struct TruthErrors {
  std::vector<std::vector<float>> h, v;  // per submap, per sounding [m]
};

// The rigid motion from the solution's frame (the first submap held at its dead-reckoning
// pose) to the true world: the true pose of the first submap times its held pose's inverse.
Eigen::Isometry3d world_from_gauge(const Survey& survey, const std::vector<Submap>& submaps,
                                   const std::vector<Eigen::Isometry3d>& T_dr) {
  const double t0 = submaps[0].anchor_time;
  return T_dr[0] * vehicle_pose(interpolate_nav(survey.nav, t0)).inverse() *
         vehicle_pose(interpolate_nav(*survey.nav_truth, t0)) * T_dr[0].inverse();
}

TruthErrors truth_errors(const Survey& survey, const std::vector<Submap>& submaps,
                         const std::vector<Eigen::Isometry3d>& T_dr,
                         const std::vector<Eigen::Isometry3d>& T_est,
                         const std::function<double(double, double)>& seabed, int threads) {
  TruthErrors t;
  const std::size_t n = submaps.size();
  const Eigen::Isometry3d T_gauge_inv = world_from_gauge(survey, submaps, T_dr).inverse();
  t.h.resize(n), t.v.resize(n);
#pragma omp parallel for num_threads(threads) schedule(dynamic)
  for (std::size_t s = 0; s < n; ++s) {
    const Submap& m = submaps[s];
    std::vector<Eigen::Isometry3d> fix(m.span.last_ping - m.span.first_ping + 1);
    for (std::size_t k = m.span.first_ping; k <= m.span.last_ping; ++k) {
      const double time = survey.pings[k].time;
      fix[k - m.span.first_ping] = vehicle_pose(interpolate_nav(*survey.nav_truth, time)) *
                                   vehicle_pose(interpolate_nav(survey.nav, time)).inverse();
    }
    t.h[s].resize(m.cloud.size()), t.v[s].resize(m.cloud.size());
    for (std::size_t i = 0; i < m.cloud.size(); ++i) {
      const Eigen::Vector3d& p = m.cloud.points[i];
      // The seabed is looked up where the sounding really is, before the gauge moves it.
      const Eigen::Vector3d p_raw = fix[m.ping_of_point[i] - m.span.first_ping] * (T_dr[s] * p);
      const Eigen::Vector3d p_true = T_gauge_inv * p_raw;
      const Eigen::Vector3d p_est = T_est[s] * p;
      t.h[s][i] = static_cast<float>((p_est - p_true).head<2>().norm());
      const double z_true =
          (seabed ? seabed(p_raw.x(), p_raw.y()) : p_raw.z()) + p_true.z() - p_raw.z();
      t.v[s][i] = static_cast<float>(std::abs(p_est.z() - z_true));
    }
  }
  return t;
}

Coverage sounding_coverage(const std::vector<SoundingUncertainty>& u, const TruthErrors& e) {
  Coverage c;
  std::size_t in_h = 0, in_v = 0;
  std::vector<double> thu, tvu, eh, ev, rh, rv;
  for (std::size_t s = 0; s < u.size(); ++s)
    for (std::size_t i = 0; i < u[s].thu.size(); ++i) {
      ++c.samples;
      in_h += e.h[s][i] <= u[s].thu[i];
      in_v += e.v[s][i] <= u[s].tvu[i];
      if (i % 16 == 0)  // medians from a fixed sample of the soundings
        thu.push_back(u[s].thu[i]), tvu.push_back(u[s].tvu[i]), eh.push_back(e.h[s][i]),
            ev.push_back(e.v[s][i]), rh.push_back(e.h[s][i] / std::max(1e-6f, u[s].thu[i])),
            rv.push_back(e.v[s][i] / std::max(1e-6f, u[s].tvu[i]));
    }
  if (c.samples == 0) return c;
  c.within_thu = static_cast<double>(in_h) / static_cast<double>(c.samples);
  c.within_tvu = static_cast<double>(in_v) / static_cast<double>(c.samples);
  c.median_thu = median(thu), c.median_tvu = median(tvu);
  c.median_h_error = median(eh), c.median_v_error = median(ev);
  c.ratio_h_95 = quantile(rh, 0.95), c.ratio_v_95 = quantile(rv, 0.95);
  return c;
}

// Each cell centre (solution frame) against the true seabed where that point really is.
Coverage grid_coverage(const UncertaintyGrid& g,
                       const std::function<double(double, double)>& seabed,
                       const Eigen::Isometry3d& T_world_gauge) {
  Coverage c;
  std::size_t in_v = 0;
  std::vector<double> tvu, ev, rv;
  for (int r = 0; r < g.height; ++r)
    for (int col = 0; col < g.width; ++col) {
      const std::size_t k = static_cast<std::size_t>(r) * g.width + col;
      if (g.count[k] == 0) continue;
      const double x = g.x_min + (col + 0.5) * g.cell_size, y = g.y_max - (r + 0.5) * g.cell_size;
      const Eigen::Vector3d centre(x, y, -g.depth[k]), w = T_world_gauge * centre;
      const double err = std::abs(w.z() - seabed(w.x(), w.y()));  // vertical offset kept
      ++c.samples;
      in_v += err <= g.uncertainty[k];
      tvu.push_back(g.uncertainty[k]), ev.push_back(err);
      rv.push_back(err / std::max(1e-6f, g.uncertainty[k]));
    }
  if (c.samples == 0) return c;
  c.within_tvu = static_cast<double>(in_v) / static_cast<double>(c.samples);
  c.median_tvu = median(tvu), c.median_v_error = median(ev);
  c.ratio_v_95 = quantile(rv, 0.95);
  return c;
}

// Track along the navigation between consecutive anchors [m].
std::vector<double> anchor_track(const Survey& survey, const std::vector<Submap>& submaps) {
  std::vector<double> at(submaps.size(), 0.0);
  double track = 0;
  std::size_t nav_i = 1;
  for (std::size_t s = 0; s < submaps.size(); ++s) {
    for (; nav_i < survey.nav.size() && survey.nav[nav_i].time <= submaps[s].anchor_time; ++nav_i)
      track += std::hypot(survey.nav[nav_i].x - survey.nav[nav_i - 1].x,
                          survey.nav[nav_i].y - survey.nav[nav_i - 1].y);
    at[s] = track;
  }
  return at;
}

// The odometry's error model for the covariances: the dead reckoning that point_noise states
// (the vessel's DVL and heading specification) plus the compass deviation.
OdometryErrorModel odometry_error_model(const Survey& survey, const std::vector<Submap>& submaps,
                                        const UncertaintyInputs& in) {
  OdometryErrorModel m;
  m.scale_sigma = in.sonar.xy_per_m;
  m.xy_per_sqrt_m = in.sonar.xy_per_sqrt_m;
  m.yaw_per_sqrt_m = deg2rad(in.sonar.yaw_per_sqrt_m);
  m.yaw_sigma = deg2rad(in.sonar.yaw_sigma);
  m.deviation_sigma = deg2rad(in.config.compass_deviation_sigma);
  const std::vector<double> at = anchor_track(survey, submaps);
  for (std::size_t s = 0; s + 1 < at.size(); ++s) m.track.push_back(at[s + 1] - at[s]);
  return m;
}

// After the grid and the slope term only THU and TVU are used (outputs, medians, coverage):
// the four variances (16 B a sounding) go.
void keep_bounds_only(std::vector<SoundingUncertainty>& soundings) {
  for (SoundingUncertainty& u : soundings) {
    std::vector<float>().swap(u.var_z_shared), std::vector<float>().swap(u.var_z_own);
    std::vector<float>().swap(u.var_h), std::vector<float>().swap(u.var_h_own);
  }
}

void compute_map(MapUncertainty& out, const Survey& survey, const std::vector<Submap>& submaps,
                 const std::vector<Eigen::Isometry3d>& T, const UncertaintyInputs& in) {
  const std::size_t n = submaps.size();
  out.soundings.resize(n);
#pragma omp parallel for num_threads(in.num_threads) schedule(dynamic)
  for (std::size_t s = 0; s < n; ++s)
    out.soundings[s] = sounding_uncertainty(submaps[s], survey, T[s], out.marginals.covariance[s],
                                            in.sonar, in.config);
  const PlacedPoints world(submaps, T);  // computed as read, not held (24 B a sounding)
  out.grid = grid_with_uncertainty(world, out.soundings, in.cell_size, in.config.grid_outlier_gate);
  if (out.grid.width == 0) {  // no grid (out.grid.refused): no slope term, no S-44
    keep_bounds_only(out.soundings);
    return;
  }
  // The depth of a sounding is that of the seabed where it really is: its own horizontal
  // error (sonar) moves it along the local slope, a vertical error of slope * that error.
  for (std::size_t s = 0; s < n; ++s) {
    SoundingUncertainty& u = out.soundings[s];
    for (std::size_t i = 0; i < u.tvu.size(); ++i) {
      const Eigen::Vector3d p = world.at(s, i);
      const long k = out.grid.cell_of(p.x(), p.y());
      if (k < 0 || out.grid.count[k] == 0) continue;
      const double g = out.grid.slope[k];
      u.var_z_own[i] += static_cast<float>(g * g * u.var_h_own[i]);
      u.tvu[i] = static_cast<float>(kVertical95 * std::sqrt(u.var_z_own[i] + u.var_z_shared[i]));
    }
  }
  keep_bounds_only(out.soundings);
  std::vector<S44Order> graded;
  for (std::size_t k = 0; k < out.grid.order.size(); ++k)
    if (out.grid.count[k] > 0) graded.push_back(out.grid.order[k]);
  out.s44 = s44_shares(graded);
}

// Per submap: track from the start of the survey to its anchor, and its medians.
std::vector<SubmapUncertainty> per_submap_table(const Survey& survey,
                                                const std::vector<Submap>& submaps,
                                                const UncertaintyResult& r,
                                                const std::vector<double>& h_error_dr,
                                                const std::vector<double>& h_error_opt) {
  std::vector<SubmapUncertainty> out;
  double track = 0;
  std::size_t nav_i = 1;
  for (std::size_t s = 0; s < submaps.size(); ++s) {
    const double t_anchor = submaps[s].anchor_time;
    for (; nav_i < survey.nav.size() && survey.nav[nav_i].time <= t_anchor; ++nav_i)
      track += std::hypot(survey.nav[nav_i].x - survey.nav[nav_i - 1].x,
                          survey.nav[nav_i].y - survey.nav[nav_i - 1].y);
    SubmapUncertainty u;
    u.id = submaps[s].span.id;
    u.track_from_start = track;
    u.thu_dr = median_of(r.dr.soundings[s].thu),
    u.thu_opt = median_of(r.optimized.soundings[s].thu);
    u.tvu_dr = median_of(r.dr.soundings[s].tvu),
    u.tvu_opt = median_of(r.optimized.soundings[s].tvu);
    u.h_error_dr = h_error_dr[s], u.h_error_opt = h_error_opt[s];
    out.push_back(u);
  }
  return out;
}

}  // namespace

UncertaintyResult estimate_uncertainty(const Survey& survey, const std::vector<Submap>& submaps,
                                       const PoseGraph& graph,
                                       const std::vector<Eigen::Isometry3d>& T_dr,
                                       const std::vector<Eigen::Isometry3d>& T_opt,
                                       bool solution_used, const UncertaintyInputs& in,
                                       const std::function<double(double, double)>& seabed) {
  const auto start = std::chrono::steady_clock::now();
  UncertaintyResult r;
  const std::size_t n = submaps.size();
  if (n == 0 || graph.nodes.size() != n || T_dr.size() != n || T_opt.size() != n) {
    r.message = "no submaps";
    return r;
  }
  // Pose marginals: dead reckoning is the odometry chain alone; the optimised map the final
  // graph, unless the solution check replaced it by dead reckoning.
  // The optimised map: the solver's own factor model (the model its estimate assumed), each
  // group's horizontal covariance inflated by its a-posteriori variance factor where the
  // solution's residuals say it is too small (posegraph/variance_factors). Dead reckoning:
  // the odometry chain under the dead-reckoning error model of point_noise (coherent DVL
  // scale and compass deviation included), which the solver's bound does not describe.
  // The solved graph itself is not touched.
  if (in.config.variance_factors && solution_used)
    r.variance_factors = estimate_variance_factors(graph, in.graph);
  const PoseGraph scaled = scale_horizontal_covariances(graph, r.variance_factors);
  const double z_prior = in.config.vertical_reference_sigma;
  const OdometryErrorModel model = odometry_error_model(survey, submaps, in);
  const OdometryErrorModel* odometry = in.config.odometry_from_point_noise ? &model : nullptr;
  // Dead reckoning's bound stays the odometry chain's: the solver's survey-wide terms, with
  // nothing but their priors on them there, are left out (the odometry model has its own).
  PoseGraphOptions dr_options = in.graph;
  dr_options.deviation_prior = dr_options.scale_prior = 0;
  r.dr.marginals =
      pose_marginals(dead_reckoning_graph(scaled, T_dr), dr_options, z_prior, odometry);
  r.optimized.marginals =
      solution_used ? pose_marginals(scaled, in.graph, z_prior) : r.dr.marginals;
  if (!r.dr.marginals.valid || !r.optimized.marginals.valid) {
    r.message = (!r.optimized.marginals.valid ? r.optimized.marginals : r.dr.marginals).message;
    return r;
  }
  compute_map(r.dr, survey, submaps, T_dr, in);
  return_free_memory();  // the dead-reckoning map's variances and cell index, before the next
  compute_map(r.optimized, survey, submaps, T_opt, in);
  r.computed = true;
  r.message = r.optimized.marginals.message;
  if (!r.optimized.grid.refused.empty())
    r.message += "; no uncertainty grid: " + r.optimized.grid.refused;

  r.has_truth = survey.nav_truth.has_value() && !survey.nav_truth->empty();
  // The true errors of one map at a time (8 B a sounding each): its coverage and its per-submap
  // medians, then the next map's.
  std::vector<double> h_error_dr(n, -1.0), h_error_opt(n, -1.0);
  if (r.has_truth) {
    auto score = [&](MapUncertainty& map, const std::vector<Eigen::Isometry3d>& T_est,
                     std::vector<double>& h_error) {
      const TruthErrors e = truth_errors(survey, submaps, T_dr, T_est, seabed, in.num_threads);
      map.coverage = sounding_coverage(map.soundings, e);
      for (std::size_t s = 0; s < n; ++s) h_error[s] = median_of(e.h[s]);
    };
    score(r.dr, T_dr, h_error_dr);
    score(r.optimized, T_opt, h_error_opt);
    if (seabed) {
      const Eigen::Isometry3d G = world_from_gauge(survey, submaps, T_dr);
      r.dr.grid_coverage = grid_coverage(r.dr.grid, seabed, G);
      r.optimized.grid_coverage = grid_coverage(r.optimized.grid, seabed, G);
    }
  }
  r.per_submap = per_submap_table(survey, submaps, r, h_error_dr, h_error_opt);
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace slam
