#pragma once
// pings.bin: the compact binary form of pings.csv (docs/formats.md, "pings.bin"). A 32-byte
// header (magic, version, flags, ping and beam counts), then one block per ping: a 20-byte
// ping header (id, time, beam count) and fixed-size beam records (beam number, flag,
// float32 along / across / depth in the vehicle frame, optionally the two sigmas).
// Little-endian. Written streaming (one ping at a time, counts patched at the end, renamed
// into place on commit) and read streaming with every byte bounds-checked.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/survey.hpp"
#include "io/plausibility.hpp"

namespace slam {

struct PingsBinLayout {
  static constexpr char kMagic[8] = {'B', 'S', 'L', 'M', 'P', 'N', 'G', 'S'};
  static constexpr std::uint32_t kVersion = 1;
  static constexpr std::uint32_t kFlagSigmas = 1;  ///< beam records carry the two sigmas
  static constexpr std::size_t kHeaderBytes = 32;
  static constexpr std::size_t kPingHeaderBytes = 20;  ///< int64 id, float64 time, uint32 beams
  static constexpr std::size_t kBeamBytes = 16;        ///< uint16, int16, 3 x float32
  static constexpr std::size_t kBeamSigmaBytes = 24;   ///< + float32 sigma_v, sigma_h
  static constexpr std::uint32_t kMaxBeamsPerPing = 1u << 20;
};

/// Streams pings into `path` (a temporary sibling until commit()). A beam whose number is
/// outside 0..65535 or whose flag is outside -32768..32767 cannot be stored: InputError.
class PingsBinWriter {
 public:
  explicit PingsBinWriter(const std::filesystem::path& path, bool with_sigmas = false);
  void add(const Ping& ping);
  /// Patches the counts into the header and renames the file into place.
  void commit();
  std::uint64_t pings() const { return pings_; }
  std::uint64_t beams() const { return beams_; }

 private:
  std::filesystem::path path_;
  AtomicFile file_;
  bool sigmas_;
  std::uint64_t pings_ = 0, beams_ = 0;
  long last_id_ = 0;
  std::string buffer_;
};

/// True if the survey's beams carry any sonar sigma (then pings.bin stores them).
bool pings_have_sigmas(const std::vector<Ping>& pings);

/// Writes all pings in one go (PingsBinWriter).
void write_pings_bin(const std::filesystem::path& path, const std::vector<Ping>& pings);

/// Streams a pings.bin file ping by ping. Every problem (bad magic or version, truncation,
/// a count that does not match, decreasing ping ids or times) is an InputError naming the
/// file and the byte offset. Implausible beams are dropped by the gates (io/plausibility.hpp)
/// and counted in `gates`, as the CSV reader does.
class PingsBinReader {
 public:
  explicit PingsBinReader(const std::filesystem::path& path, GateReport* gates = nullptr);
  /// The next ping, or false at the end (after checking the counts).
  bool next(Ping& ping);
  std::uint64_t ping_count() const { return ping_count_; }  ///< from the header
  std::uint64_t beam_count() const { return beam_count_; }  ///< from the header
  bool has_sigmas() const { return sigmas_; }
  std::uint64_t offset() const { return offset_; }
  std::uint64_t file_size() const { return size_; }

 private:
  void read(void* dst, std::size_t n, const char* what);
  [[noreturn]] void fail(std::uint64_t at, const std::string& what) const;

  std::string name_;
  std::ifstream in_;
  GateReport* gates_;
  GateReport own_gates_;
  std::uint64_t size_ = 0, offset_ = 0;
  std::uint64_t ping_count_ = 0, beam_count_ = 0, pings_read_ = 0, beams_read_ = 0;
  bool sigmas_ = false;
  long last_id_ = 0;
  double last_time_ = 0;
  std::vector<char> record_;
};

/// Reads every ping of a pings.bin file (PingsBinReader).
std::vector<Ping> read_pings_bin(const std::filesystem::path& path, GateReport* gates = nullptr);

}  // namespace slam
