#include "pipeline/incremental_mapper.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "core/free_memory.hpp"
#include "core/progress.hpp"
#include "mapping/nav_correction.hpp"
#include "overlap/uncertain_pairs.hpp"
#include "pipeline/factor_builder.hpp"
#include "pipeline/graph_pruning.hpp"
#include "pipeline/pose_vote.hpp"

namespace slam {
namespace {

// Track length [m] of `nav` between two times.
double track_between(const std::vector<NavSample>& nav, double t0, double t1) {
  double L = 0;
  NavSample prev = interpolate_nav(nav, t0);
  for (const NavSample& n : nav) {
    if (n.time <= t0 || n.time >= t1) continue;
    L += std::hypot(n.x - prev.x, n.y - prev.y);
    prev = n;
  }
  const NavSample last = interpolate_nav(nav, t1);
  return L + std::hypot(last.x - prev.x, last.y - prev.y);
}

// The map of `submaps` at poses `T`: anchors now, each submap's world points built when it
// is scored (its cloud read back from `store` when given: the truth clouds). `submaps`, `T`
// and `store` must outlive the placement.
MapPlacement place(const std::vector<Submap>& submaps, const std::vector<Eigen::Isometry3d>& T,
                   const std::vector<NavSample>& nav, const CloudStore* store = nullptr) {
  MapPlacement m;
  m.nav = &nav;
  for (std::size_t i = 0; i < submaps.size(); ++i) m.anchors.push_back(T[i].translation());
  m.make_points = [&submaps, &T, store](std::size_t i) {
    if (!store) return world_points(submaps[i], T[i]);
    return world_points(store->load(static_cast<int>(i), submaps[i]), T[i]);
  };
  return m;
}

// Registrations in this process (bathyslam run).
class LocalRegistration : public RegistrationSource {
 public:
  LocalRegistration(const PipelineConfig& config, const PipelineConfig& fine_only)
      : cfg_(config), fine_only_(fine_only) {}
  PairReport register_pair(const SubmapSet& set, PreparedSubmaps& prepared, const SubmapPair& pair,
                           const Eigen::Isometry3d& T_init, double source_overlap,
                           bool fine_only) override {
    return slam::register_pair(set, prepared, pair, T_init, source_overlap,
                               fine_only ? fine_only_ : cfg_);
  }

