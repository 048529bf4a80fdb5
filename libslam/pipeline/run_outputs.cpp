#include "pipeline/run_outputs.hpp"

#include <algorithm>
#include <cstdio>
#include <numeric>
#include <sstream>

#include "config/config_yaml.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/survey_csv.hpp"
#include "mapping/map_writers.hpp"

namespace slam {
namespace fs = std::filesystem;
namespace {

std::string fmt(double v, int prec = 4) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

void json_metrics(std::ostringstream& o, const char* name, const MapMetrics& m) {
  o << "    \"" << name << "\": {\n";
  o << "      \"consistency_rms\": " << fmt(m.consistency.rms, 6)
    << ", \"consistency_mean\": " << fmt(m.consistency.mean, 6)
    << ", \"consistency_max\": " << fmt(m.consistency.max, 6)
    << ", \"consistency_cells\": " << m.consistency.cells;
  if (m.has_truth)
    o << ",\n      \"submap_ate_rms\": " << fmt(m.submap_ate.ate_rms, 6)
      << ", \"submap_ate_max\": " << fmt(m.submap_ate.ate_max, 6)
      << ", \"nav_ate_rms\": " << fmt(m.nav_ate.ate_rms, 6)
      << ", \"nav_ate_max\": " << fmt(m.nav_ate.ate_max, 6);
  if (m.has_height)
    o << ",\n      \"height_rms\": " << fmt(m.height.rms, 6) << ", \"height_mean\": " << fmt(m.height.mean, 6);
  o << "\n    }";
}

// "stage": {"removed": n, ["moved": n,] "time_s": t}, ... in the configured order.
std::string filters_json(const FilterReport& f) {
  std::ostringstream o;
  for (std::size_t i = 0; i < f.stages.size(); ++i) {
    const FilterStageReport& s = f.stages[i];
    o << (i ? ", " : "") << "\"" << s.stage << "\": {\"removed\": " << s.removed;
    if (s.stage == "mls") o << ", \"moved\": " << s.moved;
    o << ", \"time_s\": " << fmt(s.seconds, 3) << "}";
  }
  return o.str();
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

std::string metrics_json(const PipelineResult& r) {
  std::ostringstream o;
  int accepted = 0;
  for (const auto& p : r.pairs) accepted += p.accepted;
  // Calibration of the factors the graph was given (simulated surveys): NEES of each
  // accepted pair's factor covariance against the true relative pose.
  std::vector<double> nees;
  for (const auto& p : r.pairs)
    if (p.accepted && p.truth_nees >= 0) nees.push_back(p.truth_nees);
  std::sort(nees.begin(), nees.end());
  std::ostringstream nees_json;
  if (!nees.empty())
    nees_json << ",\n  \"factor_nees\": {\"pairs\": " << nees.size() << ", \"mean\": "
              << fmt(std::accumulate(nees.begin(), nees.end(), 0.0) / static_cast<double>(nees.size()), 3)
              << ", \"median\": " << fmt(nees[nees.size() / 2], 3) << "}";
  o << "{\n  \"submaps\": " << r.submaps.size() << ",\n  \"pairs\": " << r.pairs.size()
    << ",\n  \"pairs_accepted\": " << accepted << nees_json.str();
  const SolutionCheck& c = r.solution_check;
  o << ",\n  \"solution_check\": {\"ran\": " << (c.ran ? "true" : "false") << ", \"loops\": " << c.loops
    << ", \"folds\": " << c.folds << ", \"improved_pairs\": " << c.improved_pairs
    << ", \"consistency_dr\": " << fmt(c.consistency_dr, 6)
    << ", \"consistency_held_out\": " << fmt(c.consistency_held_out, 6)
    << ", \"consistency_solved\": " << fmt(c.consistency_solved, 6) << ", \"passed\": "
    << (c.passed ? "true" : "false") << ", \"decision\": \"" << c.decision << "\"}";
  o << ",\n  \"spikes_removed\": " << r.spikes_removed
    << ",\n  \"filters\": {" << filters_json(r.filters) << "}"
    << ",\n  \"graph\": {\"converged\": " << (r.graph.converged ? "true" : "false")
    << ", \"iterations\": " << r.graph.iterations << ", \"initial_cost\": " << fmt(r.graph.initial_cost, 6)
    << ", \"final_cost\": " << fmt(r.graph.final_cost, 6) << "},\n  \"time_s\": {\"submaps\": "
    << fmt(r.times.submaps, 3) << ", \"pairs\": " << fmt(r.times.pairs, 3)
    << ", \"registration\": " << fmt(r.times.registration, 3) << ", \"graph\": " << fmt(r.times.graph, 3)
    << ", \"evaluation\": " << fmt(r.times.evaluation, 3) << ", \"total\": " << fmt(r.times.total, 3)
    << "},\n  \"maps\": {\n";
  json_metrics(o, "dead_reckoning", r.metrics_dr);
  o << ",\n";
  json_metrics(o, "optimized", r.metrics_optimized);
  if (r.metrics_truth.valid) {
    o << ",\n";
    json_metrics(o, "ground_truth", r.metrics_truth);
  }
  o << "\n  },\n  \"warnings\": [";
  for (std::size_t i = 0; i < r.warnings.size(); ++i)
    o << (i ? ", " : "") << "\"" << r.warnings[i] << "\"";
  o << "]\n}\n";
  return o.str();
}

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

void write_run_outputs(const fs::path& dir, const Survey& survey, const PipelineConfig& cfg,
                       const PipelineResult& r, const std::string& config_comment) {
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
         << survey.pings[m.span.last_ping].id << "," << fmt(m.anchor_time, 3) << "," << m.cloud.size()
         << "," << fmt(a[0]) << "," << fmt(a[1]) << "," << fmt(a[2]) << "," << fmt(rad2deg(a[3]))
         << "," << fmt(rad2deg(a[4])) << "," << fmt(rad2deg(a[5]))
         << "," << fmt(b[0]) << "," << fmt(b[1]) << "," << fmt(b[2]) << "," << fmt(rad2deg(b[3]))
         << "," << fmt(rad2deg(b[4])) << "," << fmt(rad2deg(b[5])) << "\n";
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
      for (char& ch : verdict) if (ch == ',') ch = ';';
      os << p.pair.target << "," << p.pair.source << "," << fmt(p.pair.overlap, 3) << ","
         << p.accepted << "," << verdict << "," << p.registration.iterations << ","
         << fmt(p.registration.inlier_ratio, 3) << "," << fmt(p.registration.rms_distance) << ","
         << fmt(p.registration.time_s, 3) << "," << fmt(d[0]) << "," << fmt(d[1]) << "," << fmt(d[2])
         << "," << fmt(rad2deg(d[5])) << "," << fmt(p.chi2_after, 3) << ","
         << fmt(p.truth_translation_error) << "," << fmt(p.truth_rotation_error) << "\n";
    }
    for (const InjectedLoop& inj : r.injected_loops) {  // validation.inject_wrong_loops
      std::string verdict = "injected wrong loop (" + fmt(inj.shift) + " m; " + fmt(inj.yaw) +
                            " deg)" + (inj.rejected ? ": " + inj.verdict : ": not rejected");
      for (char& ch : verdict) if (ch == ',') ch = ';';
      os << inj.from << "," << inj.to << ",0," << !inj.rejected << "," << verdict
         << ",0,0,0,0,0,0,0,0,0,-1,-1\n";
    }
    f.commit();
  }
  std::vector<std::vector<Eigen::Vector3d>> maps;
  for (std::size_t i = 0; i < r.submaps.size(); ++i)
    maps.push_back(world_points(r.submaps[i], r.T_world_submap_opt[i]));
  if (cfg.output.write_map) write_map_ply(dir / "map.ply", maps);
  if (!maps.empty()) write_dem_geotiff(dir / "dem.tif", maps, cfg.output.dem_cell_size, survey.geo);
  {
    AtomicFile f(dir / "metrics.json");
    f.stream() << metrics_json(r);
    f.commit();
  }
  {
    AtomicFile f(dir / "config.yaml");
    f.stream() << "# resolved configuration of this run (every key, defaults included)\n"
               << config_comment << pipeline_config_yaml(cfg);
    f.commit();
  }
}

}  // namespace slam
