// Coarse alignment on simulated submap pairs with known truth: a large offset (tens of
// metres, 10-15 deg) of the prediction is recovered to within the fine registration's
// basin, featureless seabed is reported as a failure, and bad input never crashes.
#include "coarse/coarse_alignment.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <random>

#include "coarse/landmarks.hpp"
#include "config/config_yaml.hpp"
#include "overlap/footprint.hpp"
#include "pipeline/submap_builder.hpp"
#include "sim/simulator.hpp"

namespace slam {
namespace {

struct PairCase {
  const PointCloud* target;
  const PointCloud* source;
  Eigen::Isometry3d T_true;  // T_target_source from the true navigation
  int a, b;
  double overlap;
};

// Submaps of a small simulated survey (DR clouds, as the pipeline sees them) and the
// true relative poses of the pairs whose true footprints overlap by >= 30 %.
struct SceneData {
  SimulatedSurvey sim;
  SubmapSet set;
  std::vector<PairCase> pairs;
};

const SceneData& scene(const std::string& name) {
  static std::map<std::string, SceneData> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  SceneData& d = cache[name];
  SimulationConfig sc;
  sc.scene = name;
  sc.seed = 2;
  d.sim = simulate(sc);
  const PipelineConfig cfg =
      load_pipeline_config(std::string(BATHYSLAM_SOURCE_DIR) + "/configs/" + name + ".yaml");
  d.set = build_submaps(d.sim.survey, cfg);
  std::vector<Footprint> fp;
  for (const Submap& t : d.set.truth_submaps)
    fp.push_back(make_footprint(world_points(t, t.T_world_submap), cfg.overlap));
  for (const SubmapPair& p : find_overlapping_pairs(fp, cfg.overlap)) {
    if (p.overlap < 0.3) continue;
    const Eigen::Isometry3d T = d.set.truth_submaps[p.target].T_world_submap.inverse() *
                                d.set.truth_submaps[p.source].T_world_submap;
    d.pairs.push_back({&d.set.submaps[p.target].cloud, &d.set.submaps[p.source].cloud, T, p.target,
                       p.source, p.overlap});
  }
  return d;
}

// The prediction: truth moved by `shift` [m] and turned by `yaw` [deg] about the source's
// centroid (in the target frame), so the window must cover |shift| and |yaw|.
Eigen::Isometry3d perturbed(const PairCase& c, const Eigen::Vector2d& shift, double yaw) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : c.source->points) centroid += c.T_true * p;
  centroid /= static_cast<double>(c.source->size());
  centroid.z() = 0;
  Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
  D.linear() = Eigen::AngleAxisd(deg2rad(yaw), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  D.translation() = centroid - D.linear() * centroid + Eigen::Vector3d(shift.x(), shift.y(), 0.7);
  return D * c.T_true;
}

std::pair<double, double> error(const Eigen::Isometry3d& T_true, const Eigen::Isometry3d& T) {
  const Eigen::Isometry3d E = T_true.inverse() * T;
  return {E.translation().head<2>().norm(), rad2deg(Eigen::AngleAxisd(E.linear()).angle())};
}

CoarseConfig config(const std::string& method) {
  CoarseConfig c;
  EXPECT_TRUE(parse_enum(method, &c.method)) << method;
  c.search_radius = 45;
  c.yaw_range = 20;
  return c;
}

struct Case {
  const char* scene;
  const char* method;
  int min_successes;  // pairs (of the first 6) that must be recovered
  double max_error;   // [m] horizontal; the pipeline scene's along-line direction is only
                      // held by the broad hill (sigma 45 m), so it is looser there
};
void PrintTo(const Case& c, std::ostream* os) { *os << c.scene << "/" << c.method; }

class CoarseRecovery : public ::testing::TestWithParam<Case> {};

// Every success must be right (< 2.5 m, < 1.5 deg: inside the fine registration's basin);
// enough pairs must succeed. Offsets 20-40 m, 5-15 deg.
TEST_P(CoarseRecovery, LargeOffsetWithinBasinOrReportedFailure) {
  const SceneData& d = scene(GetParam().scene);
  ASSERT_GE(d.pairs.size(), 3u);
  const CoarseConfig cfg = config(GetParam().method);
  const Eigen::Vector2d shifts[] = {{30, -12}, {-20, 25}, {8, 38}, {-35, -5}, {22, 22}, {-10, -30}};
  const double yaws[] = {12, -8, 5, -15, 10, -6};
  int ok = 0, tried = 0;
  for (std::size_t k = 0; k < d.pairs.size() && tried < 6; ++k, ++tried) {
    const PairCase& c = d.pairs[k];
    const Eigen::Isometry3d T_init = perturbed(c, shifts[tried], yaws[tried]);
    const CoarseResult r = coarse_align(*c.target, *c.source, T_init, cfg);
    const auto [et, er] = error(c.T_true, r.T_target_source);
    std::cout << GetParam().scene << " " << enum_name(r.method) << " pair " << c.a << "-" << c.b
              << " overlap " << c.overlap << ": " << (r.success ? "ok" : r.failure) << ", error "
              << et << " m " << er << " deg, score " << r.score << " ambiguity " << r.ambiguity
              << ", " << r.time_s << " s\n";
    if (!r.success) {
      EXPECT_TRUE(r.T_target_source.isApprox(T_init)) << "a failure returns the prediction";
      continue;
    }
    // Inside the fine registration's basin (2 m correspondence gate, 3 deg jump limit).
    EXPECT_LT(et, GetParam().max_error) << "pair " << c.a << "-" << c.b;
    EXPECT_LT(er, 1.5) << "pair " << c.a << "-" << c.b;
    EXPECT_LT(std::abs((c.T_true.inverse() * r.T_target_source).translation().z()), 0.3);
    ok += et < GetParam().max_error && er < 1.5;
  }
  EXPECT_GE(ok, GetParam().min_successes);
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, CoarseRecovery,
    // pockmarks 3 (was 4): the stricter distinctness (refined hypotheses, plateau) calls
    // two 30-40 m / 8-15 deg cases ambiguous; on real large-drift pairs it removed every
    // wrong answer but one (large_drift_pairs_test.cpp).
    ::testing::Values(Case{"pockmarks", "heightfield", 3, 2.5},
                      Case{"pockmarks", "landmark", 0, 2.5}, Case{"pockmarks", "auto", 3, 2.5},
                      Case{"pipeline", "heightfield", 3, 4.0}, Case{"pipeline", "auto", 3, 4.0}),
    [](const auto& info) { return std::string(info.param.scene) + "_" + info.param.method; });

// A swath over a plane with 5 cm noise: nothing to align on.
PointCloud flat_swath(double x0, double y0, double yaw, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, 0.05);
  PointCloud c;
  for (double u = -120; u <= 120; u += 0.7)
    for (double v = -40; v <= 40; v += 0.7) {
      const double x = x0 + std::cos(yaw) * u - std::sin(yaw) * v,
                   y = y0 + std::sin(yaw) * u + std::cos(yaw) * v;
      c.points.emplace_back(x, y, -40 + 0.01 * x + noise(rng));
    }
  return c;
}