 private:
  const PipelineConfig& cfg_;
  const PipelineConfig& fine_only_;
};

}  // namespace

std::string describe_pair(const SubmapPair& pair, const PairReport& rep) {
  std::ostringstream msg;
  msg << "  pair " << pair.target << "-" << pair.source << " overlap "
      << std::round(pair.overlap * 100) << "%";
  if (pair.dilation > 0) msg << " (candidate within " << pair.dilation << " m)";
  if (rep.coarse.method != CoarseMethod::kNone)
    msg << ", coarse " << enum_name(rep.coarse.method) << ": "
        << (rep.coarse.success ? "moved " + std::to_string(rep.coarse.shift) + " m, " +
                                     std::to_string(rep.coarse.yaw) + " deg"
                               : rep.coarse.failure);
  msg << ": " << rep.verdict << " (" << rep.registration.iterations << " it, inliers "
      << std::round(rep.registration.inlier_ratio * 100) << "%, rms "
      << rep.registration.rms_distance << " m, " << rep.registration.time_s << " s";
  if (rep.truth_translation_error >= 0)
    msg << ", error vs truth " << rep.truth_translation_error << " m";
  msg << ")";
  if (rep.registration.strip_degenerate)
    msg << "; overlap " << std::round(rep.registration.overlap_length * 100) / 100 << " m x "
        << std::round(rep.registration.overlap_width * 100) / 100
        << " m, narrower than registration.min_overlap_extent: translation along its short "
           "axis and yaw are not observable and were held at the prediction (vertical "
           "offset and cross-strip position estimated)";
  return msg.str();
}

IncrementalMapper::IncrementalMapper(const Survey& survey, const PipelineConfig& config, Log log,
                                     RegistrationSource* source,
                                     std::filesystem::path scratch_parent)
    : survey_(survey),
      cfg_(with_threads(config)),
      fine_only_(cfg_),
      log_(std::move(log)),
      source_(source),
      scratch_parent_(std::move(scratch_parent)) {
  fine_only_.coarse.method = CoarseMethod::kNone;
  if (!source_) {
    own_source_ = std::make_unique<LocalRegistration>(cfg_, fine_only_);
    source_ = own_source_.get();
  }
}
IncrementalMapper::~IncrementalMapper() = default;

void IncrementalMapper::say(const std::string& s) const {
  if (log_) log_(s);
}

void IncrementalMapper::build_submaps(Survey* release) {
  if (survey_.nav_truth) truth_store_ = std::make_unique<CloudStore>(scratch_parent_);
  set_ = slam::build_submaps(survey_, cfg_, truth_store_.get(), release);
  after_submaps();
}

void IncrementalMapper::use_submaps(SubmapSet set) {
  set_ = std::move(set);
  if (!set_.truth_submaps.empty()) {  // the truth clouds wait on disk for the evaluation
    truth_store_ = std::make_unique<CloudStore>(scratch_parent_);
    for (Submap& t : set_.truth_submaps) truth_store_->put(t.span.id, t);
  }
  after_submaps();
}

void IncrementalMapper::after_submaps() {
  prepared_ = std::make_unique<PreparedSubmaps>(set_);
  out_.spikes_removed = set_.spikes_removed;
  out_.filters = set_.filters;
  n_ = static_cast<int>(set_.submaps.size());
  T_dr_.resize(n_);
  for (int i = 0; i < n_; ++i) T_dr_[i] = set_.submaps[i].T_world_submap;
  say("submaps: " + std::to_string(n_) + " (" + std::to_string(out_.spikes_removed) +
      " spikes removed)");
  for (const FilterStageReport& f : out_.filters.stages)
    say("  filter " + f.stage + ": " + std::to_string(f.removed) + " removed" +
        (f.stage == "mls" ? ", " + std::to_string(f.moved) + " moved" : std::string()));
}

void IncrementalMapper::find_pairs() {
  for (int i = 0; i < n_; ++i)
    footprints_.push_back(make_footprint(world_points(set_.submaps[i], T_dr_[i]), cfg_.overlap));
  // Track between consecutive anchors, and the horizontal variance the odometry chain
  // accumulates from submap 0 (widens the candidates by the pose uncertainty, if on).
  track_.assign(std::max(0, n_ - 1), 0.0);
  std::vector<double> chain_variance(n_, 0.0);
  for (int i = 0; i + 1 < n_; ++i) {
    track_[i] =
        track_between(survey_.nav, set_.submaps[i].anchor_time, set_.submaps[i + 1].anchor_time);
    const double s = std::max(cfg_.odometry.sigma_xy_min, cfg_.odometry.sigma_xy_per_m * track_[i]);
    chain_variance[i + 1] = chain_variance[i] + s * s;
  }
  pairs_ = find_candidate_pairs(footprints_, chain_variance, cfg_.overlap);
  say("overlapping pairs: " + std::to_string(pairs_.size()));
  if (pairs_.empty())
    out_.warnings.push_back("no overlapping submap pairs found: the map is dead reckoning only");
  // Pose graph: one node per submap at its DR pose (first one fixed: the gauge),
  // odometry factors between consecutive submaps.
  for (int i = 0; i < n_; ++i) graph_.nodes.push_back({i, T_dr_[i], i == 0});
  for (int i = 0; i + 1 < n_; ++i) {
    const double gap = survey_.pings[set_.submaps[i + 1].span.first_ping].time -
                       survey_.pings[set_.submaps[i].span.last_ping].time;
    graph_.edges.push_back(
        odometry_edge(i, i + 1, T_dr_[i], T_dr_[i + 1], track_[i], cfg_.odometry, gap));
  }
  edge_of_pair_.assign(pairs_.size(), -1);
  out_.pairs.resize(pairs_.size());
  pairs_of_source_.assign(n_, {});
  for (std::size_t k = 0; k < pairs_.size(); ++k) pairs_of_source_[pairs_[k].source].push_back(k);
  footprint_now_ = footprints_;
  footprint_pose_ = T_dr_;
}

// Solves the graph; loop factors inconsistent with the rest (chi2 above the 99.9 % bound
// of their DOF) are switched off one at a time and their pairs marked so.
void IncrementalMapper::prune(Progress* progress) {
  LoopConsistencyOptions consistency;
  consistency.enabled = cfg_.validation.loop_consistency;
  consistency.max_cycle_chi2 = cfg_.validation.loop_consistency_chi2;
  consistency.num_threads = cfg_.num_threads;
  const PrunedSolve r = solve_and_prune(graph_, cfg_.graph, consistency, progress, &consistency_);
  out_.graph = r.summary;
  for (std::size_t k = 0; k < pairs_.size(); ++k)
    if (edge_of_pair_[k] >= 0 && graph_.edges[edge_of_pair_[k]].enabled)
      out_.pairs[k].chi2_after = r.chi2[edge_of_pair_[k]];
  for (const PrunedEdge& off : r.switched_off) {
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      if (edge_of_pair_[k] != off.edge) continue;
      out_.pairs[k].accepted = false;
      out_.pairs[k].outcome = off.verdict;
      out_.pairs[k].chi2_after = off.chi2;
      out_.pairs[k].verdict = off.reason;
      say("  pair " + std::to_string(pairs_[k].target) + "-" + std::to_string(pairs_[k].source) +
          " switched off: " + off.reason);
    }
    for (InjectedLoop& inj : out_.injected_loops)
      if (inj.edge == off.edge) inj.rejected = true, inj.verdict = off.reason;
  }
}

