#include "pipeline/run_outputs.hpp"

#include <algorithm>
#include <numeric>
#include <sstream>

#include "config/config_yaml.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/json_writer.hpp"
#include "core/text_format.hpp"
#include "io/survey_csv.hpp"
#include "mapping/map_writers.hpp"
#include "pipeline/uncertainty_outputs.hpp"

namespace slam {
namespace fs = std::filesystem;
namespace {

std::string fmt(double v, int prec = 4) { return fixed(v, prec); }

void json_metrics(JsonWriter& j, const char* name, const MapMetrics& m) {
  j.begin_object(name);
  j.value("consistency_rms", m.consistency.rms).value("consistency_mean", m.consistency.mean);
  j.value("consistency_max", m.consistency.max).value("consistency_cells", m.consistency.cells);
  if (m.has_truth) {
    j.value("submap_ate_rms", m.submap_ate.ate_rms).value("submap_ate_max", m.submap_ate.ate_max);
    j.value("nav_ate_rms", m.nav_ate.ate_rms).value("nav_ate_max", m.nav_ate.ate_max);
    j.value("nav_ate_rms_unaligned", m.nav_ate.ate_rms_unaligned);
  }
  if (m.has_height) j.value("height_rms", m.height.rms).value("height_mean", m.height.mean);
  j.end_object();
}

}  // namespace

void prepare_output_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw InputError::in_file(dir.string(), "cannot create output directory" +
                                                (ec ? ": " + ec.message() : std::string()));
  const fs::path probe = temp_sibling(dir / ".write-test");
  {
    std::ofstream f(probe);
    if (!f) throw InputError::in_file(dir.string(), "output directory is not writable");
  }
  fs::remove(probe, ec);
}

std::vector<SubmapShift> submap_shifts(const PipelineResult& r) {
  std::vector<SubmapShift> out;
  for (std::size_t i = 0; i < r.submaps.size() && i < r.T_world_submap_opt.size(); ++i) {
    const Eigen::Isometry3d& A = r.submaps[i].T_world_submap;
    const Eigen::Isometry3d& B = r.T_world_submap_opt[i];
    const Eigen::Vector3d d = B.translation() - A.translation();
    const Eigen::Matrix3d R = A.linear().transpose() * B.linear();
    SubmapShift s;
    s.id = r.submaps[i].span.id;
    s.dx = d.x(), s.dy = d.y(), s.dz = d.z();
    s.dyaw_deg = rad2deg(std::atan2(R(1, 0), R(0, 0)));
    out.push_back(s);
  }
  return out;
}

std::string vertical_offsets_text(const PipelineResult& r) {
  const std::vector<SubmapShift> v = submap_shifts(r);
  if (v.empty()) return "";
  std::ostringstream o;
  o << "vertical offset per submap (z correction, m; positive: its soundings were too deep):";
  auto item = [&](const SubmapShift& s) {
    o << " " << s.id << ": " << (s.dz >= 0 ? "+" : "") << fmt(s.dz, 3);
  };
  if (v.size() <= 12) {
    for (const SubmapShift& s : v) item(s);
  } else {
    std::vector<SubmapShift> by = v;
    std::sort(by.begin(), by.end(), [](const SubmapShift& a, const SubmapShift& b) {
      return std::abs(a.dz) > std::abs(b.dz);
    });
    o << " range "
      << fmt(std::min_element(v.begin(), v.end(), [](auto& a, auto& b) { return a.dz < b.dz; })->dz,
             3)
      << " .. "
      << fmt(std::max_element(v.begin(), v.end(), [](auto& a, auto& b) { return a.dz < b.dz; })->dz,
             3)
      << "; largest:";
    for (std::size_t k = 0; k < 5; ++k) item(by[k]);
    o << " (all in metrics.json)";
  }
  o << "\n";
  return o.str();
}

