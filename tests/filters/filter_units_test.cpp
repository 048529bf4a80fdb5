// Each filter on small clouds with a known answer; the chain keeps the truth copy in
// step; bad settings are errors naming the key; the noisy simulation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

#include "config/config_yaml.hpp"
#include "core/error.hpp"
#include "filters/filter_chain.hpp"
#include "sim/simulator.hpp"

namespace slam {
namespace {

// Pings along x every 0.5 m, beams across y every 0.25 m, on z = 0.1 x with 2 cm noise.
struct Stream {
  PointCloud cloud;
  std::vector<std::uint32_t> ping;
};
Stream plane_stream(int pings, int beams) {
  Stream s;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> N(0, 0.02);
  for (int i = 0; i < pings; ++i)
    for (int j = 0; j < beams; ++j) {
      s.cloud.points.emplace_back(0.5 * i, 0.25 * j, 0.05 * i + N(rng));
      s.ping.push_back(static_cast<std::uint32_t>(i));
    }
  return s;
}

TEST(TimeFilter, DropsAReturnThePreviousPingsDoNotSupport) {
  Stream s = plane_stream(20, 40);
  const std::size_t spike = 10 * 40 + 20;  // ping 10, beam 20: 3 m above the seabed
  s.cloud.points[spike].z() += 3.0;
  const std::size_t first = 5;  // ping 0 has no predecessors: supported by the next pings
  const std::vector<bool> keep = time_filter_mask(s.cloud, s.ping, TimeFilterConfig{});
  EXPECT_FALSE(keep[spike]);
  EXPECT_TRUE(keep[first]);
  EXPECT_EQ(std::count(keep.begin(), keep.end(), false), 1);
  // Support from pings further back than the window does not count.
  TimeFilterConfig narrow;
  narrow.radius = 0.3;  // pings are 0.5 m apart: no previous ping within reach
  const std::vector<bool> none = time_filter_mask(s.cloud, s.ping, narrow);
  EXPECT_EQ(std::count(none.begin(), none.end(), true), 0);
}

TEST(StatisticalOutlier, RemovesIsolatedPointsAtAnyBeamSpacing) {
  Stream s = plane_stream(30, 60);
  // Outer beams four times as sparse: spread y beyond 10 m.
  for (auto& p : s.cloud.points)
    if (p.y() > 10) p.y() = 10 + 4 * (p.y() - 10);
  const std::vector<std::size_t> spikes = {5 * 60 + 10, 20 * 60 + 55};  // dense and sparse part
  for (std::size_t i : spikes) s.cloud.points[i].z() += 4.0;
  const std::vector<bool> keep = statistical_outlier_mask(s.cloud, StatisticalOutlierConfig{}, 2);
  for (std::size_t i : spikes) EXPECT_FALSE(keep[i]) << i;
  EXPECT_EQ(std::count(keep.begin(), keep.end(), false), 2);
  EXPECT_EQ(keep, statistical_outlier_mask(s.cloud, StatisticalOutlierConfig{}, 1));
}

TEST(Subsampling, VoxelKeepsOnePointPerOccupiedVoxel) {
  const Stream s = plane_stream(20, 40);
  VoxelSubsampleConfig v;
  v.size = 1.0;
  const std::vector<bool> keep = voxel_subsample_mask(s.cloud, v);
  std::set<std::tuple<long, long, long>> occupied, kept;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    const auto& p = s.cloud.points[i];
    const auto key = std::make_tuple(std::lround(std::floor(p.x())), std::lround(std::floor(p.y())),
                                     std::lround(std::floor(p.z())));
    occupied.insert(key);
    if (keep[i]) {
      EXPECT_TRUE(kept.insert(key).second) << "two points kept in one voxel";
    }
  }
  EXPECT_EQ(kept.size(), occupied.size());
}

TEST(Subsampling, UniformKeepsEveryStepthPoint) {
  const Stream s = plane_stream(10, 10);
  UniformSubsampleConfig u;
  u.step = 3;
  const std::vector<bool> keep = uniform_subsample_mask(s.cloud, u);
  EXPECT_EQ(std::count(keep.begin(), keep.end(), true), 34);  // ceil(100 / 3)
  EXPECT_TRUE(keep[0] && keep[3] && !keep[1]);
}

TEST(BeamGates, RangeAngleDepthAndSonarFlags) {
  Beam b;
  b.across = 10, b.depth = 10, b.along = 0;  // 45 deg, range 14.1 m
  BeamGateConfig g;
  EXPECT_TRUE(beam_passes_gates(b, g));
  b.flag = 1;
  EXPECT_FALSE(beam_passes_gates(b, g));
  g.sonar_flags = false;
  EXPECT_TRUE(beam_passes_gates(b, g));
  g.max_beam_angle = 40;
  EXPECT_FALSE(beam_passes_gates(b, g));
  g.max_beam_angle = 50, g.max_range = 14;
  EXPECT_FALSE(beam_passes_gates(b, g));
  g.max_range = 15, g.min_depth = 11;
  EXPECT_FALSE(beam_passes_gates(b, g));
  g.min_depth = 5, g.max_depth = 9;
  EXPECT_FALSE(beam_passes_gates(b, g));
  g.max_depth = 12;
  EXPECT_TRUE(beam_passes_gates(b, g));
  Beam empty;  // no detection: zeroed by the readers
  empty.flag = 2;
  EXPECT_FALSE(beam_passes_gates(empty, BeamGateConfig{.sonar_flags = false}));
}

TEST(FilterChain, RemovesTheSamePointsFromTheTruthCopyAndReportsEachStage) {
  Stream s = plane_stream(30, 40);
  for (std::size_t i = 7; i < s.cloud.size(); i += 97) s.cloud.points[i].z() += 5.0;
  Submap m, t;
  m.cloud = s.cloud, m.ping_of_point = s.ping;
  t = m;
  for (auto& p : t.cloud.points) p.x() += 0.3;  // "another navigation"
  FiltersConfig cfg;
  cfg.order = {"gates", "spike", "sor", "time", "mls", "voxel"};
  cfg.voxel.size = 0.3;
  const FilterReport r = filter_submap(m, &t, cfg, 17, 2);
  ASSERT_EQ(r.stages.size(), cfg.order.size());
  for (std::size_t k = 0; k < r.stages.size(); ++k) EXPECT_EQ(r.stages[k].stage, cfg.order[k]);
  EXPECT_EQ(r.removed("gates"), 17u);
  EXPECT_EQ(r.removed("spike") + r.removed("sor") + r.removed("time"), 13u);  // the 13 spikes
  EXPECT_GT(r.stages[4].moved, 0u);
  EXPECT_GT(r.removed("voxel"), 0u);
  EXPECT_EQ(r.total_removed() - 17, s.cloud.size() - m.cloud.size());
  ASSERT_EQ(m.cloud.size(), t.cloud.size());
  EXPECT_EQ(m.ping_of_point, t.ping_of_point);
  for (std::size_t i = 0; i < m.cloud.size(); ++i)
    EXPECT_NEAR(t.cloud.points[i].x() - m.cloud.points[i].x(), 0.3, 1e-6);
}

void expect_config_error(const std::string& set, const std::string& key) {
  try {
    load_pipeline_config("", {set});
    ADD_FAILURE() << set << " accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

TEST(FiltersConfig, BadValuesNameTheKey) {
  expect_config_error("filters.order=[gates, spike, median]", "filters.order");
  expect_config_error("filters.order=[spike, gates]", "filters.order");
  expect_config_error("filters.order=[sor, sor]", "filters.order");
  expect_config_error("filters.order=sor", "filters.order");
  expect_config_error("filters.sor.k=0", "filters.sor.k");
  expect_config_error("filters.sor.n_sigma=-1", "filters.sor.n_sigma");
  expect_config_error("filters.sor.kk=3", "filters.sor.kk");
  expect_config_error("filters.time.radius=0", "filters.time.radius");
  expect_config_error("filters.time.pings=0", "filters.time.pings");
  expect_config_error("filters.mls.order=3", "filters.mls.order");
  expect_config_error("filters.voxel.size=0", "filters.voxel.size");
  expect_config_error("filters.uniform.step=0", "filters.uniform.step");
  expect_config_error("filters.gates.max_beam_angle=95", "filters.gates.max_beam_angle");
  expect_config_error("filters.gates.max_range=-1", "filters.gates.max_range");
}

TEST(FiltersConfig, ReadsTheOrderAndRoundTrips) {
  const PipelineConfig c = load_pipeline_config(
      "", {"filters.order=[gates, spike, sor, time, mls]", "filters.sor.k=12"});
  EXPECT_EQ(c.filters.order, (std::vector<std::string>{"gates", "spike", "sor", "time", "mls"}));
  EXPECT_EQ(c.filters.sor.k, 12);
  const PipelineConfig d = load_pipeline_config("", {});
  EXPECT_EQ(d.filters.order, (std::vector<std::string>{"gates", "spike"}));
  const std::string yaml = pipeline_config_yaml(c);
  EXPECT_NE(yaml.find("order: [gates, spike, sor, time, mls]"), std::string::npos) << yaml;
}

TEST(NoisySimulation, MoreSpikesPlusClutterSameTrajectory) {
  SimulationConfig sc;
  const SimulatedSurvey a = simulate(sc);
  sc.noise = "noisy";
  const SimulatedSurvey b = simulate(sc);
  auto count = [](const SimulatedSurvey& s, char label) {
    std::size_t n = 0, all = 0;
    for (const auto& p : s.spike_truth)
      for (char l : p) n += l == label, ++all;
    return static_cast<double>(n) / all;
  };
  EXPECT_NEAR(count(a, 1), 0.003, 0.001);
  EXPECT_EQ(count(a, 2), 0.0);
  EXPECT_NEAR(count(b, 1), 0.03, 0.005);
  EXPECT_NEAR(count(b, 2), 0.02, 0.005);
  EXPECT_EQ(a.survey.nav.back().x, b.survey.nav.back().x);
  ASSERT_EQ(a.survey.pings.size(), b.survey.pings.size());
  sc.noise = "loud";
  EXPECT_THROW(simulate(sc), InputError);
}

}  // namespace
}  // namespace slam
