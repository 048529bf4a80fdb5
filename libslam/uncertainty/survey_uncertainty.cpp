#include "uncertainty/survey_uncertainty.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "core/free_memory.hpp"
#include "uncertainty/horizontal_95.hpp"

namespace slam {
namespace {

// The element at q of the sorted values (reorders v). Floats give the same element as the
// doubles they convert to exactly.
template <class T>
double quantile(std::vector<T>& v, double q) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}
template <class T>
double median(std::vector<T>& v) {
  return quantile(v, 0.5);
}
template <class T>
double median_of(const std::vector<T>& v) {
  std::vector<T> copy = v;
  return median(copy);
}

// The graph of dead reckoning: the same nodes at their DR poses, only the odometry edges.
PoseGraph dead_reckoning_graph(const PoseGraph& graph, const std::vector<Eigen::Isometry3d>& T_dr) {
  PoseGraph g = graph;
  for (std::size_t i = 0; i < g.nodes.size() && i < T_dr.size(); ++i)
    g.nodes[i].T_world_node = T_dr[i];
  for (PoseGraphEdge& e : g.edges) e.enabled = e.enabled && !e.is_loop;
  return g;
}

// The rigid motion from the solution's frame (the first submap held at its dead-reckoning
// pose) to the true world: the true pose of the first submap times its held pose's inverse.
Eigen::Isometry3d world_from_gauge(const Survey& survey, const std::vector<Submap>& submaps,
                                   const std::vector<Eigen::Isometry3d>& T_dr) {
  const double t0 = submaps[0].anchor_time;
  return T_dr[0] * vehicle_pose(interpolate_nav(survey.nav, t0)).inverse() *
         vehicle_pose(interpolate_nav(*survey.nav_truth, t0)) * T_dr[0].inverse();
}

// Per-sounding errors against the truth: the same sounding placed with the true navigation
// (T_world_vehicle_truth * T_world_vehicle_dr^-1 applied to its DR world position), in the
// gauge of the covariances: the truth moved rigidly so that the fixed first submap is where
// the solution holds it (its own dead-reckoning error is not part of the stated uncertainty).
struct TruthScoring {
  const Survey& survey;
  const std::vector<Submap>& submaps;
  const std::vector<Eigen::Isometry3d>& T_dr;
  const std::function<double(double, double)>& seabed;
  Eigen::Isometry3d T_world_gauge, T_gauge_inv;  // world_from_gauge and its inverse
};

// Horizontal and vertical true errors [m] of submap s's soundings placed at T_est.
void truth_errors(const TruthScoring& t, std::size_t s, const Eigen::Isometry3d& T_est,
                  std::vector<float>& h, std::vector<float>& v) {
  const Survey& survey = t.survey;
  const Submap& m = t.submaps[s];
  std::vector<Eigen::Isometry3d> fix(m.span.last_ping - m.span.first_ping + 1);
  for (std::size_t k = m.span.first_ping; k <= m.span.last_ping; ++k) {
    const double time = survey.pings[k].time;
    fix[k - m.span.first_ping] = vehicle_pose(interpolate_nav(*survey.nav_truth, time)) *
                                 vehicle_pose(interpolate_nav(survey.nav, time)).inverse();
  }
  h.resize(m.cloud.size()), v.resize(m.cloud.size());
  for (std::size_t i = 0; i < m.cloud.size(); ++i) {
    const Eigen::Vector3d& p = m.cloud.points[i];
    // The seabed is looked up where the sounding really is, before the gauge moves it.
    const Eigen::Vector3d p_raw = fix[m.ping_of_point[i] - m.span.first_ping] * (t.T_dr[s] * p);
    const Eigen::Vector3d p_true = t.T_gauge_inv * p_raw;
    const Eigen::Vector3d p_est = T_est * p;
    h[i] = static_cast<float>((p_est - p_true).head<2>().norm());
    const double z_true =
        (t.seabed ? t.seabed(p_raw.x(), p_raw.y()) : p_raw.z()) + p_true.z() - p_raw.z();
    v[i] = static_cast<float>(std::abs(p_est.z() - z_true));
  }
}

// One submap's share of a map's sounding coverage: counts, and the fixed sample (every 16th
// sounding) the medians are taken from.
struct CoverageShare {
  std::size_t samples = 0, in_h = 0, in_v = 0;
  std::vector<float> thu, tvu, eh, ev, rh, rv;
};

CoverageShare coverage_share(const SoundingUncertainty& u, const std::vector<float>& eh,
                             const std::vector<float>& ev) {
  CoverageShare c;
  for (std::size_t i = 0; i < u.thu.size(); ++i) {
    ++c.samples;
    c.in_h += eh[i] <= u.thu[i];
    c.in_v += ev[i] <= u.tvu[i];
    if (i % 16 == 0)  // medians from a fixed sample of the soundings
      c.thu.push_back(u.thu[i]), c.tvu.push_back(u.tvu[i]), c.eh.push_back(eh[i]),
          c.ev.push_back(ev[i]), c.rh.push_back(eh[i] / std::max(1e-6f, u.thu[i])),
          c.rv.push_back(ev[i] / std::max(1e-6f, u.tvu[i]));
  }
  return c;
}

// The shares of every submap, in submap order: the coverage of the whole map.
Coverage sounding_coverage(std::vector<CoverageShare>& shares) {
  Coverage c;
  std::size_t in_h = 0, in_v = 0;
  for (const CoverageShare& p : shares) c.samples += p.samples, in_h += p.in_h, in_v += p.in_v;
  if (c.samples == 0) return c;
  c.within_thu = static_cast<double>(in_h) / static_cast<double>(c.samples);
  c.within_tvu = static_cast<double>(in_v) / static_cast<double>(c.samples);
  // One sample at a time, concatenated in submap order, then freed.
  auto joined = [&](std::vector<float> CoverageShare::*field) {
    std::vector<float> all;
    for (CoverageShare& p : shares) {
      all.insert(all.end(), (p.*field).begin(), (p.*field).end());
      std::vector<float>().swap(p.*field);
    }
    return all;
  };
  std::vector<float> v = joined(&CoverageShare::thu);
  c.median_thu = median(v);
  v = joined(&CoverageShare::tvu), c.median_tvu = median(v);
  v = joined(&CoverageShare::eh), c.median_h_error = median(v);
  v = joined(&CoverageShare::ev), c.median_v_error = median(v);
  v = joined(&CoverageShare::rh), c.ratio_h_95 = quantile(v, 0.95);
  v = joined(&CoverageShare::rv), c.ratio_v_95 = quantile(v, 0.95);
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
void keep_bounds_only(SoundingUncertainty& u) {
  std::vector<float>().swap(u.var_z_shared), std::vector<float>().swap(u.var_z_own);
  std::vector<float>().swap(u.var_h), std::vector<float>().swap(u.var_h_own);
}

// The depth of a sounding is that of the seabed where it really is: its own horizontal
// error (sonar) moves it along the local slope, a vertical error of slope * that error.
void add_slope_term(SoundingUncertainty& u, const PlacedPoints& world, std::size_t s,
                    const UncertaintyGrid& grid) {
  for (std::size_t i = 0; i < u.tvu.size(); ++i) {
    const Eigen::Vector3d p = world.at(s, i);
    const long k = grid.cell_of(p.x(), p.y());
    if (k < 0 || grid.count[k] == 0) continue;
    const double g = grid.slope[k];
    u.var_z_own[i] += static_cast<float>(g * g * u.var_h_own[i]);
    u.tvu[i] = static_cast<float>(kVertical95 * std::sqrt(u.var_z_own[i] + u.var_z_shared[i]));
  }
}

// What a map's summary keeps of one submap's soundings: their medians [m] and, against the
// truth, their share of the coverage.
struct SubmapShare {
  double thu = 0, tvu = 0, h_error = -1;
};

// One map. The grid takes each submap's sounding uncertainties when its band of rows reaches
// the submap; then, per submap again (computed afresh, the same bits), the slope term from the
// grid, the medians and the true errors. Only THU and TVU of a map's soundings are ever held
// for the whole map, and only with `keep_soundings` (bounded memory, issue 18).
std::vector<SubmapShare> compute_map(MapUncertainty& out, const Survey& survey,
                                     const std::vector<Submap>& submaps,
                                     const std::vector<Eigen::Isometry3d>& T,
                                     const UncertaintyInputs& in, const TruthScoring* truth,
                                     bool keep_soundings) {
  const std::size_t n = submaps.size();
  auto compute = [&](std::size_t s) {
    return sounding_uncertainty(submaps[s], survey, T[s], out.marginals.covariance[s], in.sonar,
                                in.config);
  };
  const PlacedPoints world(submaps, T);  // computed as read, not held (24 B a sounding)
  out.grid = grid_with_uncertainty(world, SoundingSource{compute, in.num_threads}, in.cell_size,
                                   in.config.grid_outlier_gate);
  return_free_memory();
  std::vector<SubmapShare> shares(n);
  std::vector<CoverageShare> coverage(truth ? n : 0);
  out.soundings.assign(keep_soundings ? n : 0, SoundingUncertainty());
#pragma omp parallel for num_threads(in.num_threads) schedule(dynamic)
  for (std::size_t s = 0; s < n; ++s) {
    SoundingUncertainty u = compute(s);
    if (out.grid.width > 0) add_slope_term(u, world, s, out.grid);  // none without a grid
    keep_bounds_only(u);
    shares[s].thu = median_of(u.thu), shares[s].tvu = median_of(u.tvu);
    if (truth) {
      std::vector<float> eh, ev;
      truth_errors(*truth, s, T[s], eh, ev);
      coverage[s] = coverage_share(u, eh, ev);
      shares[s].h_error = median(eh);
    }
    if (keep_soundings) out.soundings[s] = std::move(u);
  }
  if (truth) out.coverage = sounding_coverage(coverage);
  if (out.grid.width == 0) return shares;  // no grid (out.grid.refused): no S-44
  std::vector<S44Order> graded;
  for (std::size_t k = 0; k < out.grid.order.size(); ++k)
    if (out.grid.count[k] > 0) graded.push_back(out.grid.order[k]);
  out.s44 = s44_shares(graded);
  if (truth && truth->seabed)
    out.grid_coverage = grid_coverage(out.grid, truth->seabed, truth->T_world_gauge);
  return shares;
}

// Per submap: track from the start of the survey to its anchor, and its medians.
std::vector<SubmapUncertainty> per_submap_table(const Survey& survey,
                                                const std::vector<Submap>& submaps,
                                                const std::vector<SubmapShare>& dr,
                                                const std::vector<SubmapShare>& opt) {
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
    u.thu_dr = dr[s].thu, u.thu_opt = opt[s].thu;
    u.tvu_dr = dr[s].tvu, u.tvu_opt = opt[s].tvu;
    u.h_error_dr = dr[s].h_error, u.h_error_opt = opt[s].h_error;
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
  r.has_truth = survey.nav_truth.has_value() && !survey.nav_truth->empty();
  std::optional<TruthScoring> truth;
  if (r.has_truth) {
    const Eigen::Isometry3d G = world_from_gauge(survey, submaps, T_dr);
    truth.emplace(TruthScoring{survey, submaps, T_dr, seabed, G, G.inverse()});
  }
  const TruthScoring* scoring = truth ? &*truth : nullptr;
  // One map at a time. Dead reckoning keeps only its summary: its grid and its soundings'
  // bounds go once its S-44 shares and coverage are known.
  const std::vector<SubmapShare> dr = compute_map(r.dr, survey, submaps, T_dr, in, scoring, false);
  r.dr.grid = UncertaintyGrid();
  return_free_memory();
  const std::vector<SubmapShare> opt =
      compute_map(r.optimized, survey, submaps, T_opt, in, scoring, true);
  r.computed = true;
  r.message = r.optimized.marginals.message;
  if (!r.optimized.grid.refused.empty())
    r.message += "; no uncertainty grid: " + r.optimized.grid.refused;
  r.per_submap = per_submap_table(survey, submaps, dr, opt);
  r.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace slam