namespace {

// Calibration of the factors the graph was given (simulated surveys): NEES of each
// accepted pair's factor covariance against the true relative pose.
void factor_nees_json(JsonWriter& j, const PipelineResult& r) {
  std::vector<double> nees;
  for (const auto& p : r.pairs)
    if (p.accepted && p.truth_nees >= 0) nees.push_back(p.truth_nees);
  std::sort(nees.begin(), nees.end());
  if (!nees.empty()) {
    j.begin_object("factor_nees").value("pairs", nees.size());
    j.value("mean",
            std::accumulate(nees.begin(), nees.end(), 0.0) / static_cast<double>(nees.size()), 3);
    j.value("median", nees[nees.size() / 2], 3).end_object();
  }
}

void solution_check_json(JsonWriter& j, const SolutionCheck& c) {
  j.begin_object("solution_check").value("ran", c.ran).value("loops", c.loops);
  j.value("folds", c.folds).value("improved_pairs", c.improved_pairs);
  j.value("consistency_dr", c.consistency_dr).value("consistency_held_out", c.consistency_held_out);
  j.value("consistency_solved", c.consistency_solved).value("passed", c.passed);
  j.value("vertical_only", c.vertical_only);
  j.value("decision", c.decision).end_object();
}

void filters_json(JsonWriter& j, const FilterReport& filters) {
  j.begin_object("filters");  // "stage": {"removed": n, ["moved": n,] "time_s": t}, in order
  for (const FilterStageReport& s : filters.stages) {
    j.begin_object(s.stage).value("removed", static_cast<long long>(s.removed));
    if (s.stage == "mls") j.value("moved", static_cast<long long>(s.moved));
    j.value("time_s", s.seconds, 3).end_object();
  }
  j.end_object();
}

void refinement_json(JsonWriter& j, const PipelineResult& r) {
  const RefinementResult& f = r.refinement;
  j.begin_object("refinement").value("ran", f.ran);
  if (f.ran) {
    j.value("knots", f.knots).value("outer_iterations", f.outer_iterations);
    j.value("solver_iterations", f.solver_iterations).value("converged", f.converged);
    j.value("surface_residuals", static_cast<long long>(f.surface_residuals));
    j.value("surface_rms_before", f.surface_rms_before)
        .value("surface_rms_after", f.surface_rms_after);
    const RefinementAcceptance& a = f.acceptance;
    j.begin_object("acceptance").value("used", f.used()).value("tested", a.tested);
    j.value("holdout_pairs", a.holdout_pairs)
        .value("holdout_soundings", static_cast<long long>(a.holdout_soundings));
    j.value("holdout_rms_graph", a.rms_graph).value("holdout_rms_refined", a.rms_refined);
    j.value("reason", a.reason).end_object();
    j.value("fixes", f.fixes_used)
        .value("fix_outliers", f.fix_outliers)
        .value("time_s", f.time_s, 3);
    const DeadReckoningEstimate& e = f.estimate;
    j.begin_object("estimate").value("dvl_scale_error", e.dvl_scale_error, 6);
    j.value("heading_bias_deg", e.heading_bias_deg, 4);
    j.value("heading_bias_start_deg", e.heading_bias_start_deg, 4);
    j.value("heading_bias_end_deg", e.heading_bias_end_deg, 4);
    j.value("deviation_cos_deg", e.deviation_cos_deg, 4)
        .value("deviation_sin_deg", e.deviation_sin_deg, 4);
    j.value("depth_offset", e.depth_offset, 4).value("velocity_bias_rms", e.velocity_bias_rms, 6);
    j.end_object();
  }
  if (!r.dead_reckoning_truth.empty()) {
    j.begin_object("truth");
    for (const auto& [key, v] : r.dead_reckoning_truth) j.value(key.c_str(), v, 6);
    j.end_object();
  }
  j.end_object();
}

void times_json(JsonWriter& j, const StageTimes& t) {
  j.begin_object("time_s").value("submaps", t.submaps, 3).value("pairs", t.pairs, 3);
  j.value("registration", t.registration, 3).value("graph", t.graph, 3);
  j.value("evaluation", t.evaluation, 3).value("uncertainty", t.uncertainty, 3);
  j.value("total", t.total, 3).end_object();
}

void corrections_json(JsonWriter& j, const PipelineResult& r) {
  j.begin_array("submap_corrections");  // optimised minus dead reckoning, world frame, z up
  for (const SubmapShift& v : submap_shifts(r)) {
    j.begin_object().value("id", static_cast<long long>(v.id)).value("dz", v.dz, 6);
    j.value("dx", v.dx, 6).value("dy", v.dy, 6).value("dyaw_deg", v.dyaw_deg, 6).end_object();
  }
  j.end_array();
}

}  // namespace

