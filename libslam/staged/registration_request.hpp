#pragma once
// One registration a round of the staged pipeline asks for (docs/architecture.md, "Staged
// runs"): the pair, the start (initial relative pose) the mapper would register it from, the
// share of the source footprint shared with the target, and whether it is a pose-vote restart
// (fine registration only). The manifest of a round lists them (docs/formats.md).
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/byte_io.hpp"
#include "overlap/footprint.hpp"

namespace slam {

struct RegistrationRequest {
  SubmapPair pair;
  Eigen::Isometry3d T_target_source_init = Eigen::Isometry3d::Identity();
  double source_overlap = 0;  ///< [-] shared cells / source footprint cells
  bool fine_only = false;     ///< pose-vote restart: no coarse alignment
};

/// The request as its manifest line without the index (every double as %.17g, which reads
/// back as the same double): the key under which its result is found.
std::string request_key(const RegistrationRequest& request);
void put_request(ByteWriter& w, const RegistrationRequest& request);
RegistrationRequest get_request(ByteCursor& in);

/// Which of `shards` shards registers request `index` (round robin): shard i of N takes the
/// requests with index mod N == i.
inline bool in_shard(std::size_t index, int shard, int shards) {
  return static_cast<int>(index % static_cast<std::size_t>(shards)) == shard;
}

/// "i/N" with 0 <= i < N: {i, N}. InputError naming the text otherwise.
std::pair<int, int> parse_shard(const std::string& text);

struct Manifest {
  std::uint64_t plan_id = 0;
  int round = 0;
  std::vector<RegistrationRequest> requests;  ///< in order; the index is the position
};

/// Text, one request a line (docs/formats.md, "Pairs manifest"); written atomically.
void write_manifest(const std::filesystem::path& file, const Manifest& manifest);
/// InputError naming the file and line on anything malformed.
Manifest read_manifest(const std::filesystem::path& file);

}  // namespace slam
