#pragma once
// A register-pairs shard's results (docs/formats.md, "Shard files"): for every request of the
// round that falls to the shard, the request again and the whole PairReport (registration,
// coarse alignment, verdict, truth errors), doubles bit for bit. Wall times are not kept, so
// running a shard again writes the same bytes.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "pipeline/pair_registration.hpp"
#include "staged/registration_request.hpp"

namespace slam {

struct ShardResult {
  std::uint64_t index = 0;  ///< in the round's manifest
  RegistrationRequest request;
  PairReport report;
};

struct ShardFile {
  std::uint64_t plan_id = 0;
  int round = 0, shard = 0, shards = 1;
  std::uint64_t requests = 0;  ///< in the round's manifest (all shards)
  std::vector<ShardResult> results;
};

void put_pair_report(ByteWriter& w, const PairReport& report);
PairReport get_pair_report(ByteCursor& in);

/// Written atomically (a crash leaves the previous file or none).
void write_shard_file(const std::filesystem::path& file, const ShardFile& shard);
/// InputError naming the file and byte offset on a foreign, damaged or truncated file.
ShardFile read_shard_file(const std::filesystem::path& file);

}  // namespace slam