MetricsJson metrics_json_document(const PipelineResult& r) {
  int accepted = 0;
  for (const auto& p : r.pairs) accepted += p.accepted;
  JsonWriter j;
  j.begin_object();
  j.value("submaps", r.submaps.size()).value("pairs", r.pairs.size());
  j.value("pairs_accepted", accepted);
  factor_nees_json(j, r);
  solution_check_json(j, r.solution_check);
  j.value("spikes_removed", static_cast<long long>(r.spikes_removed));
  filters_json(j, r.filters);
  j.begin_object("graph").value("converged", r.graph.converged);
  j.value("iterations", r.graph.iterations).value("initial_cost", r.graph.initial_cost);
  j.value("final_cost", r.graph.final_cost);
  if (r.graph.odometry_terms_estimated) {  // graph.deviation_prior / scale_prior
    j.value("compass_deviation_a_deg", rad2deg(r.graph.odometry_terms[1]), 4);
    j.value("compass_deviation_b_deg", rad2deg(r.graph.odometry_terms[2]), 4);
    j.value("dvl_scale_error", r.graph.odometry_terms[0], 6);
  }
  j.end_object();
  refinement_json(j, r);
  times_json(j, r.times);
  corrections_json(j, r);
  j.begin_object("maps");
  json_metrics(j, "dead_reckoning", r.metrics_dr);
  json_metrics(j, "optimized", r.metrics_optimized);
  if (r.metrics_truth.valid) json_metrics(j, "ground_truth", r.metrics_truth);
  if (r.metrics_graph.valid) json_metrics(j, "submap_graph", r.metrics_graph);
  j.end_object();
  uncertainty_json(j, r.uncertainty);
  j.begin_array("warnings");
  for (const std::string& w : r.warnings) j.element(w);
  j.end_array();
  j.end_object();
  return {j.str(), j.non_finite()};
}

std::string metrics_json(const PipelineResult& r) { return metrics_json_document(r).text; }

std::string summary_table(const PipelineResult& r, const std::string& label) {
  std::ostringstream o;
  const bool truth = r.metrics_truth.valid;
  const bool height = r.metrics_dr.has_height;
  o << "| map | consistency RMS [m] |" << (truth ? " submap ATE [m] | nav ATE [m] |" : "")
    << (height ? " height RMS [m] |" : "") << "\n|---|---|" << (truth ? "---|---|" : "")
    << (height ? "---|" : "") << "\n";
  auto row = [&](const std::string& name, const MapMetrics& m) {
    o << "| " << name << " | " << fmt(m.consistency.rms) << " |";
    if (truth) o << " " << fmt(m.submap_ate.ate_rms) << " | " << fmt(m.nav_ate.ate_rms) << " |";
    if (height) o << " " << fmt(m.height.rms) << " |";
    o << "\n";
  };
  row("dead reckoning", r.metrics_dr);
  row(label, r.metrics_optimized);
  if (truth) row("ground truth", r.metrics_truth);
  return o.str();
}

