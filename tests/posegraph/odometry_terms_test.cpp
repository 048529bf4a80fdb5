// Survey-wide odometry terms (posegraph/odometry_terms.hpp): a lawn-mower whose dead reckoning
// carries a compass deviation eps(yaw) = a cos(yaw) + b sin(yaw). The odometry's relative
// poses are right along each line and wrong at every turn; exact loops between the lines.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/pose.hpp"
#include "posegraph/marginals.hpp"
#include "posegraph/pose_graph.hpp"

namespace slam {
namespace {

struct DeviatedSurvey {
  std::vector<Eigen::Isometry3d> truth;
  PoseGraph graph;  ///< nodes at dead reckoning
};

// Lines along x (yaw 0 and pi, 20 m apart) and one cross line along y (yaw pi/2); nodes 25 m
// apart. Dead reckoning: heading off by eps(yaw), each displacement turned by the mean eps of
// its ends. Odometry sigmas 0.05 m and 0.05 deg (tight: a white model of the turns' jumps);
// loops exact with 0.02 m and 0.02 deg between nodes of neighbouring lines and the cross line.
DeviatedSurvey deviated_survey(double a, double b) {
  DeviatedSurvey s;
  const int lines = 4, per_line = 9;
  for (int l = 0; l < lines; ++l)
    for (int c = 0; c < per_line; ++c) {
      const bool east = l % 2 == 0;
      const double x = 25.0 * (east ? c : per_line - 1 - c);
      s.truth.push_back(make_pose(x, 20.0 * l, 0, 0, 0, east ? 0 : kPi));
    }
  for (int c = 0; c < 4; ++c)  // cross line back over the lines at x = 100 m
    s.truth.push_back(make_pose(100, 60.0 - 20.0 * c, 0, 0, 0, -kPi / 2));
  auto eps = [&](double yaw) { return a * std::cos(yaw) + b * std::sin(yaw); };
  auto yaw_of = [](const Eigen::Isometry3d& T) { return rpy_of(T.linear())[2]; };
  std::vector<Eigen::Isometry3d> dr(s.truth.size());
  for (std::size_t i = 0; i < s.truth.size(); ++i) {
    const double e = eps(yaw_of(s.truth[i]));
    Eigen::Vector3d p = s.truth[0].translation();
    if (i > 0) {
      const double mean = 0.5 * (e + eps(yaw_of(s.truth[i - 1])));
      p = dr[i - 1].translation() + Eigen::AngleAxisd(mean, Eigen::Vector3d::UnitZ()) *
                                        (s.truth[i].translation() - s.truth[i - 1].translation());
    }
    dr[i] = make_pose(p.x(), p.y(), p.z(), 0, 0, yaw_of(s.truth[i]) + e);
  }
  for (std::size_t i = 0; i < dr.size(); ++i) {
    PoseGraphNode n;
    n.id = static_cast<int>(i);
    n.T_world_node = dr[i];
    s.graph.nodes.push_back(n);
  }
  auto add = [&](int i, int j, bool loop, double st, double sr_deg) {
    PoseGraphEdge e;
    e.from = i, e.to = j, e.is_loop = loop;
    e.T_from_to = loop ? s.truth[i].inverse() * s.truth[j] : dr[i].inverse() * dr[j];
    Vector6d sigma;
    sigma << st, st, st, deg2rad(sr_deg), deg2rad(sr_deg), deg2rad(sr_deg);
    e.information = sigma.cwiseInverse().cwiseAbs2().asDiagonal();
    s.graph.edges.push_back(e);
  };
  for (std::size_t i = 0; i + 1 < dr.size(); ++i) add(i, i + 1, false, 0.05, 0.05);
  for (int l = 0; l + 1 < lines; ++l)
    for (int c = 0; c < per_line; c += 2) {
      const int i = l * per_line + c, j = (l + 1) * per_line + (per_line - 1 - c);
      add(i, j, true, 0.02, 0.02);
    }
  for (int c = 0; c < 4; ++c)  // the cross line meets line 3 - c at x = 100 m (c = 4)
    add((3 - c) * per_line + ((3 - c) % 2 == 0 ? 4 : per_line - 1 - 4), lines * per_line + c, true,
        0.02, 0.02);
  return s;
}

// RMS position error in the solution's gauge: truth moved so that node 0 is where it is held.
double rms_error(const DeviatedSurvey& s) {
  const Eigen::Isometry3d G = s.graph.nodes[0].T_world_node * s.truth[0].inverse();
  double sum = 0;
  for (std::size_t i = 0; i < s.truth.size(); ++i)
    sum += ((G * s.truth[i]).translation() - s.graph.nodes[i].T_world_node.translation())
               .squaredNorm();
  return std::sqrt(sum / s.truth.size());
}

PoseGraphOptions solver(double deviation_prior_deg) {
  PoseGraphOptions o;
  o.loss = PoseGraphOptions::Loss::kNone;
  o.deviation_prior = deviation_prior_deg;
  return o;
}

TEST(OdometryTerms, EstimatesTheCompassDeviationAndRemovesTheTurnsError) {
  const double a = deg2rad(0.4), b = deg2rad(-0.3);
  DeviatedSurvey plain = deviated_survey(a, b), with = plain;
  const double dr_error = rms_error(plain);
  ASSERT_TRUE(optimize_pose_graph(plain.graph, solver(0)).converged);
  ASSERT_TRUE(optimize_pose_graph(with.graph, solver(1.0)).converged);
  const double plain_error = rms_error(plain), with_error = rms_error(with);
  EXPECT_GT(dr_error, 0.5);
  EXPECT_GT(plain_error, 0.1) << "without the terms the map keeps part of the turns' jumps";
  EXPECT_LT(with_error, 0.02) << "dead reckoning " << dr_error << " m, plain " << plain_error;
  // a and b from the two line headings and the cross line, to a few percent (the prior pulls
  // only weakly: 1 deg against a measured to 0.01 deg).
  EXPECT_NEAR(rad2deg(with.graph.odometry_terms[1]), 0.4, 0.02);
  EXPECT_NEAR(rad2deg(with.graph.odometry_terms[2]), -0.3, 0.02);
  EXPECT_EQ(plain.graph.odometry_terms, Eigen::Vector3d::Zero());
  EXPECT_EQ(with.graph.odometry_terms[0], 0.0) << "no scale prior: the scale is held";
}

TEST(OdometryTerms, WithoutDeviationTheyStayNearZeroAndChangeNothing) {
  DeviatedSurvey plain = deviated_survey(0, 0), with = plain;
  ASSERT_TRUE(optimize_pose_graph(plain.graph, solver(0)).converged);
  ASSERT_TRUE(optimize_pose_graph(with.graph, solver(1.0)).converged);
  EXPECT_LT(with.graph.odometry_terms.norm(), 1e-6);
  EXPECT_LT(rms_error(with), 1e-4);
  EXPECT_LT(rms_error(plain), 1e-4);
}

TEST(OdometryTerms, TheMarginalsCarryTheirUncertainty) {
  // A survey of one heading cannot see the deviation: the terms add nothing, and the
  // covariances equal those without them. With turns they widen the far poses' yaw.
  DeviatedSurvey s = deviated_survey(deg2rad(0.4), deg2rad(-0.3));
  PoseGraph with = s.graph, plain = s.graph;
  optimize_pose_graph(with, solver(1.0));
  optimize_pose_graph(plain, solver(0));
  const PoseMarginals m_with = pose_marginals(with, solver(1.0));
  const PoseMarginals m_plain = pose_marginals(plain, solver(0));
  ASSERT_TRUE(m_with.valid && m_plain.valid);
  const std::size_t far = s.truth.size() - 1;
  EXPECT_GT(m_with.covariance[far](5, 5), 1.05 * m_plain.covariance[far](5, 5));
  // The terms' own covariance: measured by the loops far better than the 1 deg prior; the
  // held scale has none.
  ASSERT_TRUE(m_with.odometry_terms);
  EXPECT_FALSE(m_plain.odometry_terms);
  for (int k : {1, 2}) {
    EXPECT_GT(m_with.odometry_terms_covariance(k, k), 0.0);
    EXPECT_LT(std::sqrt(m_with.odometry_terms_covariance(k, k)), deg2rad(0.2));
  }
  EXPECT_EQ(m_with.odometry_terms_covariance(0, 0), 0.0);
}

}  // namespace
}  // namespace slam
