#include "compare/method_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

#include "core/error.hpp"
#include "core/text_format.hpp"
#include "eval/nees.hpp"
#include "pipeline/factor_builder.hpp"
#include "pipeline/pair_registration.hpp"
#include "pipeline/submap_builder.hpp"

namespace slam {
namespace {

const char* const kInitial = "initial (DR)";
const char* const kTruth = "ground truth";

double pair_consistency(const Submap& target, const Eigen::Isometry3d& T_world_target,
                        const Submap& source, const Eigen::Isometry3d& T_target_source,
                        const ConsistencyConfig& config) {
  return consistency_error({world_points(target, T_world_target),
                            world_points(source, T_world_target * T_target_source)},
                           config)
      .rms;
}

double median(std::vector<double> v) {
  if (v.empty()) return -1;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

MethodSummary summarise(const std::string& method, const std::vector<PairMethodResult>& rows,
                        bool has_truth, int nees_dof, const ComparisonTruth& tol) {
  MethodSummary s;
  s.method = method;
  std::vector<double> c2, et, er, times, nees, nees_factor;
  double sum_et2 = 0;
  s.correct = has_truth ? 0 : -1;
  for (const PairMethodResult& r : rows) {
    if (r.method != method) continue;
    ++s.pairs;
    s.converged += r.converged;
    s.accepted += r.accepted;
    c2.push_back(r.consistency_rms * r.consistency_rms);
    if (r.translation_error >= 0) {
      et.push_back(r.translation_error);
      er.push_back(r.rotation_error);
      sum_et2 += r.translation_error * r.translation_error;
      s.correct += r.translation_error <= tol.max_translation_error &&
                   r.rotation_error <= tol.max_rotation_error;
    }
    if (method != kInitial && method != kTruth) times.push_back(r.time_s);
    if (r.nees >= 0) nees.push_back(r.nees);
    if (r.nees_factor >= 0) nees_factor.push_back(r.nees_factor);
  }
  if (s.pairs == 0) return s;
  double sum = 0;
  for (double v : c2) sum += v;
  s.consistency_rms_all = std::sqrt(sum / c2.size());
  const double worst = *std::max_element(c2.begin(), c2.end());
  s.consistency_rms_without_worst =
      c2.size() > 1 ? std::sqrt((sum - worst) / (c2.size() - 1)) : s.consistency_rms_all;
  if (!et.empty()) {
    s.median_translation_error = median(et);
    s.median_rotation_error = median(er);
    s.rms_translation_error = std::sqrt(sum_et2 / et.size());
  }
  if (!times.empty()) s.median_time_s = median(times);
  if (!nees.empty()) {
    s.median_nees = median(nees);
    s.median_nees_factor = median(nees_factor);
    s.mean_nees = std::accumulate(nees.begin(), nees.end(), 0.0) / nees.size();
    s.mean_nees_factor =
        std::accumulate(nees_factor.begin(), nees_factor.end(), 0.0) / nees_factor.size();
    s.nees_dof = nees_dof;
  }
  return s;
}

std::string fmt(double v, int prec) { return v < 0 ? "—" : fixed(v, prec); }

std::string csv_num(double v, int prec) { return fixed(v, prec); }

// One set of submaps for every method: with per-point covariances if any method uses them.
SubmapSet comparison_submaps(const Survey& survey, const PipelineConfig& cfg,
                             const std::vector<RegistrationMethod>& parsed) {
  PipelineConfig build_cfg = cfg;
  if (cfg.point_noise.attach == CovarianceAttach::kAuto &&
      std::any_of(parsed.begin(), parsed.end(), method_uses_point_covariances))
    build_cfg.point_noise.attach = CovarianceAttach::kAlways;
  return build_submaps(survey, build_cfg);
}

// A pair's submaps, its dead-reckoning start and (with truth) its true relative pose.
struct PairSetting {
  const Submap& A;  // target
  const Submap& B;  // source
  Eigen::Isometry3d T_init;
  double source_overlap;  // [-] shared footprint cells / the source's
  Eigen::Isometry3d T_true = Eigen::Isometry3d::Identity();
};

PairSetting pair_setting(const SubmapSet& set, const SubmapPair& pair,
                         const std::vector<Footprint>& footprints, bool has_truth) {
  const Submap& A = set.submaps[pair.target];
  const Submap& B = set.submaps[pair.source];
  PairSetting p{A, B, A.T_world_submap.inverse() * B.T_world_submap,
                static_cast<double>(pair.shared_cells) /
                    std::max<std::size_t>(1, footprints[pair.source].cells.size())};
  if (has_truth)
    p.T_true = set.truth_submaps[pair.target].T_world_submap.inverse() *
               set.truth_submaps[pair.source].T_world_submap;
  return p;
}

// The signed error of `T` against the true relative pose, in the target's frame.
void set_signed_error(PairMethodResult& r, const Eigen::Isometry3d& T_true,
                      const Eigen::Isometry3d& T) {
  const Eigen::Isometry3d E = T_true.inverse() * T;
  r.error = E.translation();
  r.error_yaw_deg = rad2deg(std::atan2(E.linear()(1, 0), E.linear()(0, 0)));
}

// The dead-reckoning row: the pair as navigated.
PairMethodResult dead_reckoning_row(const SubmapSet& set, const SubmapPair& pair,
                                    const PairSetting& p, const PipelineConfig& cfg) {
  PairMethodResult dr;
  dr.pair = pair;
  dr.method = kInitial;
  dr.converged = dr.accepted = true;
  dr.verdict = "dead reckoning";
  dr.consistency_rms = pair_consistency(p.A, p.A.T_world_submap, p.B, p.T_init, cfg.evaluation);
  std::tie(dr.translation_error, dr.rotation_error) =
      truth_error(set, pair.target, pair.source, p.T_init);
  if (!set.truth_submaps.empty()) set_signed_error(dr, p.T_true, p.T_init);
  return dr;
}

// One method's row: the pair registered from dead reckoning with `method`.
PairMethodResult method_row(const SubmapSet& set, PreparedSubmaps& prepared, const SubmapPair& pair,
                            const PairSetting& p, const std::string& method,
                            RegistrationMethod parsed, bool has_truth, const PipelineConfig& cfg) {
  PipelineConfig c = cfg;
  c.registration.method = parsed;
  const PairReport rep = register_pair(set, prepared, pair, p.T_init, p.source_overlap, c);
  PairMethodResult r;
  r.pair = pair;
  r.method = method;
  r.converged = rep.registration.converged;
  r.accepted = rep.accepted;
  r.verdict = rep.verdict;
  // The method's own answer is scored even when the checks reject it (as the paper
  // scored every method's output); a failed registration leaves the DR guess.
  const Eigen::Isometry3d T = r.converged ? rep.registration.T_target_source : p.T_init;
  r.consistency_rms = pair_consistency(p.A, p.A.T_world_submap, p.B, T, cfg.evaluation);
  std::tie(r.translation_error, r.rotation_error) = truth_error(set, pair.target, pair.source, T);
  if (has_truth) set_signed_error(r, p.T_true, T);
  // PCL's methods estimate no covariance (they return the "unknown" one): no NEES.
  const bool has_covariance = !is_pcl_method(parsed);
  const bool four_dof = cfg.registration.four_dof;
  if (has_truth && r.accepted && has_covariance) {
    r.nees = relative_pose_nees(p.T_true, T, rep.registration.covariance, four_dof);
    r.nees_factor = relative_pose_nees(
        p.T_true, T, factor_covariance(rep.registration, cfg.validation), four_dof);
  }
  r.iterations = rep.registration.iterations;
  r.inlier_ratio = rep.registration.inlier_ratio;
  r.time_s = rep.registration.time_s;
  return r;
}

// The log line of one method's row.
std::string method_row_line(const PairMethodResult& r, const PairMethodResult& dr) {
  std::ostringstream m;
  m << "  pair " << r.pair.target << "-" << r.pair.source << " " << r.method << ": " << r.verdict
    << ", consistency " << fmt(r.consistency_rms, 4) << " m (DR " << fmt(dr.consistency_rms, 4)
    << ")";
  if (r.translation_error >= 0) m << ", error vs truth " << fmt(r.translation_error, 3) << " m";
  m << ", " << fmt(r.time_s, 3) << " s";
  return m.str();
}

// The ground-truth row: the pair at its true poses (the floor set by the sonar's noise).
PairMethodResult truth_row(const SubmapSet& set, const SubmapPair& pair, const PairSetting& p,
                           const PipelineConfig& cfg) {
  PairMethodResult t;
  t.pair = pair;
  t.method = kTruth;
  t.converged = t.accepted = true;
  t.verdict = "true navigation";
  const Submap& TA = set.truth_submaps[pair.target];
  t.consistency_rms = pair_consistency(TA, TA.T_world_submap, set.truth_submaps[pair.source],
                                       p.T_true, cfg.evaluation);
  t.translation_error = t.rotation_error = 0;
  return t;
}

}  // namespace

std::vector<RegistrationMethod> parse_method_names(const std::vector<std::string>& methods) {
  const std::vector<std::string> known = registration_methods();
  if (methods.empty()) throw ConfigError("--methods", "give at least one registration method");
  std::vector<RegistrationMethod> out;
  for (const std::string& m : methods) {
    RegistrationMethod parsed;
    if (!parse_enum(m, &parsed) || !registration_method_available(parsed)) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      throw ConfigError("--methods",
                        "unknown registration method '" + m + "' (known: " + list + ")");
    }
    out.push_back(parsed);
  }
  return out;
}

ComparisonResult compare_methods(const Survey& survey, const PipelineConfig& config,
                                 const std::vector<std::string>& methods,
                                 const std::function<void(const std::string&)>& log,
                                 const ComparisonTruth& tol) {
  const PipelineConfig cfg = with_threads(config);
  const std::vector<RegistrationMethod> parsed = parse_method_names(methods);

  ComparisonResult out;
  const SubmapSet set = comparison_submaps(survey, cfg, parsed);
  const int n = static_cast<int>(set.submaps.size());
  out.submaps = n;
  out.has_truth = !set.truth_submaps.empty();
  std::vector<Footprint> footprints;
  for (const Submap& m : set.submaps)
    footprints.push_back(make_footprint(world_points(m, m.T_world_submap), cfg.overlap));
  out.pairs = find_overlapping_pairs(footprints, cfg.overlap);
  if (log)
    log(std::to_string(n) + " submaps, " + std::to_string(out.pairs.size()) + " overlapping pairs");

  // Per pair: dead reckoning, every method, the truth.
  PreparedSubmaps prepared(set);  // each submap prepared once for all methods and pairs
  for (const SubmapPair& pair : out.pairs) {
    const PairSetting p = pair_setting(set, pair, footprints, out.has_truth);
    const PairMethodResult dr = dead_reckoning_row(set, pair, p, cfg);
    out.rows.push_back(dr);
    for (std::size_t mi = 0; mi < methods.size(); ++mi) {
      out.rows.push_back(
          method_row(set, prepared, pair, p, methods[mi], parsed[mi], out.has_truth, cfg));
      if (log) log(method_row_line(out.rows.back(), dr));
    }
    if (out.has_truth) out.rows.push_back(truth_row(set, pair, p, cfg));
  }

  const int dof = cfg.registration.four_dof ? 4 : 6;
  out.table.push_back(summarise(kInitial, out.rows, out.has_truth, dof, tol));
  for (const std::string& m : methods)
    out.table.push_back(summarise(m, out.rows, out.has_truth, dof, tol));
  if (out.has_truth) out.table.push_back(summarise(kTruth, out.rows, true, dof, tol));
  return out;
}

std::string comparison_markdown(const ComparisonResult& r) {
  std::ostringstream o;
  int dof = 0;
  for (const MethodSummary& s : r.table) dof = std::max(dof, s.nees_dof);
  o << r.submaps << " submaps, " << r.pairs.size() << " overlapping pairs, every method started "
    << "from dead reckoning."
    << (dof ? " NEES over " + std::to_string(dof) + " DOF (ideal: " + std::to_string(dof) + ")."
            : "")
    << "\n\n"
    << "| method | consistency RMS, worst pair removed [m] | consistency RMS, all pairs [m] | "
       "accepted | converged |"
    << (r.has_truth ? " correct (≤ 0.5 m, 0.5°) | median / RMS translation error [m] | "
                      "median rotation error [deg] | NEES mean (median), registration covariance | "
                      "NEES mean (median), factor covariance |"
                    : "")
    << " median time per pair [s] |\n|---|---|---|---|---|"
    << (r.has_truth ? "---|---|---|---|---|" : "") << "---|\n";
  for (const MethodSummary& s : r.table) {
    const bool reg = s.median_time_s >= 0;
    o << "| " << s.method << " | " << fmt(s.consistency_rms_without_worst, 4) << " | "
      << fmt(s.consistency_rms_all, 4) << " | "
      << (reg ? std::to_string(s.accepted) + " / " + std::to_string(s.pairs) : "—") << " | "
      << (reg ? std::to_string(s.converged) + " / " + std::to_string(s.pairs) : "—") << " |";
    if (r.has_truth)
      o << " " << s.correct << " / " << s.pairs << " | " << fmt(s.median_translation_error, 3)
        << " / " << fmt(s.rms_translation_error, 3) << " | " << fmt(s.median_rotation_error, 3)
        << " | "
        << (s.median_nees >= 0 ? fmt(s.mean_nees, 1) + " (" + fmt(s.median_nees, 1) + ")" : "—")
        << " | "
        << (s.median_nees >= 0
                ? fmt(s.mean_nees_factor, 2) + " (" + fmt(s.median_nees_factor, 2) + ")"
                : "—")
        << " |";
    o << " " << fmt(s.median_time_s, 3) << " |\n";
  }
  return o.str();
}

std::string comparison_csv(const ComparisonResult& r) {
  std::ostringstream o;
  o << "method,pairs,converged,accepted,correct,consistency_rms_without_worst,consistency_rms_all,"
       "median_translation_error,rms_translation_error,median_rotation_error_deg,median_nees,"
       "median_nees_factor,mean_nees,mean_nees_factor,"
       "nees_dof,median_time_s\n";
  for (const MethodSummary& s : r.table)
    o << s.method << "," << s.pairs << "," << s.converged << "," << s.accepted << "," << s.correct
      << "," << csv_num(s.consistency_rms_without_worst, 6) << ","
      << csv_num(s.consistency_rms_all, 6) << "," << csv_num(s.median_translation_error, 4) << ","
      << csv_num(s.rms_translation_error, 4) << "," << csv_num(s.median_rotation_error, 4) << ","
      << csv_num(s.median_nees, 3) << "," << csv_num(s.median_nees_factor, 3) << ","
      << csv_num(s.mean_nees, 3) << "," << csv_num(s.mean_nees_factor, 3) << "," << s.nees_dof
      << "," << csv_num(s.median_time_s, 4) << "\n";
  return o.str();
}

std::string comparison_pairs_csv(const ComparisonResult& r) {
  std::ostringstream o;
  o << "target,source,overlap,method,converged,accepted,verdict,consistency_rms,"
       "translation_error,rotation_error_deg,nees,nees_factor,iterations,inlier_ratio,time_s,"
       "error_x,error_y,error_z,error_yaw_deg\n";
  for (const PairMethodResult& p : r.rows) {
    std::string verdict = p.verdict;
    for (char& ch : verdict)
      if (ch == ',') ch = ';';
    o << p.pair.target << "," << p.pair.source << "," << csv_num(p.pair.overlap, 3) << ","
      << p.method << "," << p.converged << "," << p.accepted << "," << verdict << ","
      << csv_num(p.consistency_rms, 6) << "," << csv_num(p.translation_error, 4) << ","
      << csv_num(p.rotation_error, 4) << "," << csv_num(p.nees, 3) << ","
      << csv_num(p.nees_factor, 3) << "," << p.iterations << "," << csv_num(p.inlier_ratio, 3)
      << "," << csv_num(p.time_s, 4) << "," << csv_num(p.error.x(), 4) << ","
      << csv_num(p.error.y(), 4) << "," << csv_num(p.error.z(), 4) << ","
      << csv_num(p.error_yaw_deg, 4) << "\n";
  }
  return o.str();
}

}  // namespace slam
