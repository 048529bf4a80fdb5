#pragma once
// The work directory's submap store (docs/formats.md, "Submap store"): one binary file per
// submap, `submaps/submap_NNNNN.bin`, holding the dead-reckoning submap exactly as
// build_submaps made it (points, optional point covariances, ping of every point, span,
// anchor pose; doubles bit for bit) and, for simulated surveys, the same points placed with
// the true navigation. A register-pairs shard reads only the submaps its pairs name.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "pipeline/submap_builder.hpp"

namespace slam {

/// submaps/submap_NNNNN.bin under `work`.
std::filesystem::path submap_file(const std::filesystem::path& work, int index);

/// Writes every submap of `set` (atomically, one file each) into `work`/submaps/ and returns
/// the FNV-1a 64 hash of all their bytes (part of the plan's identity). The filter report
/// and counts are the plan file's (staged/work_dir.hpp).
std::uint64_t write_submap_store(const std::filesystem::path& work, const SubmapSet& set);

/// Reads submaps back into a set of `count` submaps (truth copies when `with_truth`). Only
/// the indices in `which` are read (empty: all); the others stay empty. InputError naming
/// the file and byte offset on a missing, foreign, damaged or truncated file.
SubmapSet read_submap_store(const std::filesystem::path& work, int count, bool with_truth,
                            const std::vector<int>& which = {});

}  // namespace slam
