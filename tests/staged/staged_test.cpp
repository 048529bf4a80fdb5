// The staged pipeline (libslam/staged/): shard splitting, the submap store and shard files
// (round trip, damaged files named with file and byte offset, nothing written), and plan /
// register-pairs / solve reproducing run_pipeline exactly for any shard and thread count.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config/config_yaml.hpp"
#include "core/error.hpp"
#include "io/survey_csv.hpp"
#include "staged/registration_request.hpp"
#include "staged/shard_file.hpp"
#include "staged/stages.hpp"
#include "staged/submap_store.hpp"
#include "support/scenes.hpp"
#include "support/test_util.hpp"

namespace {

namespace fs = std::filesystem;
using slam_test::TempDir;

TEST(ShardSplit, ParsesAndRefuses) {
  EXPECT_EQ(slam::parse_shard("0/1"), std::make_pair(0, 1));
  EXPECT_EQ(slam::parse_shard("3/4"), std::make_pair(3, 4));
  for (const char* bad : {"4/4", "1", "a/2", "-1/3", "1/0", "1/2/3", "", "/", "1/"}) {
    try {
      slam::parse_shard(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const slam::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("expected i/N"), std::string::npos) << e.what();
    }
  }
}

TEST(ShardSplit, EveryRequestFallsToExactlyOneShard) {
  for (int n = 1; n <= 7; ++n)
    for (std::size_t k = 0; k < 50; ++k) {
      int owners = 0;
      for (int i = 0; i < n; ++i) owners += slam::in_shard(k, i, n);
      EXPECT_EQ(owners, 1) << k << " of " << n;
    }
}

slam::Submap synthetic_submap(int id, bool covariances) {
  slam::Submap m;
  m.span = {id, std::size_t(10 * id), std::size_t(10 * id + 9), std::size_t(10 * id + 5), 12.5};
  m.anchor_time = 100.0 + id / 3.0;
  m.T_world_submap.translate(Eigen::Vector3d(1.0 / 3, -2e-17, 40.1));
  m.T_world_submap.rotate(Eigen::AngleAxisd(0.3 + id, Eigen::Vector3d(0.1, 0.2, 1).normalized()));
  for (int i = 0; i < 20; ++i) {
    m.cloud.points.emplace_back(i / 7.0, -i * 0.1, std::sqrt(2.0) * i);
    m.ping_of_point.push_back(static_cast<std::uint32_t>(10 * id + i % 10));
    if (covariances) m.cloud.sensor_covariances.push_back(Eigen::Matrix3d::Identity() * (1e-3 * i));
  }
  return m;
}

slam::SubmapSet synthetic_set() {
  slam::SubmapSet set;
  for (int i = 0; i < 3; ++i) {
    set.submaps.push_back(synthetic_submap(i, i != 1));
    set.truth_submaps.push_back(synthetic_submap(i + 7, false));
  }
  return set;
}

void expect_same(const slam::Submap& a, const slam::Submap& b) {
  EXPECT_EQ(a.span.id, b.span.id);
  EXPECT_EQ(a.span.anchor_ping, b.span.anchor_ping);
  EXPECT_EQ(a.anchor_time, b.anchor_time);
  EXPECT_EQ(a.T_world_submap.matrix(), b.T_world_submap.matrix());
  EXPECT_EQ(a.cloud.points, b.cloud.points);
  EXPECT_EQ(a.cloud.sensor_covariances, b.cloud.sensor_covariances);
  EXPECT_EQ(a.ping_of_point, b.ping_of_point);
}

TEST(SubmapStore, RoundTripsBitForBitAndReadsASubset) {
  TempDir tmp;
  const slam::SubmapSet set = synthetic_set();
  slam::write_submap_store(tmp.path(), set);
  const slam::SubmapSet back = slam::read_submap_store(tmp.path(), 3, true);
  for (int i = 0; i < 3; ++i) {
    expect_same(set.submaps[i], back.submaps[i]);
    expect_same(set.truth_submaps[i], back.truth_submaps[i]);
  }
  const slam::SubmapSet some = slam::read_submap_store(tmp.path(), 3, true, {2});
  EXPECT_TRUE(some.submaps[0].cloud.empty());
  expect_same(set.submaps[2], some.submaps[2]);
}

// Runs `f`, expects an InputError whose message contains every one of `parts`.
template <typename F>
void expect_input_error(F f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no error";
  } catch (const slam::InputError& e) {
    for (const std::string& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " / " << p;
  }
}

TEST(SubmapStore, DamagedTruncatedOrForeignFilesNameFileAndOffset) {
  TempDir tmp;
  slam::write_submap_store(tmp.path(), synthetic_set());
  const fs::path f = slam::submap_file(tmp.path(), 1);
  const std::string good = slam_test::read_file(f);
  std::string flipped = good;
  flipped[200] ^= 0x10;
  slam_test::write_file(f, flipped);
  expect_input_error([&] { slam::read_submap_store(tmp.path(), 3, true); },
                     {f.string(), "byte " + std::to_string(good.size() - 8), "damaged"});
  slam_test::write_file(f, good.substr(0, good.size() / 2));
  expect_input_error([&] { slam::read_submap_store(tmp.path(), 3, true); },
                     {f.string(), "byte", "damaged or truncated"});
  slam_test::write_file(f, "PLY binary and more than twenty bytes");
  expect_input_error([&] { slam::read_submap_store(tmp.path(), 3, true); },
                     {f.string(), "byte 0", "not a bathyslam submap store file"});
  slam_test::write_file(f, good);
  expect_input_error([&] { slam::read_submap_store(tmp.path(), 3, false); },
                     {slam::submap_file(tmp.path(), 0).string(), "byte ",
                      "has a truth copy but the plan has none"});
}

TEST(ShardFile, RoundTripsAndRefusesDamage) {
  TempDir tmp;
  slam::ShardFile s;
  s.plan_id = 0x1234abcd5678ef01ull;
  s.round = 2, s.shard = 1, s.shards = 2, s.requests = 4;
  for (std::uint64_t k : {1u, 3u}) {
    slam::ShardResult r;
    r.index = k;
    r.request.pair = {0, 2, 0.25, 17, false, 0};
    r.request.T_target_source_init.translate(Eigen::Vector3d(0.1, 1.0 / 3, -0.2));
    r.request.source_overlap = 0.3;
    r.report.pair = r.request.pair;
    r.report.registration.T_target_source = r.request.T_target_source_init;
    r.report.registration.covariance *= 1e-4 / 3;
    r.report.registration.degenerate_directions.push_back(slam::Vector6d::UnitX());
    r.report.verdict = "inlier ratio 0.1 < 0.2";
    r.report.outcome = slam::Verdict::kFewInliers;
    r.report.truth_nees = 1.0 / 7;
    s.results.push_back(r);
  }
  const fs::path f = tmp / "shard.bin";
  slam::write_shard_file(f, s);
  const slam::ShardFile back = slam::read_shard_file(f);
  ASSERT_EQ(back.results.size(), 2u);
  EXPECT_EQ(back.plan_id, s.plan_id);
  EXPECT_EQ(back.results[1].index, 3u);
  EXPECT_EQ(slam::request_key(back.results[1].request), slam::request_key(s.results[1].request));
  EXPECT_EQ(back.results[1].report.registration.covariance,
            s.results[1].report.registration.covariance);
  EXPECT_EQ(back.results[1].report.verdict, s.results[1].report.verdict);
  EXPECT_EQ(back.results[1].report.outcome, slam::Verdict::kFewInliers);
  EXPECT_EQ(back.results[1].report.truth_nees, 1.0 / 7);
  std::string bytes = slam_test::read_file(f);
  bytes[bytes.size() / 2] ^= 1;
  slam_test::write_file(f, bytes);
  expect_input_error([&] { slam::read_shard_file(f); }, {f.string(), "byte", "damaged"});
}

// A small survey with large submaps (9 on pockmarks seed 101, hence few rounds).
struct Fixture {
  const slam::Survey& survey = slam_test::cached_survey("pockmarks", 101).survey;
  slam::PipelineConfig config = slam::load_pipeline_config(
      "", {"submaps.max_length=600", "submaps.max_pings=2000", "uncertainty.enabled=false"});
};

// plan, then rounds of register-pairs over `shards` and solve until it finishes.
slam::PipelineResult staged(const Fixture& fx, const fs::path& work, int shards, int threads,
                            int* rounds) {
  slam::plan_stage("simulated", fx.survey, fx.config, "", work, nullptr);
  for (*rounds = 1;; ++*rounds) {
    for (int i = 0; i < shards; ++i) slam::register_shard_stage(work, i, shards, threads, nullptr);
    slam::SolveOutcome o =
        slam::solve_stage(work, fx.survey, slam::read_work_config(work).config, nullptr);
    if (o.finished) return std::move(o.result);
  }
}

// run registers in one process with 2 threads; the staged run over 3 shards with 1 thread each
// (the cluster ctest cases use 4 shards, 2 threads).
TEST(Staged, EqualsRunForAnotherShardAndThreadCount) {
  const Fixture fx;
  const slam::PipelineResult run = slam::run_pipeline(fx.survey, fx.config, nullptr);
  TempDir tmp;
  int rounds = 0;
  const slam::PipelineResult three = staged(fx, tmp / "three", 3, 1, &rounds);
  EXPECT_GT(rounds, 1);  // the incremental schedule needs several rounds
  for (const slam::PipelineResult* s : {&three}) {
    ASSERT_EQ(s->nav_corrected.size(), run.nav_corrected.size());
    for (std::size_t i = 0; i < run.nav_corrected.size(); ++i) {
      EXPECT_EQ(s->nav_corrected[i].x, run.nav_corrected[i].x) << i;
      EXPECT_EQ(s->nav_corrected[i].y, run.nav_corrected[i].y) << i;
    }
    ASSERT_EQ(s->pairs.size(), run.pairs.size());
    for (std::size_t k = 0; k < run.pairs.size(); ++k)
      EXPECT_EQ(s->pairs[k].verdict, run.pairs[k].verdict) << k;
    EXPECT_EQ(s->metrics_optimized.nav_ate.ate_rms, run.metrics_optimized.nav_ate.ate_rms);
  }
  EXPECT_LT(run.metrics_optimized.nav_ate.ate_rms, 0.5 * run.metrics_dr.nav_ate.ate_rms);
}

// The CLI's error paths: a clear message, a non-zero exit, nothing written.
class StagedCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new TempDir;
    slam::write_survey_dir(slam_test::cached_survey("pockmarks", 101).survey, *tmp_ / "survey");
    const auto r = slam_test::run_bathyslam(
        "plan --survey " + (*tmp_ / "survey").string() + " --work " + work().string() +
        " --set submaps.max_length=600 --set submaps.max_pings=2000 --quiet");
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() { delete tmp_; }
  static fs::path work() { return *tmp_ / "work"; }
  static std::size_t files_in(const fs::path& dir) {
    std::size_t n = 0;
    for (auto it = fs::recursive_directory_iterator(dir); it != fs::recursive_directory_iterator();
         ++it)
      ++n;
    return n;
  }
  static TempDir* tmp_;
};
TempDir* StagedCli::tmp_ = nullptr;

