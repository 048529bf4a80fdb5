#include "pipeline/pipeline.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "mapping/nav_correction.hpp"
#include "overlap/uncertain_pairs.hpp"
#include "pipeline/factor_builder.hpp"
#include "pipeline/graph_pruning.hpp"
#include "pipeline/pose_vote.hpp"
#include "pipeline/submap_builder.hpp"

namespace slam {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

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

std::vector<std::vector<Eigen::Vector3d>> place(const std::vector<Submap>& submaps,
                                                const std::vector<Eigen::Isometry3d>& T) {
  std::vector<std::vector<Eigen::Vector3d>> maps;
  for (std::size_t i = 0; i < submaps.size(); ++i) maps.push_back(world_points(submaps[i], T[i]));
  return maps;
}

std::vector<Eigen::Vector3d> positions(const std::vector<Eigen::Isometry3d>& T) {
  std::vector<Eigen::Vector3d> p;
  for (const auto& t : T) p.push_back(t.translation());
  return p;
}

}  // namespace

PipelineResult run_pipeline(const Survey& survey, const PipelineConfig& cfg, const Log& log,
                            const std::function<double(double, double)>& seabed) {
  PipelineResult out;
  const auto t_start = Clock::now();
  std::ostringstream msg;
  auto say = [&](const std::string& s) { if (log) log(s); };

  // 1. Submaps from dead reckoning, cleaned.
  auto t0 = Clock::now();
  SubmapSet set = build_submaps(survey, cfg);
  out.spikes_removed = set.spikes_removed;
  out.filters = set.filters;
  const std::vector<Submap>& truth_submaps = set.truth_submaps;
  const int n = static_cast<int>(set.submaps.size());
  std::vector<Eigen::Isometry3d> T_dr(n);
  for (int i = 0; i < n; ++i) T_dr[i] = set.submaps[i].T_world_submap;
  out.times.submaps = since(t0);
  say("submaps: " + std::to_string(n) + " (" + std::to_string(out.spikes_removed) +
      " spikes removed)");
  for (const FilterStageReport& f : out.filters.stages)
    say("  filter " + f.stage + ": " + std::to_string(f.removed) + " removed" +
        (f.stage == "mls" ? ", " + std::to_string(f.moved) + " moved" : std::string()));

  // 2. Overlapping pairs from the swath footprints.
  t0 = Clock::now();
  std::vector<Footprint> footprints;
  for (int i = 0; i < n; ++i)
    footprints.push_back(make_footprint(world_points(set.submaps[i], T_dr[i]), cfg.overlap));
  // Track between consecutive anchors, and the horizontal variance the odometry chain
  // accumulates from submap 0 (widens the candidates by the pose uncertainty, if on).
  std::vector<double> track(std::max(0, n - 1)), chain_variance(n, 0.0);
  for (int i = 0; i + 1 < n; ++i) {
    track[i] = track_between(survey.nav, set.submaps[i].anchor_time, set.submaps[i + 1].anchor_time);
    const double s = std::max(cfg.odometry.sigma_xy_min, cfg.odometry.sigma_xy_per_m * track[i]);
    chain_variance[i + 1] = chain_variance[i] + s * s;
  }
  std::vector<SubmapPair> pairs = find_candidate_pairs(footprints, chain_variance, cfg.overlap);
  out.times.pairs = since(t0);
  say("overlapping pairs: " + std::to_string(pairs.size()));
  if (pairs.empty())
    out.warnings.push_back("no overlapping submap pairs found: the map is dead reckoning only");

  // Pose graph: one node per submap at its DR pose (first one fixed: the gauge),
  // odometry factors between consecutive submaps.
  t0 = Clock::now();
  PoseGraph graph;
  for (int i = 0; i < n; ++i) graph.nodes.push_back({i, T_dr[i], i == 0});
  for (int i = 0; i + 1 < n; ++i) {
    const double gap = survey.pings[set.submaps[i + 1].span.first_ping].time -
                       survey.pings[set.submaps[i].span.last_ping].time;
    graph.edges.push_back(
        odometry_edge(i, i + 1, T_dr[i], T_dr[i + 1], track[i], cfg.odometry, gap));
  }
  // 3. Register pairs in time order. Each submap's pose is predicted from the graph
  //    solved so far (its predecessor's optimised pose plus odometry), so late
  //    crossings start from a corrected guess instead of the full accumulated drift.
  //    When the registrations of a new submap disagree on its pose, the pose vote decides
  //    (pipeline/pose_vote.hpp); with overlap.predicted_poses its pairs are also looked for
  //    at the poses solved so far.
  //    Every registration is checked before it becomes a factor; after each solve,
  //    loop factors inconsistent with the rest (chi2 above the 99.9 % bound of
  //    their DOF) are switched off one at a time.
  std::vector<int> edge_of_pair(pairs.size(), -1);
  out.pairs.resize(pairs.size());
  auto prune = [&](Progress* progress = nullptr) {
    LoopConsistencyOptions consistency;
    consistency.enabled = cfg.validation.loop_consistency;
    consistency.max_cycle_chi2 = cfg.validation.loop_consistency_chi2;
    const PrunedSolve r = solve_and_prune(graph, cfg.graph, consistency, progress);
    out.graph = r.summary;
    for (std::size_t k = 0; k < pairs.size(); ++k)
      if (edge_of_pair[k] >= 0 && graph.edges[edge_of_pair[k]].enabled)
        out.pairs[k].chi2_after = r.chi2[edge_of_pair[k]];
    for (const PrunedEdge& off : r.switched_off) {
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        if (edge_of_pair[k] != off.edge) continue;
        out.pairs[k].accepted = false;
        out.pairs[k].chi2_after = off.chi2;
        out.pairs[k].verdict = off.reason;
        say("  pair " + std::to_string(pairs[k].target) + "-" + std::to_string(pairs[k].source) +
            " switched off: " + off.reason);
      }
      for (InjectedLoop& inj : out.injected_loops)
        if (inj.edge == off.edge) inj.rejected = true, inj.verdict = off.reason;
    }
  };
  // Fraction of pair k's source footprint shared with its target (dead reckoning).
  auto source_overlap = [&](std::size_t k) {
    return static_cast<double>(pairs[k].shared_cells) /
           static_cast<double>(std::max<std::size_t>(1, footprints[pairs[k].source].cells.size()));
  };
  // Pair k registered from a world pose of its source, its target where the graph has it.
  auto register_at = [&](std::size_t k, const Eigen::Isometry3d& T_world_source, const PipelineConfig& c) {
    const Eigen::Isometry3d T_init = graph.nodes[pairs[k].target].T_world_node.inverse() * T_world_source;
    return register_pair(set, pairs[k], T_init, source_overlap(k), c);
  };
  // Pair k registered from the relative pose of its nodes in the graph as solved so far.
  auto register_from_graph = [&](std::size_t k) {
    return register_at(k, graph.nodes[pairs[k].source].T_world_node, cfg);
  };
  std::vector<std::vector<std::size_t>> pairs_of_source(n);
  for (std::size_t k = 0; k < pairs.size(); ++k) pairs_of_source[pairs[k].source].push_back(k);
  // When the registrations of submap j disagree on its pose: the pose vote decides.
  PipelineConfig fine_only = cfg;
  fine_only.coarse.method = "none";
  auto vote = [&](int j) {
    const std::vector<std::size_t>& ks = pairs_of_source[j];
    std::vector<VotePair> vp;
    for (std::size_t k : ks) vp.push_back({out.pairs[k], graph.nodes[pairs[k].target].T_world_node});
    auto from = [&](std::size_t i, const Eigen::Isometry3d& T_world_source) {
      return register_at(ks[i], T_world_source, fine_only);
    };
    const PoseVoteResult v = vote_submap_pose(vp, from, {cfg.validation.vote_distance, cfg.validation.vote_yaw});
    if (!v.contested) return;
    for (std::size_t i = 0; i < ks.size(); ++i) out.pairs[ks[i]] = v.reports[i];
    ++out.pose_votes;
    msg.str("");
    msg << "  submap " << j << ": registrations disagree on its pose; vote between "
        << v.hypotheses.size() << " poses:";
    for (std::size_t h = 0; h < v.hypotheses.size(); ++h)
      msg << (static_cast<int>(h) == v.winner ? " [" : " ") << v.hypotheses[h].confirmed_by.size()
          << " pairs, score " << v.hypotheses[h].score << (static_cast<int>(h) == v.winner ? "]" : "");
    say(msg.str());
  };
  // Pairs that overlap at the poses of the graph solved so far (overlap.predicted_poses);
  // footprints are recomputed only for submaps that moved by more than a quarter cell.
  std::vector<Footprint> footprint_now = footprints;
  std::vector<Eigen::Isometry3d> footprint_pose = T_dr;
  auto add_predicted_pairs = [&](int j) {
    for (int i = 0; i <= j; ++i) {
      const Eigen::Isometry3d D = footprint_pose[i].inverse() * graph.nodes[i].T_world_node;
      const double reach = 100.0;  // [m] a rotation moves a submap's far end by about this lever arm
      if (D.translation().norm() + reach * Eigen::AngleAxisd(D.linear()).angle() < 0.25 * cfg.overlap.cell_size)
        continue;
      footprint_now[i] = make_footprint(world_points(set.submaps[i], graph.nodes[i].T_world_node), cfg.overlap);
      footprint_pose[i] = graph.nodes[i].T_world_node;
    }
    for (int i = 0; i < j; ++i) {
      bool known = false;
      for (std::size_t k : pairs_of_source[j]) known |= pairs[k].target == i;
      SubmapPair p;
      if (known || !overlapping_pair(footprint_now[i], footprint_now[j], i, j, cfg.overlap, p)) continue;
      pairs.push_back(p);
      pairs_of_source[j].push_back(pairs.size() - 1);
      edge_of_pair.push_back(-1);
      out.pairs.emplace_back();
      say("  pair " + std::to_string(i) + "-" + std::to_string(j) +
          ": a candidate at the poses solved so far (not at dead reckoning)");
    }
  };
  Progress registering("pair registration", pairs.size(), "pairs");
  for (int j = 1; j < n; ++j) {
    if (cfg.overlap.predicted_poses) add_predicted_pairs(j);
    registering.set_total(pairs.size());
    registering.advance(pairs_of_source[j].size());
    if (pairs_of_source[j].empty()) continue;
    for (std::size_t k : pairs_of_source[j]) out.pairs[k] = register_from_graph(k);
    if (cfg.validation.pose_vote) vote(j);
    bool added = false;
    for (std::size_t k : pairs_of_source[j]) {
      const int a = pairs[k].target, b = pairs[k].source;
      const PairReport& rep = out.pairs[k];
      if (rep.accepted) {
        edge_of_pair[k] = static_cast<int>(graph.edges.size());
        graph.edges.push_back(registration_edge(a, b, rep.registration, cfg.validation));
        added = true;
      }
      msg.str("");
      msg << "  pair " << a << "-" << b << " overlap " << std::round(pairs[k].overlap * 100) << "%";
      if (pairs[k].dilation > 0) msg << " (candidate within " << pairs[k].dilation << " m)";
      if (rep.coarse.method != "none")
        msg << ", coarse " << rep.coarse.method << ": "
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
      say(msg.str());
    }
    if (added) prune();
  }
  registering.finish();
  // 3b. Refinement passes: every pair registered again from the poses of the solved graph
  //     (with large drift the first predictions were metres off; now they are decimetres
  //     off, inside the fine registration's basin), its loop factors rebuilt and the graph
  //     solved again. Every loop is judged afresh, including those switched off before.
  for (int pass = 1; pass <= cfg.refine_passes && !pairs.empty(); ++pass) {
    graph.edges.resize(static_cast<std::size_t>(std::max(0, n - 1)));  // the odometry factors
    std::fill(edge_of_pair.begin(), edge_of_pair.end(), -1);
    int accepted = 0;
    Progress refining("refinement pass " + std::to_string(pass), pairs.size(), "pairs");
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      refining.advance();
      out.pairs[k] = register_from_graph(k);
      if (!out.pairs[k].accepted) continue;
      edge_of_pair[k] = static_cast<int>(graph.edges.size());
      graph.edges.push_back(registration_edge(pairs[k].target, pairs[k].source,
                                              out.pairs[k].registration, cfg.validation));
      ++accepted;
    }
    prune();
    refining.finish();
    int kept = 0;
    for (const PairReport& r : out.pairs) kept += r.accepted;
    say("refinement pass " + std::to_string(pass) + ": " + std::to_string(accepted) + " of " +
        std::to_string(pairs.size()) + " pairs accepted from the solved poses, " +
        std::to_string(kept) + " kept by the graph");
  }
  out.times.registration = since(t0);
  // Testing aid: deliberately wrong loop factors, to measure the outlier rejection.
  if (cfg.validation.inject_wrong_loops > 0) {
    LoopInjectionOptions inject;
    inject.fraction = cfg.validation.inject_wrong_loops;
    inject.seed = static_cast<std::uint64_t>(cfg.validation.inject_seed);
    out.injected_loops = inject_wrong_loops(graph, inject);
    say("injected " + std::to_string(out.injected_loops.size()) + " wrong loop factors (test aid)");
  }

  // 4. Final solve of the whole graph (and pruning) from the incremental estimate.
  t0 = Clock::now();
  {
    Progress solving("optimisation", 0, "solves");
    prune(&solving);
  }
  // 4b. Truth-free check that the solution beats dead reckoning (loop cross-validation);
  //     if it does not, the result is dead reckoning, loudly.
  out.solution_check = check_solution(graph, T_dr, set.submaps, cfg);
  if (out.solution_check.ran) say("solution check: " + out.solution_check.reason);
  if (!out.solution_check.passed) {
    for (int i = 0; i < n; ++i) graph.nodes[i].T_world_node = T_dr[i];
    out.warnings.push_back("solution check failed: " + out.solution_check.reason +
                           "; the result is dead reckoning");
  }
  out.T_world_submap_opt.resize(n);
  for (int i = 0; i < n; ++i) out.T_world_submap_opt[i] = graph.nodes[i].T_world_node;
  std::vector<SubmapCorrection> corr(n);
  for (int i = 0; i < n; ++i) {
    corr[i].t_begin = survey.pings[set.submaps[i].span.first_ping].time;
    corr[i].t_end = survey.pings[set.submaps[i].span.last_ping].time;
    corr[i].T_world_submap_dr = T_dr[i];
    corr[i].T_world_submap_opt = out.T_world_submap_opt[i];
  }
  out.nav_corrected = correct_navigation(survey.nav, corr);
  out.times.graph = since(t0);
  say("pose graph: " + out.graph.message);

  // 5. Evaluate DR, optimised and (simulated) ground-truth maps side by side.
  t0 = Clock::now();
  Progress evaluating("evaluation", truth_submaps.empty() ? 2 : 3, "maps");
  std::vector<Eigen::Vector3d> truth_anchors;
  for (const Submap& t : truth_submaps) truth_anchors.push_back(t.T_world_submap.translation());
  const std::vector<NavSample>* nav_truth = survey.nav_truth ? &*survey.nav_truth : nullptr;
  out.metrics_dr = evaluate_map(place(set.submaps, T_dr), cfg.evaluation, positions(T_dr),
                                truth_anchors, survey.nav, nav_truth, seabed);
  evaluating.advance();
  out.metrics_optimized =
      evaluate_map(place(set.submaps, out.T_world_submap_opt), cfg.evaluation,
                   positions(out.T_world_submap_opt), truth_anchors, out.nav_corrected, nav_truth, seabed);
  evaluating.advance();
  if (!truth_submaps.empty()) {
    std::vector<std::vector<Eigen::Vector3d>> maps;
    for (const Submap& t : truth_submaps) maps.push_back(world_points(t, t.T_world_submap));
    out.metrics_truth = evaluate_map(maps, cfg.evaluation, truth_anchors, truth_anchors,
                                     *survey.nav_truth, nav_truth, seabed);
    evaluating.advance();
  }
  evaluating.finish();
  out.times.evaluation = since(t0);
  out.submaps = std::move(set.submaps);
  out.times.total = since(t_start);
  return out;
}

}  // namespace slam