// Fraction of pair k's source footprint shared with its target (dead reckoning).
double IncrementalMapper::source_overlap(std::size_t k) const {
  return static_cast<double>(pairs_[k].shared_cells) /
         static_cast<double>(std::max<std::size_t>(1, footprints_[pairs_[k].source].cells.size()));
}

// Pair k registered from a world pose of its source, its target where the graph has it.
PairReport IncrementalMapper::register_at(std::size_t k, const Eigen::Isometry3d& T_world_source,
                                          const PipelineConfig& c) const {
  const Eigen::Isometry3d T_init =
      graph_.nodes[pairs_[k].target].T_world_node.inverse() * T_world_source;
  return source_->register_pair(set_, *prepared_, pairs_[k], T_init, source_overlap(k),
                                &c == &fine_only_);
}

// Pair k registered from the relative pose of its nodes in the graph as solved so far.
PairReport IncrementalMapper::register_from_graph(std::size_t k) const {
  return register_at(k, graph_.nodes[pairs_[k].source].T_world_node, cfg_);
}

// When the registrations of submap j disagree on its pose: the pose vote decides.
void IncrementalMapper::vote(int j) {
  const std::vector<std::size_t>& ks = pairs_of_source_[j];
  std::vector<VotePair> vp;
  for (std::size_t k : ks)
    vp.push_back({out_.pairs[k], graph_.nodes[pairs_[k].target].T_world_node});
  auto from = [&](std::size_t i, const Eigen::Isometry3d& T_world_source) {
    return register_at(ks[i], T_world_source, fine_only_);
  };
  const PoseVoteResult v =
      vote_submap_pose(vp, from, {cfg_.validation.vote_distance, cfg_.validation.vote_yaw});
  if (!v.contested) return;
  for (std::size_t i = 0; i < ks.size(); ++i) out_.pairs[ks[i]] = v.reports[i];
  ++out_.pose_votes;
  std::ostringstream msg;
  msg << "  submap " << j << ": registrations disagree on its pose; vote between "
      << v.hypotheses.size() << " poses:";
  for (std::size_t h = 0; h < v.hypotheses.size(); ++h)
    msg << (static_cast<int>(h) == v.winner ? " [" : " ") << v.hypotheses[h].confirmed_by.size()
        << " pairs, score " << v.hypotheses[h].score
        << (static_cast<int>(h) == v.winner ? "]" : "");
  say(msg.str());
}