TEST_F(StagedCli, BadShardSpecMissingWorkDirAndDamagedStoreWriteNothing) {
  const std::size_t before = files_in(work());
  auto r = slam_test::run_bathyslam("register-pairs --work " + work().string() + " --shard 2/2");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("--shard '2/2': expected i/N"), std::string::npos) << r.output;
  r = slam_test::run_bathyslam("register-pairs --work " + (*tmp_ / "nowhere").string() +
                               " --shard 0/2");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("no such work directory"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(*tmp_ / "nowhere"));
  // Damage every submap file: whichever a shard reads first is named with its byte offset.
  std::vector<std::string> originals;
  for (int i = 0; fs::exists(slam::submap_file(work(), i)); ++i) {
    originals.push_back(slam_test::read_file(slam::submap_file(work(), i)));
    std::string bad = originals.back();
    bad[100] ^= 0x40;
    slam_test::write_file(slam::submap_file(work(), i), bad);
  }
  r = slam_test::run_bathyslam("register-pairs --work " + work().string() + " --shard 0/1");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("submap_"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(": byte "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("damaged"), std::string::npos) << r.output;
  for (std::size_t i = 0; i < originals.size(); ++i)
    slam_test::write_file(slam::submap_file(work(), static_cast<int>(i)), originals[i]);
  EXPECT_EQ(files_in(work()), before);  // no shard file, no temporary left
}

