// The pose vote between disagreeing registrations of one submap, with a stand-in for the
// registration whose basins are known: the right pose must win a 2-2 split, an agreeing
// set must be left alone, and a far answer needs a second witness.
#include "pipeline/pose_vote.hpp"

#include <gtest/gtest.h>

#include "core/pose.hpp"

namespace slam {
namespace {

const Eigen::Isometry3d kTruth = make_pose(100, 40, -30, 0, 0, 0.2);   // world pose of the source
const Eigen::Isometry3d kWrong = make_pose(117, 41, -30, 0, 0, 0.23);  // a neighbouring minimum

Eigen::Isometry3d target_pose(int k) { return make_pose(60.0 * k, -20.0 * k, -30, 0, 0, 0.1 * k); }

double distance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

PairReport report(int k, const Eigen::Isometry3d& T_world_source, bool accepted,
                  double inliers = 0.5) {
  PairReport r;
  r.accepted = accepted;
  r.outcome = accepted ? Verdict::kAccepted : Verdict::kTranslationJump;
  r.verdict = accepted ? "accepted" : "moved 17 m from dead reckoning (max 10)";
  r.registration.T_target_source = target_pose(k).inverse() * T_world_source;
  r.registration.inlier_ratio = inliers;
  return r;
}

// Pairs listed in `trapped` have a second minimum at kWrong (3 m basin); every pair
// converges to the truth from within 12 m of it, and fails from further away.
RegisterFrom registration_with_basins(std::vector<int> trapped, int* calls) {
  return [trapped, calls](std::size_t k, const Eigen::Isometry3d& start) {
    ++*calls;
    const bool has_trap =
        std::find(trapped.begin(), trapped.end(), static_cast<int>(k)) != trapped.end();
    if (has_trap && distance(start, kWrong) < 3)
      return report(static_cast<int>(k), kWrong, true, 0.45);
    if (distance(start, kTruth) < 12) return report(static_cast<int>(k), kTruth, true, 0.5);
    return report(static_cast<int>(k), start, false);
  };
}

std::vector<VotePair> pairs_from(const std::vector<PairReport>& reports) {
  std::vector<VotePair> v;
  for (std::size_t k = 0; k < reports.size(); ++k)
    v.push_back({reports[k], target_pose(static_cast<int>(k))});
  return v;
}

TEST(PoseVote, TheRightPoseWinsATwoTwoSplit) {
  int calls = 0;
  const auto pairs = pairs_from({report(0, kTruth, true), report(1, kTruth, true),
                                 report(2, kWrong, true, 0.45), report(3, kWrong, true, 0.45)});
  const PoseVoteResult v = vote_submap_pose(pairs, registration_with_basins({2, 3}, &calls), {});
  ASSERT_TRUE(v.contested);
  ASSERT_EQ(v.hypotheses.size(), 2u);
  ASSERT_EQ(v.winner, 0);
  EXPECT_EQ(v.hypotheses[0].confirmed_by.size(),
            4u);  // from the truth even the trapped pairs find it
  EXPECT_EQ(v.hypotheses[1].confirmed_by.size(), 2u);  // from the trap only the trapped pairs stay
  EXPECT_EQ(calls, 8);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_TRUE(v.reports[k].accepted) << k;
    EXPECT_LT(
        distance(implied_source_pose({v.reports[k], target_pose(static_cast<int>(k))}), kTruth),
        1e-9);
  }
}

TEST(PoseVote, RegistrationsThatDoNotConfirmTheWinnerAreRejected) {
  int calls = 0;
  // Pair 2 sits in its trap near kWrong; from the truth it lands somewhere else again:
  // its answer depends on where it starts.
  const Eigen::Isometry3d elsewhere = make_pose(93, 35, -30, 0, 0, 0.17);
  auto reg = [&](std::size_t k, const Eigen::Isometry3d& start) {
    if (k == 2) {
      ++calls;
      return report(2, distance(start, kWrong) < 3 ? kWrong : elsewhere, true, 0.45);
    }
    return registration_with_basins({}, &calls)(k, start);
  };
  const auto pairs =
      pairs_from({report(0, kTruth, true), report(1, kTruth, true), report(2, kWrong, true, 0.45)});
  const PoseVoteResult v = vote_submap_pose(pairs, reg, {});
  ASSERT_EQ(v.winner, 0);
  EXPECT_TRUE(v.reports[0].accepted);
  EXPECT_TRUE(v.reports[1].accepted);
  EXPECT_FALSE(v.reports[2].accepted);
  EXPECT_EQ(v.reports[2].outcome, Verdict::kPoseVote);
  EXPECT_NE(v.reports[2].verdict.find("pose vote"), std::string::npos);
}

TEST(PoseVote, AnAnswerThatDoesNotDependOnTheStartIsLeftToTheGraph) {
  // Pair 2 finds the same relative pose from every start: its disagreement is where the
  // graph has its target so far (here 17 m off), not a local minimum.
  int calls = 0;
  auto reg = [&](std::size_t k, const Eigen::Isometry3d& start) {
    if (k == 2) {
      ++calls;
      return report(2, kWrong, true, 0.45);
    }
    return registration_with_basins({}, &calls)(k, start);
  };
  const auto pairs =
      pairs_from({report(0, kTruth, true), report(1, kTruth, true), report(2, kWrong, true, 0.45)});
  const PoseVoteResult v = vote_submap_pose(pairs, reg, {});
  ASSERT_EQ(v.winner, 0);
  EXPECT_EQ(v.hypotheses[0].confirmed_by.size(), 2u);
  EXPECT_TRUE(v.reports[2].accepted);
  EXPECT_LT(distance(implied_source_pose({v.reports[2], target_pose(2)}), kWrong), 1e-9);
}

TEST(PoseVote, AgreeingRegistrationsAreLeftAlone) {
  int calls = 0;
  const auto pairs = pairs_from({report(0, kTruth, true),
                                 report(1, kTruth * make_pose(0.5, 0.3, 0, 0, 0, 0.01), true),
                                 report(2, kTruth, false)});
  const PoseVoteResult v = vote_submap_pose(pairs, registration_with_basins({}, &calls), {});
  EXPECT_FALSE(v.contested);
  EXPECT_EQ(v.winner, -1);
  EXPECT_EQ(calls, 0);
  EXPECT_FALSE(v.reports[2].accepted);
}

TEST(PoseVote, AFarAnswerNeedsASecondWitness) {
  // Nothing accepted; one registration found the truth but moved beyond the jump bound.
  PairReport far = report(0, kTruth, false);
  far.beyond_jump_only = true;
  int calls = 0;
  // Only pair 0 reaches the truth: a lone witness, not adopted.
  auto lone = [&](std::size_t k, const Eigen::Isometry3d& start) {
    ++calls;
    return k == 0 ? report(0, kTruth, true) : report(static_cast<int>(k), start, false);
  };
  PoseVoteResult v = vote_submap_pose(pairs_from({far, report(1, kTruth, false)}), lone, {});
  EXPECT_TRUE(v.contested);
  EXPECT_EQ(v.winner, -1);
  EXPECT_FALSE(v.reports[0].accepted);
  EXPECT_FALSE(v.reports[1].accepted);
  // Pair 1, registered from the far answer, confirms it: adopted.
  v = vote_submap_pose(pairs_from({far, report(1, kTruth, false)}),
                       registration_with_basins({}, &calls), {});
  ASSERT_EQ(v.winner, 0);
  EXPECT_TRUE(v.reports[0].accepted);
  EXPECT_TRUE(v.reports[1].accepted);
}

}  // namespace
}  // namespace slam