// Pairs that overlap at the poses of the graph solved so far (overlap.predicted_poses);
// footprints are recomputed only for submaps that moved by more than a quarter cell.
void IncrementalMapper::add_predicted_pairs(int j) {
  for (int i = 0; i <= j; ++i) {
    const Eigen::Isometry3d D = footprint_pose_[i].inverse() * graph_.nodes[i].T_world_node;
    const double reach = 100.0;  // [m] a rotation moves a submap's far end by about this lever arm
    if (D.translation().norm() + reach * Eigen::AngleAxisd(D.linear()).angle() <
        0.25 * cfg_.overlap.cell_size)
      continue;
    footprint_now_[i] =
        make_footprint(world_points(set_.submaps[i], graph_.nodes[i].T_world_node), cfg_.overlap);
    footprint_pose_[i] = graph_.nodes[i].T_world_node;
  }
  for (int i = 0; i < j; ++i) {
    bool known = false;
    for (std::size_t k : pairs_of_source_[j]) known |= pairs_[k].target == i;
    SubmapPair p;
    if (known || !overlapping_pair(footprint_now_[i], footprint_now_[j], i, j, cfg_.overlap, p))
      continue;
    pairs_.push_back(p);
    pairs_of_source_[j].push_back(pairs_.size() - 1);
    edge_of_pair_.push_back(-1);
    out_.pairs.emplace_back();
    say("  pair " + std::to_string(i) + "-" + std::to_string(j) +
        ": a candidate at the poses solved so far (not at dead reckoning)");
  }
}

bool IncrementalMapper::add_loop_factors(int j) {
  bool added = false;
  for (std::size_t k : pairs_of_source_[j]) {
    const PairReport& rep = out_.pairs[k];
    if (rep.accepted) {
      edge_of_pair_[k] = static_cast<int>(graph_.edges.size());
      graph_.edges.push_back(
          registration_edge(pairs_[k].target, pairs_[k].source, rep.registration, cfg_.validation));
      added = true;
    }
    say(describe_pair(pairs_[k], rep));
  }
  return added;
}

// Each submap's pose is predicted from the graph solved so far (its predecessor's
// optimised pose plus odometry), so late crossings start from a corrected guess instead of
// the full accumulated drift. Every registration is checked before it becomes a factor.
bool IncrementalMapper::register_incrementally() {
  Progress registering("pair registration", pairs_.size(), "pairs");
  for (int j = 1; j < n_; ++j) {
    if (cfg_.overlap.predicted_poses) add_predicted_pairs(j);
    registering.set_total(pairs_.size());
    registering.advance(pairs_of_source_[j].size());
    if (pairs_of_source_[j].empty()) continue;
    for (std::size_t k : pairs_of_source_[j]) out_.pairs[k] = register_from_graph(k);
    if (source_->pending()) return false;  // staged: this batch is the next round
    if (cfg_.validation.pose_vote) vote(j);
    if (source_->pending()) return false;
    if (add_loop_factors(j)) prune();
  }
  registering.finish();
  return true;
}

// With large drift the first predictions were metres off; now they are decimetres off,
// inside the fine registration's basin. Every loop is judged afresh, including those
// switched off before.
bool IncrementalMapper::refinement_passes() {
  for (int pass = 1; pass <= cfg_.refine_passes && !pairs_.empty(); ++pass) {
    graph_.edges.resize(static_cast<std::size_t>(std::max(0, n_ - 1)));  // the odometry factors
    std::fill(edge_of_pair_.begin(), edge_of_pair_.end(), -1);
    int accepted = 0;
    Progress refining("refinement pass " + std::to_string(pass), pairs_.size(), "pairs");
    for (std::size_t k = 0; k < pairs_.size(); ++k) {
      refining.advance();
      out_.pairs[k] = register_from_graph(k);
      if (source_->pending() || !out_.pairs[k].accepted) continue;
      edge_of_pair_[k] = static_cast<int>(graph_.edges.size());
      graph_.edges.push_back(registration_edge(pairs_[k].target, pairs_[k].source,
                                               out_.pairs[k].registration, cfg_.validation));
      ++accepted;
    }
    if (source_->pending()) return false;  // staged: this pass is the next round
    prune();
    refining.finish();
    int kept = 0;
    for (const PairReport& r : out_.pairs) kept += r.accepted;
    say("refinement pass " + std::to_string(pass) + ": " + std::to_string(accepted) + " of " +
        std::to_string(pairs_.size()) + " pairs accepted from the solved poses, " +
        std::to_string(kept) + " kept by the graph");
  }
  return true;
}

