#include "pipeline/pose_vote.hpp"

#include <cmath>

#include "core/pose.hpp"

namespace slam {

Eigen::Isometry3d implied_source_pose(const VotePair& p) {
  return p.T_world_target * p.report.registration.T_target_source;
}

bool poses_agree(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const PoseVoteOptions& o) {
  const Eigen::Isometry3d d = a.inverse() * b;
  return d.translation().norm() <= o.agree_distance &&
         rad2deg(Eigen::AngleAxisd(d.linear()).angle()) <= o.agree_yaw;
}

PoseVoteResult vote_submap_pose(const std::vector<VotePair>& pairs,
                                const RegisterFrom& register_from, const PoseVoteOptions& o) {
  PoseVoteResult out;
  for (const VotePair& p : pairs) out.reports.push_back(p.report);
  // Hypotheses: the implied poses of the accepted registrations, greedily grouped in pair
  // order (a group is represented by its member with the highest inlier ratio); then those
  // of the registrations rejected only for their jump, which join a group or start a far one.
  auto propose = [&](std::size_t k, bool far) {
    const Eigen::Isometry3d T = implied_source_pose(pairs[k]);
    for (PoseHypothesis& h : out.hypotheses) {
      if (!poses_agree(h.T_world_source, T, o)) continue;
      if (pairs[k].report.registration.inlier_ratio >
          pairs[h.proposed_by.front()].report.registration.inlier_ratio) {
        h.T_world_source = T;
        h.proposed_by.insert(h.proposed_by.begin(), static_cast<int>(k));
      } else {
        h.proposed_by.push_back(static_cast<int>(k));
      }
      return;
    }
    out.hypotheses.push_back({T, {static_cast<int>(k)}, far, {}, 0.0});
  };
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (pairs[k].report.accepted) propose(k, false);
  for (std::size_t k = 0; k < pairs.size(); ++k)
    if (!pairs[k].report.accepted && pairs[k].report.beyond_jump_only) propose(k, true);
  out.contested =
      out.hypotheses.size() > 1 || (out.hypotheses.size() == 1 && out.hypotheses[0].far);
  if (!out.contested) return out;

  // Each hypothesis: every pair registered again from it; it is confirmed by the accepted
  // registrations that stay within agreement of it.
  std::vector<std::vector<PairReport>> again(out.hypotheses.size());
  for (std::size_t h = 0; h < out.hypotheses.size(); ++h) {
    PoseHypothesis& hyp = out.hypotheses[h];
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      again[h].push_back(register_from(k, hyp.T_world_source));
      const PairReport& r = again[h].back();
      if (!r.accepted) continue;
      const VotePair moved{r, pairs[k].T_world_target};
      if (!poses_agree(hyp.T_world_source, implied_source_pose(moved), o)) continue;
      hyp.confirmed_by.push_back(static_cast<int>(k));
      hyp.score += r.registration.inlier_ratio;
    }
    if (hyp.far && hyp.confirmed_by.size() < 2) continue;
    if (out.winner < 0 || hyp.score > out.hypotheses[out.winner].score)
      out.winner = static_cast<int>(h);
  }
  if (out.winner < 0) return out;  // only an unconfirmed far answer: the first verdicts stand
  const PoseHypothesis& win = out.hypotheses[out.winner];
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    bool confirms = false;
    for (int c : win.confirmed_by) confirms |= c == static_cast<int>(k);
    const PairReport& from_winner = again[out.winner][k];
    if (confirms) {
      out.reports[k] = from_winner;
    } else if (out.reports[k].accepted && from_winner.accepted &&
               poses_agree(from_winner.registration.T_target_source,
                           out.reports[k].registration.T_target_source, o)) {
      // From the winner's start it returned to its own answer: a relative pose that does
      // not depend on the start. Its disagreement lies in where the graph has its target
      // so far, which the graph itself judges (loop consistency, robust loss).
      out.reports[k].outcome = Verdict::kAccepted;
      out.reports[k].verdict = "accepted";
    } else if (out.reports[k].accepted) {
      out.reports[k].accepted = false;
      out.reports[k].outcome = Verdict::kPoseVote;
      out.reports[k].verdict =
          "disagrees with the submap pose most of its pairs confirm (pose vote: " +
          std::to_string(win.confirmed_by.size()) + " of " + std::to_string(pairs.size()) +
          " pairs)";
    }
  }
  return out;
}

}  // namespace slam