TEST(CoarseFailure, FeaturelessSeabedIsAFailureNotAnAnswer) {
  const PointCloud target = flat_swath(0, 0, 0, 1), source = flat_swath(0, 30, 0.3, 2);
  const Eigen::Isometry3d T_init = make_pose(25, -10, 0, 0, 0, 0.2);
  for (const char* m : {"heightfield", "landmark", "auto"}) {
    const CoarseResult r = coarse_align(target, source, T_init, config(m));
    EXPECT_FALSE(r.success) << m;
    EXPECT_FALSE(r.failure.empty()) << m;
    EXPECT_TRUE(r.T_target_source.isApprox(T_init)) << m;
  }
}

TEST(CoarseFailure, BadInputGivesAFailedResult) {
  const SceneData& d = scene("pockmarks");
  const PointCloud& good = *d.pairs[0].target;
  PointCloud empty, nan = good;
  const double q = std::numeric_limits<double>::quiet_NaN();
  for (auto& p : nan.points) p = Eigen::Vector3d(q, q, q);
  PointCloud huge = good;
  huge.points[0] = Eigen::Vector3d(1e300, -1e300, 0);
  for (const char* m : {"heightfield", "landmark", "auto"}) {
    for (const PointCloud* t : std::vector<const PointCloud*>{&empty, &nan, &good})
      for (const PointCloud* s : std::vector<const PointCloud*>{&empty, &nan}) {
        const CoarseResult r = coarse_align(*t, *s, Eigen::Isometry3d::Identity(), config(m));
        EXPECT_FALSE(r.success) << m;
        EXPECT_FALSE(r.failure.empty()) << m;
      }
    const CoarseResult h = coarse_align(huge, good, Eigen::Isometry3d::Identity(), config(m));
    EXPECT_FALSE(h.success) << m << ": absurd extent";
    Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
    bad(0, 3) = q;
    EXPECT_FALSE(coarse_align(good, good, bad, config(m)).success) << m;
  }
  CoarseConfig c = config("heightfield");
  c.cell_size = 0;
  EXPECT_FALSE(coarse_align(good, good, Eigen::Isometry3d::Identity(), c).success);
  c = config("none");
  const CoarseResult r = coarse_align(good, good, Eigen::Isometry3d::Identity(), c);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.failure, "coarse alignment off");
  // Unknown names are refused where they are parsed (the configuration loader).
  CoarseMethod m = CoarseMethod::kNone;
  EXPECT_FALSE(parse_enum("nonsense", &m));
  EXPECT_TRUE(parse_enum("auto", &m));
  EXPECT_EQ(m, CoarseMethod::kAuto);
}

