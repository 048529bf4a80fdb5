#pragma once
// Submap clouds moved to disk while a run does not need them (issue 18, bounded memory):
// one file per submap in a fresh scratch directory that the store removes with itself, on
// success and on failure alike. Points, point covariances and ping indices are stored as
// they are in memory (doubles bit for bit), so a cloud read back gives the same answers.
// Format: docs/formats.md, "Scratch cloud store".
#include <filesystem>

#include "core/byte_io.hpp"
#include "submap/submap.hpp"

namespace slam {

/// A submap's cloud as records: point count, points (3 doubles each), a covariance flag and
/// the covariances (9 doubles, column-major), the ping index count and the indices (uint32).
/// Shared with the work directory's submap store (staged/submap_store).
void put_submap_cloud(ByteWriter& w, const Submap& m);
/// Reads what put_submap_cloud wrote into m's cloud; InputError naming the offset if damaged.
void get_submap_cloud(ByteCursor& in, Submap& m);

class CloudStore {
 public:
  /// Creates a fresh directory `bathyslam-clouds-<pid>-<n>` under `parent` (empty: the
  /// system temporary directory, $TMPDIR). InputError naming the path if it cannot.
  explicit CloudStore(const std::filesystem::path& parent = {});
  ~CloudStore();  ///< removes the directory and everything in it
  CloudStore(const CloudStore&) = delete;
  CloudStore& operator=(const CloudStore&) = delete;

  /// Writes the cloud of `m` (points, covariances, ping of every point) as entry `index`
  /// and frees it in `m` (its span and pose stay). InputError naming the file on a failed
  /// write (disk full, directory gone); `m` is then left as it was.
  void put(int index, Submap& m);
  /// `shell` (a submap put before) with its cloud read back from entry `index`.
  /// InputError naming the file and byte offset if it is missing, damaged or foreign.
  Submap load(int index, const Submap& shell) const;

  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path file(int index) const;  ///< dir()/cloud_NNNNN.bin

 private:
  std::filesystem::path dir_;
};

}  // namespace slam