std::vector<std::string> write_run_outputs(const fs::path& dir, const Survey& survey,
                                           const PipelineConfig& cfg, const PipelineResult& r,
                                           const std::string& config_comment) {
  std::vector<std::string> warnings;
  write_nav_csv(dir / "nav_corrected.csv", r.nav_corrected, survey.nav_latlon, survey.geo);
  {
    AtomicFile f(dir / "submaps.csv");
    auto& os = f.stream();
    os << "id,first_ping,last_ping,anchor_time,points,x_dr,y_dr,z_dr,roll_dr_deg,pitch_dr_deg,"
          "yaw_dr_deg,x_opt,y_opt,z_opt,roll_opt_deg,pitch_opt_deg,yaw_opt_deg\n";
    for (std::size_t i = 0; i < r.submaps.size(); ++i) {
      const Submap& m = r.submaps[i];
      const Vector6d a = pose_vector(m.T_world_submap), b = pose_vector(r.T_world_submap_opt[i]);
      os << m.span.id << "," << survey.pings[m.span.first_ping].id << ","
         << survey.pings[m.span.last_ping].id << "," << fmt(m.anchor_time, 3) << ","
         << m.cloud.size() << "," << fmt(a[0]) << "," << fmt(a[1]) << "," << fmt(a[2]) << ","
         << fmt(rad2deg(a[3])) << "," << fmt(rad2deg(a[4])) << "," << fmt(rad2deg(a[5])) << ","
         << fmt(b[0]) << "," << fmt(b[1]) << "," << fmt(b[2]) << "," << fmt(rad2deg(b[3])) << ","
         << fmt(rad2deg(b[4])) << "," << fmt(rad2deg(b[5])) << "\n";
    }
    f.commit();
  }
  {
    AtomicFile f(dir / "pairs.csv");
    auto& os = f.stream();
    os << "target,source,overlap,accepted,verdict,iterations,inlier_ratio,rms_distance,time_s,"
          "dx,dy,dz,dyaw_deg,chi2_after,truth_translation_error,truth_rotation_error_deg\n";
    for (const PairReport& p : r.pairs) {
      const Eigen::Isometry3d D = p.T_target_source_init.inverse() * p.registration.T_target_source;
      const Vector6d d = pose_vector(D);
      std::string verdict = p.verdict;
      for (char& ch : verdict)
        if (ch == ',') ch = ';';
      os << p.pair.target << "," << p.pair.source << "," << fmt(p.pair.overlap, 3) << ","
         << p.accepted << "," << verdict << "," << p.registration.iterations << ","
         << fmt(p.registration.inlier_ratio, 3) << "," << fmt(p.registration.rms_distance) << ","
         << fmt(p.registration.time_s, 3) << "," << fmt(d[0]) << "," << fmt(d[1]) << ","
         << fmt(d[2]) << "," << fmt(rad2deg(d[5])) << "," << fmt(p.chi2_after, 3) << ","
         << fmt(p.truth_translation_error) << "," << fmt(p.truth_rotation_error) << "\n";
    }
    for (const InjectedLoop& inj : r.injected_loops) {  // validation.inject_wrong_loops
      std::string verdict = "injected wrong loop (" + fmt(inj.shift) + " m; " + fmt(inj.yaw) +
                            " deg)" + (inj.rejected ? ": " + inj.verdict : ": not rejected");
      for (char& ch : verdict)
        if (ch == ',') ch = ';';
      os << inj.from << "," << inj.to << ",0," << !inj.rejected << "," << verdict
         << ",0,0,0,0,0,0,0,0,0,-1,-1\n";
    }
    f.commit();
  }
  // The optimised map's points computed as they are written, not held (24 B a sounding); the
  // refinement's per-ping points when it ran and was kept.
  const PlacedPoints maps = r.refinement.used() ? PlacedPoints(r.refinement.world_points)
                                                : PlacedPoints(r.submaps, r.T_world_submap_opt);
  // THU and TVU of every sounding as vertex properties when they were computed.
  PlyFloatProperty thu{"thu", {}}, tvu{"tvu", {}};
  for (const SoundingUncertainty& u : r.uncertainty.optimized.soundings)
    thu.values.push_back(&u.thu), tvu.values.push_back(&u.tvu);
  std::vector<PlyFloatProperty> props;
  if (r.uncertainty.computed && thu.values.size() == maps.submaps()) props = {thu, tvu};
  if (cfg.output.write_map) write_map_ply(dir / "map.ply", maps, props);
  if (maps.submaps() > 0)
    write_dem_geotiff(dir / "dem.tif", maps, cfg.output.dem_cell_size, survey.geo);
  for (const std::string& w : write_uncertainty_outputs(dir, survey, cfg, r)) warnings.push_back(w);
  {
    const MetricsJson m = metrics_json_document(r);
    for (const std::string& key : m.null_keys)
      warnings.push_back("metrics.json: " + key + " is not finite; written as null");
    AtomicFile f(dir / "metrics.json");
    f.stream() << m.text;
    f.commit();
  }
  {
    AtomicFile f(dir / "config.yaml");
    f.stream() << "# resolved configuration of this run (every key, defaults included)\n"
               << config_comment << pipeline_config_yaml(cfg);
    f.commit();
  }
  return warnings;
}

}  // namespace slam
