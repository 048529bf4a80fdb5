// The survey-wide odometry terms in the pipeline (posegraph/odometry_terms.hpp): on a survey
// whose compass deviation is 3x the pockmarks AUV's (a cos(yaw) + b sin(yaw) with a = -0.45,
// b = -0.75 deg in yaw terms: the simulator's deviation_cos 0.25 / deviation_sin 0.15 deg of the
// compass heading, times 3), the solve that estimates them recovers the deviation and lands
// closer to the truth than the one that does not (measured 1.34 -> 0.64 m nav ATE, DR 8.28 m);
// the solution check passes it.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "config/config_yaml.hpp"
#include "core/pose.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/run_outputs.hpp"
#include "sim/simulator.hpp"

namespace slam {
namespace {

TEST(OdometryTermsPipeline, EstimatesTheDeviationAndImprovesTheNavigation) {
  SimulationConfig sc;
  sc.scene = "pockmarks";
  sc.scale = "small";
  sc.seed = 21;
  sc.bias_factor = 3;
  const SimulatedSurvey sim = simulate(sc);
  const PipelineResult plain = run_pipeline(
      sim.survey, load_pipeline_config("", {"graph.deviation_prior=0", "graph.scale_prior=0"}),
      nullptr);
  const PipelineResult with = run_pipeline(
      sim.survey, load_pipeline_config("", {"graph.deviation_prior=1", "graph.scale_prior=0"}),
      nullptr);
  const double dr = plain.metrics_dr.nav_ate.ate_rms;
  const double ate_plain = plain.metrics_optimized.nav_ate.ate_rms;
  const double ate_with = with.metrics_optimized.nav_ate.ate_rms;
  std::cout << "nav ATE: DR " << dr << " m, without the terms " << ate_plain << " m, with "
            << ate_with << " m; deviation a " << rad2deg(with.graph.odometry_terms[1]) << ", b "
            << rad2deg(with.graph.odometry_terms[2]) << " deg\n";
  EXPECT_FALSE(plain.graph.odometry_terms_estimated);
  ASSERT_TRUE(with.graph.odometry_terms_estimated);
  EXPECT_TRUE(with.solution_check.passed);
  EXPECT_LT(ate_with, 0.8 * ate_plain);
  // Measured -0.40 and -0.55 deg (the heading random walk and the 1 deg prior take a share).
  EXPECT_NEAR(rad2deg(with.graph.odometry_terms[1]), -0.45, 0.15);
  EXPECT_NEAR(rad2deg(with.graph.odometry_terms[2]), -0.75, 0.3);
  EXPECT_EQ(with.graph.odometry_terms[0], 0.0) << "scale_prior 0 holds the scale";
  // Their 1-sigma from the marginals, reported in metrics.json: the data, not the 1 deg prior.
  const PoseMarginals& m = with.uncertainty.optimized.marginals;
  ASSERT_TRUE(m.odometry_terms);
  const double sigma_b = rad2deg(std::sqrt(m.odometry_terms_covariance(2, 2)));
  std::cout << "sigma of b " << sigma_b << " deg\n";
  EXPECT_GT(sigma_b, 0.0);
  EXPECT_LT(sigma_b, 0.5);
  EXPECT_NE(metrics_json(with).find("\"odometry_terms_sigma\""), std::string::npos);
  EXPECT_EQ(metrics_json(plain).find("\"odometry_terms_sigma\""), std::string::npos);
}

}  // namespace
}  // namespace slam