TEST(CoarseDeterminism, ThreadCountDoesNotChangeTheAnswer) {
  const SceneData& d = scene("pockmarks");
  const PairCase& c = d.pairs[0];
  CoarseConfig one = config("heightfield"), two = one;
  one.num_threads = 1;
  two.num_threads = 2;
  const Eigen::Isometry3d T_init = perturbed(c, {25, 10}, 9);
  const CoarseResult a = coarse_align(*c.target, *c.source, T_init, one);
  const CoarseResult b = coarse_align(*c.target, *c.source, T_init, two);
  EXPECT_EQ(a.success, b.success);
  EXPECT_TRUE(a.T_target_source.isApprox(b.T_target_source, 1e-12));
}

// Pockmarks are depressions, the pipeline and the hill protrude: the segmentation finds
// objects of the right sign where the truth has them.
TEST(Landmarks, PockmarksAreDepressions) {
  const SceneData& d = scene("pockmarks");
  const Submap& s = d.set.truth_submaps[d.pairs[0].a];
  const HeightGrid g = make_height_grid(world_points(s, s.T_world_submap), 1.0);
  const std::vector<Landmark> lm = segment_landmarks(g, 40, 0.4, 8);
  int whole = 0, near_truth = 0;
  for (const Landmark& l : lm) {
    if (l.truncated) continue;
    ++whole;
    EXPECT_EQ(l.sign, -1);
    for (const Pockmark& p : d.sim.terrain.pockmarks)
      if (std::hypot(p.x - l.centroid.x(), p.y - l.centroid.y()) < std::max(2.0, 0.3 * p.radius)) {
        ++near_truth;
        break;
      }
  }
  EXPECT_GE(whole, 3);
  EXPECT_GE(near_truth, whole * 6 / 10);
}

}  // namespace
}  // namespace slam

namespace slam {
namespace {

// A swath of an analytic seabed h(x, y) in its own frame: `yaw`, centre (x0, y0).
PointCloud swath(const std::function<double(double, double)>& h, double x0, double y0,
                 std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, 0.02);
  PointCloud c;
  for (double u = -100; u <= 100; u += 0.7)
    for (double v = -40; v <= 40; v += 0.7)
      c.points.emplace_back(u, v, h(x0 + u, y0 + v) + noise(rng));
  return c;
}

// Random bumps: seabed with a unique alignment.
double bumps(double x, double y) {
  static const std::vector<Eigen::Vector3d> centres = [] {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-200, 200), r(2, 6);
    std::vector<Eigen::Vector3d> c;
    for (int i = 0; i < 200; ++i) c.emplace_back(u(rng), u(rng), r(rng));
    return c;
  }();
  double z = -40;
  for (const auto& c : centres)
    z += 0.8 * std::exp(-((x - c.x()) * (x - c.x()) + (y - c.y()) * (y - c.y())) / (c.z() * c.z()));
  return z;
}

// A straight pipeline along x on a flat seabed: the along-line shift is unobservable.
double pipe_along_x(double, double y) { return -40 + 1.0 * std::exp(-y * y / 2.0); }

TEST(CoarseAmbiguity, UniqueSeabedIsAnswered) {
  // Control for the two tests below: same grid, same search, a correct answer.
  const PointCloud target = swath(bumps, 0, 0, 1), source = swath(bumps, 20, 10, 2);
  const Eigen::Isometry3d T_true = make_pose(20, 10, 0, 0, 0, 0);
  const CoarseResult r =
      coarse_align(target, source, make_pose(0, 0, 0, 0, 0, 0), config("heightfield"));
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_LT((T_true.inverse() * r.T_target_source).translation().head<2>().norm(), 1.0);
}

TEST(CoarseAmbiguity, StraightRidgeIsAmbiguousNotAnAnswer) {
  // Source 25 m further along the pipe, prediction at zero: every along-line shift fits
  // equally; the across-line one is sharp. No along-line answer may be claimed.
  const PointCloud target = swath(pipe_along_x, 0, 0, 1), source = swath(pipe_along_x, 25, 0, 2);
  const CoarseResult r =
      coarse_align(target, source, make_pose(0, 3, 0, 0, 0, 0), config("heightfield"));
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.failure.find("ambiguous"), std::string::npos) << r.failure;
  EXPECT_TRUE(r.T_target_source.isApprox(make_pose(0, 3, 0, 0, 0, 0)));
}

TEST(CoarseAmbiguity, AnswerAtTheWindowEdgeIsAFailure) {
  // The truth lies 50 m away, outside the 45 m window: the best in-window score sits at
  // the edge, still rising; it must not be reported as an answer.
  const PointCloud target = swath(bumps, 0, 0, 1), source = swath(bumps, 50, 0, 2);
  const CoarseResult r =
      coarse_align(target, source, make_pose(0, 0, 0, 0, 0, 0), config("heightfield"));
  if (r.success) ADD_FAILURE() << "answered " << r.shift << " m (window 45 m, truth 50 m)";
  CoarseConfig off = config("heightfield");
  off.reject_window_edge = false;
  const CoarseResult o = coarse_align(target, source, make_pose(0, 0, 0, 0, 0, 0), off);
  std::cout << "window edge: with the check " << (r.success ? "answered" : r.failure)
            << "; without: "
            << (o.success ? "answered, shift " + std::to_string(o.shift) + " m" : o.failure)
            << "\n";
}

}  // namespace
}  // namespace slam
