#pragma once
// The pipeline as stages a cluster can run (docs/architecture.md, "Staged runs"):
//   plan           submaps built and stored, the configuration resolved, round 0's manifest;
//   register-pairs one shard of the current round's registrations, to its own file;
//   solve          every round's results merged, the pipeline replayed with them: either
//                  finished (the same PipelineResult `run` computes) or the next round's
//                  manifest (the registrations that depend on the graph solved so far).
// The replay is run_pipeline_on (pipeline/pipeline.hpp) with a RegistrationSource that
// answers from the shard files, so the answer is `run`'s, bit for bit, for any shard count.
#include <filesystem>
#include <functional>
#include <string>

#include "pipeline/pipeline.hpp"
#include "staged/work_dir.hpp"

namespace slam {

struct PlanOutcome {
  PlanRecord plan;
  std::size_t requests = 0;  ///< in round 0's manifest
};

/// Builds the submaps (build_submaps, as run), writes the store, config.yaml (with
/// `config_comment`), plan.txt and round 0's manifest into `work`, all or nothing. `work` must
/// not exist or be empty (InputError otherwise). `survey_path` is recorded for solve.
PlanOutcome plan_stage(const std::string& survey_path, const Survey& survey,
                       const PipelineConfig& config, const std::string& config_comment,
                       const std::filesystem::path& work, const Log& log);

struct ShardOutcome {
  int round = 0, shard = 0, shards = 1;
  std::size_t registered = 0;      ///< requests of this shard
  std::size_t round_requests = 0;  ///< in the round's manifest
  std::filesystem::path file;
};

/// Registers the requests of the latest round's manifest that fall to shard `shard` of
/// `shards` (register_pair with the prepared clouds, as run) and writes them to the round's
/// shard file atomically; nothing is written on error. `threads` > 0 overrides num_threads.
ShardOutcome register_shard_stage(const std::filesystem::path& work, int shard, int shards,
                                  int threads, const Log& log);

struct SolveOutcome {
  bool finished = false;
  PipelineResult result;     ///< finished: what run_pipeline returns
  int next_round = -1;       ///< not finished: the round whose manifest was written
  std::size_t requests = 0;  ///< in that manifest
  std::size_t results = 0;   ///< registrations read from all rounds' shard files
};

/// Reads every round's shard files (refusing a missing shard, a foreign plan or a damaged
/// file), replays the pipeline with them and either finishes or writes the next manifest.
/// `survey` must be the planned survey (read from plan.survey by the caller).
SolveOutcome solve_stage(const std::filesystem::path& work, const Survey& survey,
                         const PipelineConfig& config, const Log& log,
                         const std::function<double(double, double)>& seabed = nullptr);

}  // namespace slam
