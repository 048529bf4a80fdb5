#pragma once
// The work directory of a staged run (docs/formats.md, "Work directory"):
//   plan.txt                       what was planned: plan id, survey, submap count, filters
//   config.yaml                    the resolved configuration (every key)
//   submaps/submap_NNNNN.bin       the submap store (staged/submap_store.hpp)
//   rounds/RRRRR/manifest.txt      the registrations round R asks for
//   rounds/RRRRR/shard_I_of_N.bin  what register-pairs --shard I/N registered of them
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "config/pipeline_config.hpp"
#include "filters/filter_chain.hpp"

namespace slam {

struct PlanRecord {
  std::uint64_t plan_id = 0;  ///< FNV-1a 64 of the store, the configuration and the survey path
  std::string survey;         ///< the survey path as given to plan (absolute)
  int submaps = 0;
  bool truth = false;  ///< the store holds truth copies (simulated survey)
  std::size_t spikes_removed = 0;
  FilterReport filters;
};

std::filesystem::path plan_file(const std::filesystem::path& work);
std::filesystem::path config_file(const std::filesystem::path& work);
std::filesystem::path round_dir(const std::filesystem::path& work, int round);
std::filesystem::path manifest_file(const std::filesystem::path& work, int round);
std::filesystem::path shard_file(const std::filesystem::path& work, int round, int shard,
                                 int shards);

void write_plan(const std::filesystem::path& work, const PlanRecord& plan);
/// InputError naming the file and line; a missing work directory or plan says so.
PlanRecord read_plan(const std::filesystem::path& work);

/// config.yaml of the work directory: the configuration and its leading comment lines (the
/// survey-derived settings and their reasons), as `run` writes them.
struct WorkConfig {
  PipelineConfig config;
  std::string comment;
};
WorkConfig read_work_config(const std::filesystem::path& work);

/// Rounds with a manifest, 0, 1, ... (they are contiguous; InputError if one is missing).
int latest_round(const std::filesystem::path& work);

/// The shard files of a round: one complete set for one N. InputError naming the missing
/// shard, or the two shard counts when files of two splits lie side by side.
std::vector<std::filesystem::path> round_shard_files(const std::filesystem::path& work, int round);

}  // namespace slam