TEST_F(StagedCli, SolveRefusesMissingForeignOrDamagedShardsAndReRunsAreByteIdentical) {
  const fs::path out = *tmp_ / "out";
  auto r = slam_test::run_bathyslam("register-pairs --work " + work().string() + " --shard 0/2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path shard0 = slam::shard_file(work(), 0, 0, 2);
  const std::string first = slam_test::read_file(shard0);
  r = slam_test::run_bathyslam("register-pairs --work " + work().string() + " --shard 0/2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(slam_test::read_file(shard0), first);  // a shard run again: the same bytes
  r = slam_test::run_bathyslam("solve --work " + work().string() + " --out " + out.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("shard 1/2 of round 0 has not been registered"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
  // A shard of another plan: the same file with another plan id (and a valid checksum).
  slam::ShardFile foreign = slam::read_shard_file(shard0);
  foreign.plan_id ^= 1;
  const fs::path shard1 = slam::shard_file(work(), 0, 1, 2);
  slam::ShardFile other = foreign;
  other.shard = 1;
  other.results.clear();
  for (std::size_t k = 1; k < other.requests; k += 2) {
    slam::ShardResult x;
    x.index = k;
    other.results.push_back(x);
  }
  slam::write_shard_file(shard1, other);
  r = slam_test::run_bathyslam("solve --work " + work().string() + " --out " + out.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("from another plan"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  fs::remove(shard1);
  std::string bad = first;
  bad[bad.size() / 2] ^= 4;
  slam_test::write_file(shard0, bad);
  slam_test::run_bathyslam("register-pairs --work " + work().string() + " --shard 1/2");
  r = slam_test::run_bathyslam("solve --work " + work().string() + " --out " + out.string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(shard0.string() + ": byte "), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(slam::manifest_file(work(), 1)));
  slam_test::write_file(shard0, first);
  r = slam_test::run_bathyslam("solve --work " + work().string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("round 1: "), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(slam::manifest_file(work(), 1)));
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(StagedCli, PlanRefusesANonEmptyWorkDirectory) {
  const auto r = slam_test::run_bathyslam("plan --survey " + (*tmp_ / "survey").string() +
                                          " --work " + work().string());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("exists and is not empty"), std::string::npos) << r.output;
}

}  // namespace
