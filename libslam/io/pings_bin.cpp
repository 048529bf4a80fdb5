#include "io/pings_bin.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/error.hpp"
#include "core/progress.hpp"
#include "core/text_format.hpp"

namespace slam {
namespace {
namespace fs = std::filesystem;
using L = PingsBinLayout;

constexpr bool kHostBigEndian =
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    true;
#else
    false;
#endif

// Little-endian bytes of an arithmetic value.
template <typename T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (kHostBigEndian)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(b, sizeof(T));
}

template <typename T>
T get(const char* p) {
  char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (kHostBigEndian)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}

// A ping time as pings.csv carries it (0.1 ms): nav.csv has that resolution too, so a ping
// at the very end of the navigation stays inside its span, and a survey written as CSV or
// binary reads back the same.
double as_in_csv(double t) {
  std::string text;
  append_fixed(text, t, 4);
  double v = t;
  std::from_chars(text.data(), text.data() + text.size(), v);
  return v;
}

std::string header(bool sigmas, std::uint64_t pings, std::uint64_t beams) {
  std::string h(L::kMagic, sizeof(L::kMagic));
  put<std::uint32_t>(h, L::kVersion);
  put<std::uint32_t>(h, sigmas ? L::kFlagSigmas : 0);
  put<std::uint64_t>(h, pings);
  put<std::uint64_t>(h, beams);
  return h;
}

}  // namespace

PingsBinWriter::PingsBinWriter(const fs::path& path, bool with_sigmas)
    : path_(path), file_(path, /*binary=*/true), sigmas_(with_sigmas) {
  file_.stream() << header(sigmas_, 0, 0);  // counts patched by commit()
  buffer_.reserve(1 << 20);
}

void PingsBinWriter::add(const Ping& p) {
  if (pings_ > 0 && p.id <= last_id_)
    throw InputError::in_file(path_.string(), "ping " + std::to_string(p.id) + " after ping " +
                                                  std::to_string(last_id_) +
                                                  " (pings.bin needs increasing ping numbers)");
  if (p.beams.size() > L::kMaxBeamsPerPing)
    throw InputError::in_file(
        path_.string(), "ping " + std::to_string(p.id) + " has " + std::to_string(p.beams.size()) +
                            " beams (at most " + std::to_string(L::kMaxBeamsPerPing) + ")");
  put<std::int64_t>(buffer_, p.id);
  put<double>(buffer_, as_in_csv(p.time));
  put<std::uint32_t>(buffer_, static_cast<std::uint32_t>(p.beams.size()));
  for (const Beam& b : p.beams) {
    if (b.beam < 0 || b.beam > std::numeric_limits<std::uint16_t>::max() ||
        b.flag < std::numeric_limits<std::int16_t>::min() ||
        b.flag > std::numeric_limits<std::int16_t>::max())
      throw InputError::in_file(path_.string(),
                                "ping " + std::to_string(p.id) + " beam " + std::to_string(b.beam) +
                                    " flag " + std::to_string(b.flag) +
                                    ": pings.bin stores beam numbers 0..65535 and flags "
                                    "-32768..32767");
    put<std::uint16_t>(buffer_, static_cast<std::uint16_t>(b.beam));
    put<std::int16_t>(buffer_, static_cast<std::int16_t>(b.flag));
    put<float>(buffer_, b.along);
    put<float>(buffer_, b.across);
    put<float>(buffer_, b.depth);
    if (sigmas_) {
      put<float>(buffer_, b.sigma_vertical);
      put<float>(buffer_, b.sigma_horizontal);
    }
  }
  last_id_ = p.id;
  ++pings_;
  beams_ += p.beams.size();
  if (buffer_.size() > (1 << 20) - 65536) {
    file_.stream().write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }
}

void PingsBinWriter::commit() {
  std::ofstream& os = file_.stream();
  os.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
  buffer_.clear();
  const std::string h = header(sigmas_, pings_, beams_);
  os.seekp(0);
  os.write(h.data(), static_cast<std::streamsize>(h.size()));
  file_.commit();
}

bool pings_have_sigmas(const std::vector<Ping>& pings) {
  for (const Ping& p : pings)
    for (const Beam& b : p.beams)
      if (b.sigma_vertical != 0 || b.sigma_horizontal != 0) return true;
  return false;
}

void write_pings_bin(const fs::path& path, const std::vector<Ping>& pings) {
  PingsBinWriter w(path, pings_have_sigmas(pings));
  for (const Ping& p : pings) w.add(p);
  w.commit();
}

