#pragma once
// Little-endian binary records of the work directory (docs/formats.md, "Work directory"):
// ByteWriter appends values; ByteCursor reads them back in order and names the file and byte
// offset of anything missing or wrong (InputError). Every file ends with the FNV-1a 64 hash of
// the bytes before it, so a damaged file is refused, not half-read.
#include <Eigen/Geometry>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <type_traits>
#include <utility>

#include "core/error.hpp"

namespace slam {

/// FNV-1a 64 of `n` bytes, continuing from `h`.
std::uint64_t fnv1a64(const void* data, std::size_t n, std::uint64_t h = 14695981039346656037ull);

class ByteWriter {
 public:
  template <typename T>
  void put(T v) {
    static_assert(std::is_arithmetic_v<T>, "arithmetic types only");
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));  // little-endian hosts only (x86-64, arm64)
    bytes_.append(b, sizeof(T));
  }
  void put_bool(bool v) { put<std::uint8_t>(v ? 1 : 0); }
  void put_text(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
    bytes_ += s;
  }
  void put_raw(const std::string& s) { bytes_ += s; }
  /// Appends the FNV-1a 64 hash of everything so far (the file's last 8 bytes).
  void put_checksum() { put<std::uint64_t>(fnv1a64(bytes_.data(), bytes_.size())); }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

class ByteCursor {
 public:
  /// Reads `path` whole; InputError if it cannot be read.
  explicit ByteCursor(const std::filesystem::path& path);
  /// Over bytes already in memory; `name` is used in messages.
  ByteCursor(std::string name, std::string bytes)
      : name_(std::move(name)), bytes_(std::move(bytes)), end_(bytes_.size()) {}

  template <typename T>
  T get(const char* what) {
    static_assert(std::is_arithmetic_v<T>, "arithmetic types only");
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  bool get_bool(const char* what);
  std::string get_text(const char* what);
  /// A count of records of at least `record_bytes` each that must fit in the rest of the file.
  std::uint64_t get_count(const char* what, std::size_t record_bytes);
  /// Checks the 8-byte magic and the version at the start (message names what the file is),
  /// then the trailing FNV-1a 64 hash against the bytes before it: a damaged or truncated file
  /// fails here, before any field is used. The hash is then no longer readable as data.
  void expect_header(const char* magic, std::uint32_t version, const char* kind);
  /// Checks that the fields read end where the checksum starts.
  void expect_end();

  std::size_t position() const { return pos_; }
  const std::string& name() const { return name_; }
  [[noreturn]] void fail(const std::string& what) const;  ///< at the current offset
  [[noreturn]] void fail_at(std::size_t offset, const std::string& what) const;

 private:
  void need(std::size_t n, const char* what) const;
  std::string name_, bytes_;
  std::size_t pos_ = 0;
  std::size_t end_ = 0;  ///< bytes_.size() until the checksum is checked, then size - 8
};

/// A pose as its 3x4 upper rows, row-major (12 doubles).
void put_pose(ByteWriter& w, const Eigen::Isometry3d& T);
Eigen::Isometry3d get_pose(ByteCursor& in, const char* what);

}  // namespace slam
