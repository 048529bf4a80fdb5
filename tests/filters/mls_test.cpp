// MLS smoothing against the true seabed: it moves seabed soundings by less than their
// noise, brings them closer to the truth, and keeps the pipeline's crest.
#include <gtest/gtest.h>

#include "filters/mls_smoothing.hpp"
#include "filters/spike_filter.hpp"
#include "labelled_cloud.hpp"

namespace slam {
namespace {

struct HeightStats {
  double sum = 0, sum2 = 0;
  std::size_t n = 0;
  void add(double e) { sum += e, sum2 += e * e, ++n; }
  double mean() const { return n ? sum / n : 0; }
  double rms() const { return n ? std::sqrt(sum2 / n) : 0; }
};

struct MlsOutcome {
  HeightStats before, after, crest_before, crest_after;
  double mean_shift = 0;
};

// Seabed soundings only (outliers are the other filters' job), every submap of the scene.
MlsOutcome run_mls(const std::string& scene_name, const MlsConfig& cfg) {
  SimulationConfig sc;
  sc.scene = scene_name;
  const SimulatedSurvey sim = simulate(sc);
  MlsOutcome o;
  double shift = 0;
  std::size_t n = 0;
  for (test::LabelledCloud& c : test::labelled_submaps(sim)) {
    std::vector<bool> seabed(c.label.size());
    for (std::size_t i = 0; i < seabed.size(); ++i) seabed[i] = c.label[i] == 0;
    apply_mask(seabed, c.cloud);
    const std::vector<Eigen::Vector3d> raw = c.cloud.points;
    mls_smooth(c.cloud, cfg, 2);
    for (std::size_t i = 0; i < raw.size(); ++i) {
      const Eigen::Vector3d w0 = c.T_world_submap * raw[i],
                            w1 = c.T_world_submap * c.cloud.points[i];
      const double e0 = w0.z() - sim.terrain.height(w0.x(), w0.y());
      const double e1 = w1.z() - sim.terrain.height(w1.x(), w1.y());
      o.before.add(e0), o.after.add(e1);
      shift += (w1 - w0).norm(), ++n;
      bool crest = false;  // over the pipeline's top half: within 0.6 radius of its axis
      for (const Pipeline& p : sim.terrain.pipelines) {
        const Eigen::Vector2d a(p.x0, p.y0), b(p.x1, p.y1), q(w0.x(), w0.y());
        const double s = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        crest |= (a + s * (b - a) - q).norm() < 0.6 * p.radius;
      }
      if (crest) o.crest_before.add(e0), o.crest_after.add(e1);
    }
  }
  o.mean_shift = shift / n;
  return o;
}

TEST(Mls, MovesSeabedLessThanItsNoiseAndTowardsTheTruth) {
  const MlsOutcome o = run_mls("pockmarks", MlsConfig{});
  std::printf("pockmarks: height error RMS %.4f -> %.4f m, mean shift %.4f m\n", o.before.rms(),
              o.after.rms(), o.mean_shift);
  EXPECT_LT(o.mean_shift, o.before.rms());
  EXPECT_LT(o.after.rms(), o.before.rms());
  EXPECT_LT(std::abs(o.after.mean() - o.before.mean()), 0.01);  // no bias
}

TEST(Mls, DoesNotFlattenThePipeline) {
  const MlsOutcome o = run_mls("pipeline", MlsConfig{});
  std::printf(
      "pipeline: height error RMS %.4f -> %.4f m; crest (%zu soundings): mean %.4f -> %.4f m, "
      "RMS %.4f -> %.4f m; mean shift %.4f m\n",
      o.before.rms(), o.after.rms(), o.crest_before.n, o.crest_before.mean(), o.crest_after.mean(),
      o.crest_before.rms(), o.crest_after.rms(), o.mean_shift);
  ASSERT_GT(o.crest_before.n, 200u);
  EXPECT_LT(o.mean_shift, o.before.rms());
  EXPECT_LT(o.after.rms(), o.before.rms());
  // A flattened crest would sit low by a good part of the pipe's 0.5 m height.
  EXPECT_GT(o.crest_after.mean(), o.crest_before.mean() - 0.05);
  EXPECT_LT(o.crest_after.rms(), o.crest_before.rms() + 0.03);
}

TEST(Mls, PlaneOrderProjectsANoisyPlaneOntoItself) {
  PointCloud c;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> N(0, 0.03);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) c.points.emplace_back(0.25 * i, 0.25 * j, 0.1 * 0.25 * i + N(rng));
  MlsConfig cfg;
  cfg.order = 1;
  const MlsResult r = mls_smooth(c, cfg, 1);
  EXPECT_EQ(r.moved + r.kept, c.size());
  EXPECT_GT(r.moved, c.size() * 9 / 10);
  double ss = 0;
  for (const auto& p : c.points) ss += std::pow(p.z() - 0.1 * p.x(), 2);
  EXPECT_LT(std::sqrt(ss / c.size()), 0.015);  // noise 0.03 m reduced by more than half
}

TEST(Mls, SameAnswerForAnyThreadCount) {
  SimulationConfig sc;
  const SimulatedSurvey sim = simulate(sc);
  test::LabelledCloud c = test::labelled_submaps(sim).front();
  PointCloud a = c.cloud, b = c.cloud;
  mls_smooth(a, MlsConfig{}, 1);
  mls_smooth(b, MlsConfig{}, 2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]);
}

}  // namespace
}  // namespace slam