void IncrementalMapper::inject_wrong_loops() {
  if (cfg_.validation.inject_wrong_loops <= 0) return;
  LoopInjectionOptions inject;
  inject.fraction = cfg_.validation.inject_wrong_loops;
  inject.seed = static_cast<std::uint64_t>(cfg_.validation.inject_seed);
  out_.injected_loops = slam::inject_wrong_loops(graph_, inject);
  say("injected " + std::to_string(out_.injected_loops.size()) + " wrong loop factors (test aid)");
}

void IncrementalMapper::solve_and_check() {
  {
    Progress solving("optimisation", 0, "solves");
    prune(&solving);
  }
  const bool vertical_only = cfg_.validation.solution_check &&
                             cfg_.validation.single_loop_vertical_only &&
                             hold_single_loop_horizontal(graph_, T_dr_, cfg_.graph);
  if (vertical_only)
    say("solution check: a single loop cannot be cross-validated; it corrects the vertical "
        "offset only (validation.single_loop_vertical_only)");
  out_.solution_check = check_solution(graph_, T_dr_, set_.submaps, cfg_);
  out_.solution_check.vertical_only = vertical_only;
  if (out_.solution_check.ran) say("solution check: " + out_.solution_check.reason);
  if (!out_.solution_check.passed) {
    for (int i = 0; i < n_; ++i) graph_.nodes[i].T_world_node = T_dr_[i];
    out_.warnings.push_back("solution check failed: " + out_.solution_check.reason +
                            "; the result is dead reckoning");
  }
  out_.T_world_submap_opt.resize(n_);
  for (int i = 0; i < n_; ++i) out_.T_world_submap_opt[i] = graph_.nodes[i].T_world_node;
}

void IncrementalMapper::correct_navigation() {
  std::vector<SubmapCorrection> corr(n_);
  for (int i = 0; i < n_; ++i) {
    corr[i].t_begin = survey_.pings[set_.submaps[i].span.first_ping].time;
    corr[i].t_end = survey_.pings[set_.submaps[i].span.last_ping].time;
    corr[i].t_anchor = set_.submaps[i].anchor_time;
    if (i > 0) {  // consecutive pings at the usual interval: the same line, no transit between
      const SubmapSpan& a = set_.submaps[i - 1].span;
      const SubmapSpan& b = set_.submaps[i].span;
      const double interval =
          (corr[i - 1].t_end - corr[i - 1].t_begin) /
          static_cast<double>(std::max<std::size_t>(1, a.last_ping - a.first_ping));
      corr[i].continues_previous =
          b.first_ping == a.last_ping + 1 && corr[i].t_begin - corr[i - 1].t_end <= 1.5 * interval;
    }
    corr[i].T_world_submap_dr = T_dr_[i];
    corr[i].T_world_submap_opt = out_.T_world_submap_opt[i];
  }
  DeadReckoningTerms terms;  // zero unless the solve estimated them and its answer stands
  if (out_.graph.odometry_terms_estimated && out_.solution_check.passed) {
    terms.scale_error = graph_.odometry_terms[0];
    terms.deviation_cos = graph_.odometry_terms[1];
    terms.deviation_sin = graph_.odometry_terms[2];
  }
  out_.nav_corrected = slam::correct_navigation(survey_.nav, corr, terms);
  say("pose graph: " + out_.graph.message);
  if (out_.graph.odometry_terms_estimated) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(3) << "odometry terms estimated with the poses: compass "
      << "deviation " << rad2deg(out_.graph.odometry_terms[1]) << " cos(yaw) + "
      << rad2deg(out_.graph.odometry_terms[2]) << " sin(yaw) deg, DVL scale error "
      << std::setprecision(4) << 100 * out_.graph.odometry_terms[0] << " %";
    say(o.str());
  }
}