PingsBinReader::PingsBinReader(const fs::path& path, GateReport* gates)
    : name_(path.string()), gates_(gates ? gates : &own_gates_) {
  gates_->file = name_;
  std::error_code ec;
  size_ = fs::file_size(path, ec);
  if (ec) throw InputError::in_file(name_, "cannot read: " + ec.message());
  in_.open(path, std::ios::binary);
  if (!in_) throw InputError::in_file(name_, "cannot open");
  char h[L::kHeaderBytes];
  read(h, sizeof(h), "header");
  if (std::memcmp(h, L::kMagic, sizeof(L::kMagic)) != 0)
    fail(0, "not a pings.bin file (magic is not BSLMPNGS)");
  const auto version = get<std::uint32_t>(h + 8);
  if (version != L::kVersion)
    fail(8, "version " + std::to_string(version) + " (this bathyslam reads version " +
                std::to_string(L::kVersion) + ")");
  const auto flags = get<std::uint32_t>(h + 12);
  if (flags & ~L::kFlagSigmas) fail(12, "unknown flags " + std::to_string(flags));
  sigmas_ = flags & L::kFlagSigmas;
  ping_count_ = get<std::uint64_t>(h + 16);
  beam_count_ = get<std::uint64_t>(h + 24);
  if (ping_count_ == 0) fail(16, "no pings");
  // The size the counts need, with overflow guarded: a truncated file is refused up front.
  const std::uint64_t rec = sigmas_ ? L::kBeamSigmaBytes : L::kBeamBytes;
  const std::uint64_t max = std::numeric_limits<std::uint64_t>::max() / 32;
  if (ping_count_ > max || beam_count_ > max)
    fail(16, "implausible counts (" + std::to_string(ping_count_) + " pings, " +
                 std::to_string(beam_count_) + " beams)");
  const std::uint64_t need =
      L::kHeaderBytes + ping_count_ * L::kPingHeaderBytes + beam_count_ * rec;
  if (size_ < need)
    fail(size_, "truncated: the header announces " + std::to_string(ping_count_) + " pings and " +
                    std::to_string(beam_count_) + " beams (" + std::to_string(need) +
                    " bytes), the file has " + std::to_string(size_) + " bytes");
  if (size_ > need)
    fail(need, std::to_string(size_ - need) + " bytes after the last ping announced by the header");
}

void PingsBinReader::fail(std::uint64_t at, const std::string& what) const {
  throw InputError::at_byte(name_, at, what);
}

void PingsBinReader::read(void* dst, std::size_t n, const char* what) {
  if (offset_ + n > size_) fail(offset_, std::string("truncated ") + what);
  in_.read(static_cast<char*>(dst), static_cast<std::streamsize>(n));
  if (in_.gcount() != static_cast<std::streamsize>(n))
    fail(offset_, std::string("cannot read ") + what + " (file shorter than it was)");
  offset_ += n;
}

bool PingsBinReader::next(Ping& p) {
  if (pings_read_ == ping_count_) {
    if (beams_read_ != beam_count_)
      fail(offset_, "the pings hold " + std::to_string(beams_read_) +
                        " beams, the header announces " + std::to_string(beam_count_));
    return false;
  }
  const std::uint64_t at = offset_;
  char h[L::kPingHeaderBytes];
  read(h, sizeof(h), "ping header");
  p.id = static_cast<long>(get<std::int64_t>(h));
  p.time = get<double>(h + 8);
  const auto n = get<std::uint32_t>(h + 16);
  if (!std::isfinite(p.time)) fail(at + 8, "ping " + std::to_string(p.id) + ": time not finite");
  if (pings_read_ > 0 && p.id <= last_id_)
    fail(at, "ping " + std::to_string(p.id) + " after ping " + std::to_string(last_id_) +
                 " (ping numbers must increase)");
  if (pings_read_ > 0 && p.time < last_time_)
    fail(at + 8, "ping " + std::to_string(p.id) + ": ping time goes backwards");
  if (n > L::kMaxBeamsPerPing)
    fail(at + 16, "ping " + std::to_string(p.id) + " announces " + std::to_string(n) +
                      " beams (at most " + std::to_string(L::kMaxBeamsPerPing) + ")");
  if (beams_read_ + n > beam_count_)
    fail(at + 16, "ping " + std::to_string(p.id) + ": more beams than the header announces (" +
                      std::to_string(beam_count_) + ")");
  const std::size_t rec = sigmas_ ? L::kBeamSigmaBytes : L::kBeamBytes;
  record_.resize(rec * n);
  const std::uint64_t beams_at = offset_;
  read(record_.data(), record_.size(), "beam records");
  p.beams.clear();
  p.beams.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    const char* r = record_.data() + rec * i;
    Beam b;
    b.beam = get<std::uint16_t>(r);
    b.flag = get<std::int16_t>(r + 2);
    b.along = get<float>(r + 4);
    b.across = get<float>(r + 8);
    b.depth = get<float>(r + 12);
    if (sigmas_) {
      b.sigma_vertical = get<float>(r + 16);
      b.sigma_horizontal = get<float>(r + 20);
    }
    if (const char* why = beam_problem(b)) {
      gates_->add(why, "byte " + std::to_string(beams_at + rec * i));
      continue;
    }
    p.beams.push_back(b);
  }
  last_id_ = p.id;
  last_time_ = p.time;
  ++pings_read_;
  beams_read_ += n;
  return true;
}

std::vector<Ping> read_pings_bin(const fs::path& path, GateReport* gates) {
  PingsBinReader reader(path, gates);
  std::vector<Ping> pings;
  pings.reserve(reader.ping_count());
  Progress progress("reading " + path.filename().string(), reader.file_size(), "bytes");
  Ping p;
  while (reader.next(p)) {
    pings.push_back(std::move(p));
    p = Ping{};
    if ((pings.size() & 0xfff) == 0) progress.set_done(reader.offset());
  }
  progress.set_done(reader.file_size());
  return pings;
}

}  // namespace slam
