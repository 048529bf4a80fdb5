#include "staged/stages.hpp"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <set>
#include <unordered_map>

#include "config/config_yaml.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/output_dir.hpp"
#include "core/progress.hpp"
#include "pipeline/incremental_mapper.hpp"
#include "staged/shard_file.hpp"
#include "staged/submap_store.hpp"

namespace slam {
namespace fs = std::filesystem;
namespace {

std::string hex(std::uint64_t v) {
  char b[17];
  std::snprintf(b, sizeof b, "%016" PRIx64, v);
  return b;
}

// The registrations of the rounds so far, by request. The mapper asks for each registration
// as `run` would; one not among them is recorded (it belongs to the next round) and answered
// with a placeholder, and the mapper stops at the end of the batch.
class ShardResults : public RegistrationSource {
 public:
  void add(const RegistrationRequest& q, const PairReport& report) {
    done_.emplace(request_key(q), report);
  }
  PairReport register_pair(const SubmapSet&, PreparedSubmaps&, const SubmapPair& pair,
                           const Eigen::Isometry3d& T_init, double source_overlap,
                           bool fine_only) override {
    const RegistrationRequest q{pair, T_init, source_overlap, fine_only};
    const std::string key = request_key(q);
    const auto it = done_.find(key);
    if (it != done_.end()) return it->second;
    if (pending_keys_.insert(key).second) pending_.push_back(q);
    PairReport placeholder;
    placeholder.pair = pair;
    placeholder.T_target_source_init = T_init;
    placeholder.verdict = "not registered yet (next round)";
    return placeholder;
  }
  bool pending() const override { return !pending_.empty(); }
  const std::vector<RegistrationRequest>& requests() const { return pending_; }
  std::size_t size() const { return done_.size(); }