void IncrementalMapper::refine_trajectory() {
  if (!cfg_.refinement.enabled || !out_.solution_check.passed) return;
  std::vector<std::pair<int, int>> overlaps;  // (target, source) of the accepted pairs
  for (const PairReport& p : out_.pairs)
    if (p.accepted) overlaps.emplace_back(p.pair.target, p.pair.source);
  out_.refinement =
      slam::refine_trajectory(survey_, set_.submaps, overlaps, out_.nav_corrected, survey_.fixes,
                              cfg_.refinement, cfg_.point_noise, cfg_.num_threads);
  if (out_.refinement.ran) T_graph_ = out_.T_world_submap_opt, nav_graph_ = out_.nav_corrected;
  say("trajectory refinement: " + std::to_string(out_.refinement.knots) + " knots, " +
      std::to_string(out_.refinement.surface_residuals) + " sounding residuals, " +
      std::to_string(out_.refinement.time_s) + " s; " + out_.refinement.acceptance.reason);
  if (!out_.refinement.used()) {  // truth-free acceptance: not better, the graph's result stays
    out_.warnings.push_back("trajectory refinement not used: " + out_.refinement.acceptance.reason);
    return;
  }
  out_.nav_corrected = out_.refinement.nav;
  out_.T_world_submap_opt = out_.refinement.T_world_submap;
}

void IncrementalMapper::evaluate(const std::function<double(double, double)>& seabed) {
  prepared_.reset();  // registration is over: its prepared clouds (kd-trees, covariances) go
  return_free_memory();
  std::vector<Eigen::Isometry3d> T_truth;
  for (const Submap& t : set_.truth_submaps) T_truth.push_back(t.T_world_submap);
  const MapPlacement dr = place(set_.submaps, T_dr_, survey_.nav);
  MapPlacement opt = place(set_.submaps, out_.T_world_submap_opt, out_.nav_corrected);
  if (out_.refinement.used()) {  // every sounding by its ping
    opt.make_points = nullptr;
    opt.points = out_.refinement.world_points;
  }
  MapPlacement truth;
  if (survey_.nav_truth)
    truth = place(set_.truth_submaps, T_truth, *survey_.nav_truth, truth_store_.get());
  const SurveyMapMetrics m =
      evaluate_survey_maps(dr, opt, survey_.nav_truth ? &truth : nullptr, cfg_.evaluation, seabed);
  out_.metrics_dr = m.dr;
  out_.metrics_optimized = m.evaluated;
  out_.metrics_truth = m.truth;
  if (!T_graph_.empty())  // the refinement ran: the graph's map beside it (itself if not kept)
    out_.metrics_graph =
        out_.refinement.used()
            ? evaluate_placement(place(set_.submaps, T_graph_, nav_graph_), cfg_.evaluation,
                                 truth.anchors, survey_.nav_truth ? &*survey_.nav_truth : nullptr,
                                 seabed)
            : out_.metrics_optimized;
  // The truth clouds (28 B a sounding, on disk) are not needed after this: registration has
  // scored its pairs against their poses, and uncertainty uses the survey's true navigation.
  std::vector<Submap>().swap(set_.truth_submaps);
  truth_store_.reset();
  return_free_memory();  // the consistency buckets' hash-map nodes, before the uncertainty
}

void IncrementalMapper::estimate_uncertainty(const std::function<double(double, double)>& seabed) {
  if (!cfg_.uncertainty.enabled) return;
  const UncertaintyInputs in{cfg_.graph, cfg_.point_noise, cfg_.uncertainty,
                             cfg_.output.dem_cell_size, cfg_.num_threads};
  out_.uncertainty =
      slam::estimate_uncertainty(survey_, set_.submaps, graph_, T_dr_, out_.T_world_submap_opt,
                                 out_.solution_check.passed, in, seabed);
  if (!out_.uncertainty.computed)
    out_.warnings.push_back("uncertainty: " + out_.uncertainty.message);
}

PipelineResult IncrementalMapper::take_result() {
  out_.submaps = std::move(set_.submaps);
  return std::move(out_);
}

}  // namespace slam
