#pragma once
// Helpers of the hostile-input tests: the shared samples, shell quoting, and byte-level
// edits of vendor files (damaged copies are made at run time, never committed).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "support/test_util.hpp"

namespace hostile_test {

namespace fs = std::filesystem;
using Bytes = std::string;

inline std::string q(const fs::path& p) { return "'" + p.string() + "'"; }
inline fs::path sample(const std::string& rel) { return slam_test::data_dir() / "mbes" / rel; }

#define REQUIRE_FILE(p) \
  if (!fs::exists(p)) GTEST_SKIP() << "SKIPPED: sample data missing: " << (p)

inline std::uint32_t get_u32(const Bytes& b, std::size_t at, bool big_endian) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |= std::uint32_t{static_cast<unsigned char>(b[at + (big_endian ? 3 - i : i)])} << (8 * i);
  return v;
}
inline std::uint16_t get_u16(const Bytes& b, std::size_t at, bool big_endian) {
  const unsigned lo = static_cast<unsigned char>(b[at + (big_endian ? 1 : 0)]);
  const unsigned hi = static_cast<unsigned char>(b[at + (big_endian ? 0 : 1)]);
  return static_cast<std::uint16_t>(lo | hi << 8);
}
inline void put_u16(Bytes& b, std::size_t at, unsigned v, bool big_endian) {
  b[at + (big_endian ? 1 : 0)] = static_cast<char>(v & 0xFF);
  b[at + (big_endian ? 0 : 1)] = static_cast<char>((v >> 8) & 0xFF);
}
inline void put_u32(Bytes& b, std::size_t at, std::uint32_t v, bool big_endian) {
  for (int i = 0; i < 4; ++i)
    b[at + (big_endian ? 3 - i : i)] = static_cast<char>((v >> (8 * i)) & 0xFF);
}
inline void put_f32(Bytes& b, std::size_t at, float f, bool big_endian) {
  std::uint32_t v;
  std::memcpy(&v, &f, 4);
  put_u32(b, at, v, big_endian);
}

/// File offset of the first sounding of the single-partition .kmall #MRZ at `mrz`: pingInfo,
/// sectors, rxInfo, extra classes, then the soundings (across-track y at +100).
inline std::size_t kmall_first_sounding(const Bytes& b, std::size_t mrz) {
  auto u16 = [&](std::size_t at) { return std::size_t{get_u16(b, at, false)}; };
  const std::size_t body = mrz + 24, info = u16(body);
  const std::size_t rx = info + u16(body + info) + u16(body + info + 92) * u16(body + info + 94);
  return body + rx + u16(body + rx) + u16(body + rx + 28) * u16(body + rx + 30);
}

/// "byte N: reason" in `output` (a gate's first rejections), with the output on failure.
inline ::testing::AssertionResult names_offset(const std::string& output, std::size_t offset,
                                               const std::string& reason) {
  const std::string want = "byte " + std::to_string(offset) + ": " + reason;
  if (output.find(want) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "no \"" << want << "\" in:\n" << output;
}

}  // namespace hostile_test