 private:
  std::unordered_map<std::string, PairReport> done_;
  std::set<std::string> pending_keys_;
  std::vector<RegistrationRequest> pending_;
};

Manifest checked_manifest(const fs::path& work, int round, const PlanRecord& plan) {
  const fs::path file = manifest_file(work, round);
  Manifest m = read_manifest(file);
  if (m.plan_id != plan.plan_id)
    throw InputError::in_file(file.string(), "belongs to plan " + hex(m.plan_id) +
                                                 ", the work directory's plan is " +
                                                 hex(plan.plan_id));
  if (m.round != round)
    throw InputError::in_file(file.string(), "says round " + std::to_string(m.round) +
                                                 ", its directory is round " +
                                                 std::to_string(round));
  for (std::size_t k = 0; k < m.requests.size(); ++k) {
    const SubmapPair& p = m.requests[k].pair;
    if (p.target < 0 || p.target >= p.source || p.source >= plan.submaps)
      throw InputError::in_file(file.string(), "request " + std::to_string(k) + " names pair " +
                                                   std::to_string(p.target) + "-" +
                                                   std::to_string(p.source) + " of " +
                                                   std::to_string(plan.submaps) + " submaps");
  }
  return m;
}

// Every shard file of `round`, checked against the plan and the manifest, into `results`.
void read_round(const fs::path& work, int round, const PlanRecord& plan, ShardResults& results) {
  const Manifest m = checked_manifest(work, round, plan);
  for (const fs::path& file : round_shard_files(work, round)) {
    const ShardFile s = read_shard_file(file);
    auto fail = [&](const std::string& why) { throw InputError::in_file(file.string(), why); };
    if (s.plan_id != plan.plan_id)
      fail("from another plan (" + hex(s.plan_id) + "; this work directory's is " +
           hex(plan.plan_id) + "): register the shard again");
    if (s.round != round) fail("holds round " + std::to_string(s.round));
    if (s.requests != m.requests.size())
      fail("registered for " + std::to_string(s.requests) + " requests, the manifest has " +
           std::to_string(m.requests.size()));
    std::size_t expected = 0;
    for (std::size_t k = 0; k < m.requests.size(); ++k) expected += in_shard(k, s.shard, s.shards);
    if (s.results.size() != expected)
      fail(std::to_string(s.results.size()) + " results, the shard's share is " +
           std::to_string(expected));
    for (const ShardResult& r : s.results) {
      if (request_key(r.request) != request_key(m.requests[r.index]))
        fail("request " + std::to_string(r.index) + " differs from the manifest's");
      results.add(r.request, r.report);
    }
  }
}

}  // namespace

PlanOutcome plan_stage(const std::string& survey_path, const Survey& survey,
                       const PipelineConfig& config, const std::string& config_comment,
                       const fs::path& work, const Log& log) {
  if (fs::exists(work) && (!fs::is_directory(work) || !fs::is_empty(work)))
    throw InputError::in_file(work.string(),
                              "exists and is not empty: plan writes a new work directory "
                              "(remove it or name another)");
  OutputDir out(work);  // all or nothing: staged, moved in at the end
  const fs::path dir = out.staging();
  SubmapSet set = build_submaps(survey, with_threads(config));
  PlanOutcome o;
  PlanRecord& p = o.plan;
  p.survey = fs::absolute(survey_path).string();
  p.submaps = static_cast<int>(set.submaps.size());
  p.truth = !set.truth_submaps.empty();
  p.spikes_removed = set.spikes_removed;
  p.filters = set.filters;
  std::uint64_t id = write_submap_store(dir, set);
  const std::string yaml = "# resolved configuration of this run (every key, defaults included)\n" +
                           config_comment + pipeline_config_yaml(config);
  {
    AtomicFile f(config_file(dir));
    f.stream() << yaml;
    f.commit();
  }
  id = fnv1a64(yaml.data(), yaml.size(), id);
  p.plan_id = fnv1a64(p.survey.data(), p.survey.size(), id);
  write_plan(dir, p);
  // Round 0: the pipeline replayed without results stops at its first batch, with the
  // configuration as solve will read it.
  const PipelineConfig as_read = read_work_config(dir).config;
  ShardResults none;
  PipelineResult unused;
  Manifest m{p.plan_id, 0, {}};
  if (!run_pipeline_on(survey, as_read, nullptr, std::move(set), none, unused))
    m.requests = none.requests();
  fs::create_directories(round_dir(dir, 0));
  write_manifest(manifest_file(dir, 0), m);
  o.requests = m.requests.size();
  out.commit();
  if (log)
    log("plan " + hex(p.plan_id) + ": " + std::to_string(p.submaps) +
        " submaps stored, round 0 asks for " + std::to_string(o.requests) + " registrations");
  return o;
}

ShardOutcome register_shard_stage(const fs::path& work, int shard, int shards, int threads,
                                  const Log& log) {
  const PlanRecord plan = read_plan(work);
  ShardOutcome o;
  o.round = latest_round(work);
  o.shard = shard;
  o.shards = shards;
  const Manifest m = checked_manifest(work, o.round, plan);
  PipelineConfig cfg = read_work_config(work).config;
  if (threads > 0) cfg.num_threads = threads;
  cfg = with_threads(cfg);
  PipelineConfig fine_only = cfg;  // the pose vote's restarts (IncrementalMapper::fine_only_)
  fine_only.coarse.method = CoarseMethod::kNone;
  std::vector<std::size_t> mine;
  std::vector<int> submaps;
  for (std::size_t k = 0; k < m.requests.size(); ++k) {
    if (!in_shard(k, shard, shards)) continue;
    mine.push_back(k);
    submaps.push_back(m.requests[k].pair.target);
    submaps.push_back(m.requests[k].pair.source);
  }
  std::sort(submaps.begin(), submaps.end());
  submaps.erase(std::unique(submaps.begin(), submaps.end()), submaps.end());
  ShardFile out{plan.plan_id, o.round, shard, shards, m.requests.size(), {}};
  if (!mine.empty()) {  // only the submaps this shard's pairs name are read
    const SubmapSet set = read_submap_store(work, plan.submaps, plan.truth, submaps);
    PreparedSubmaps prepared(set);
    Progress progress("register-pairs " + std::to_string(shard) + "/" + std::to_string(shards),
                      mine.size(), "pairs");
    for (std::size_t k : mine) {
      const RegistrationRequest& q = m.requests[k];
      PairReport rep = register_pair(set, prepared, q.pair, q.T_target_source_init,
                                     q.source_overlap, q.fine_only ? fine_only : cfg);
      rep.registration.time_s = 0;  // not kept: a shard run again writes the same bytes
      rep.coarse.time_s = 0;
      out.results.push_back({k, q, rep});
      progress.advance();
    }
  }
  o.file = shard_file(work, o.round, shard, shards);
  write_shard_file(o.file, out);
  o.registered = mine.size();
  o.round_requests = m.requests.size();
  if (log)
    log("round " + std::to_string(o.round) + ", shard " + std::to_string(shard) + "/" +
        std::to_string(shards) + ": " + std::to_string(o.registered) + " of " +
        std::to_string(o.round_requests) + " registrations -> " + o.file.string());
  return o;
}

SolveOutcome solve_stage(const fs::path& work, const Survey& survey, const PipelineConfig& config,
                         const Log& log, const std::function<double(double, double)>& seabed) {
  const PlanRecord plan = read_plan(work);
  const int latest = latest_round(work);
  ShardResults results;
  for (int r = 0; r <= latest; ++r) read_round(work, r, plan, results);
  SolveOutcome o;
  o.results = results.size();
  SubmapSet set = read_submap_store(work, plan.submaps, plan.truth);
  set.filters = plan.filters;
  set.spikes_removed = plan.spikes_removed;
  for (const Submap& s : set.submaps)
    if (s.span.last_ping >= survey.pings.size() || s.span.first_ping > s.span.last_ping)
      throw InputError::in_file(plan.survey, "does not match the plan in " + work.string() +
                                                 " (submap " + std::to_string(s.span.id) +
                                                 " spans pings beyond the survey's)");
  o.finished = run_pipeline_on(survey, config, log, std::move(set), results, o.result, seabed);
  if (o.finished) return o;
  o.next_round = latest + 1;
  o.requests = results.requests().size();
  fs::create_directories(round_dir(work, o.next_round));
  write_manifest(manifest_file(work, o.next_round),
                 {plan.plan_id, o.next_round, results.requests()});
  return o;
}

}  // namespace slam
