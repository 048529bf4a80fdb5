#include "io/kongsberg_all.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "io/byte_reader.hpp"
#include "io/install_text.hpp"
#include "io/vendor_time.hpp"

namespace slam {
namespace {

constexpr std::uint8_t kStx = 0x02, kEtx = 0x03;
constexpr std::size_t kMinLength = 19;  // STX..serial (16) + ETX + checksum, after the length

/// Why a datagram cannot start at `pos`, or nullptr if it is well framed.
const char* frame_problem(const std::uint8_t* d, std::size_t n, std::size_t pos, bool be,
                          std::uint32_t* length) {
  if (n < 4 || pos > n - 4) return "truncated length field";
  const ByteReader head(d + pos, 4, be);
  const std::uint32_t len = head.u32(0);
  if (len < kMinLength) return "datagram length too small";
  if (len > n - pos - 4) return "datagram length runs past the end of the file";
  const std::uint8_t* g = d + pos + 4;
  if (g[0] != kStx) return "missing STX";
  if (g[len - 3] != kEtx) return "missing ETX";
  std::uint32_t sum = 0;
  for (std::size_t i = 1; i < len - 3; ++i) sum += g[i];
  const ByteReader tail(g + len - 2, 2, be);
  if ((sum & 0xFFFFu) != tail.u16(0)) return "checksum mismatch";
  *length = len;
  return nullptr;
}

std::string type_name(std::uint8_t t) {
  switch (t) {
    case 'X':
      return "XYZ88";
    case 'D':
      return "Depth";
    case 'P':
      return "Position";
    case 'A':
      return "Attitude";
    case 'n':
      return "NetworkAttitude";
    case 'I':
      return "InstallationStart";
    case 'i':
      return "InstallationStop";
    case 'p':
      return "RemoteInformation";
    case 'R':
      return "Runtime";
    case 'U':
      return "SoundSpeedProfile";
    case 'G':
      return "SurfaceSoundSpeed";
    case 'C':
      return "Clock";
    case 'h':
      return "Height";
    case 'N':
      return "RawRangeAngle78";
    case 'f':
      return "RawRangeAngle";
    case 'Y':
      return "SeabedImage89";
    case 'S':
      return "SeabedImage";
    case 'k':
      return "WaterColumn";
    case '1':
      return "PUStatus";
    case '0':
      return "PUIdOutputs";
    case 'O':
      return "QualityFactor";
    case '3':
      return "ExtraParameters";
    default: {
      char buf[16];
      std::snprintf(buf, sizeof buf, "type 0x%02X", t);
      return buf;
    }
  }
}

/// State of one parse: the file being filled plus the pings from 'D' datagrams, which are
/// used only if the file has no XYZ 88.
struct AllParser {
  explicit AllParser(VendorFile& file) : out(file) {}
  VendorFile& out;
  std::vector<VendorPing> depth_pings;
  std::size_t pos = 0;  // of the datagram being parsed
  std::array<long, 256> counts{};
  std::vector<std::uint16_t> serials;  // sonar heads in order of appearance

  double header_time(const ByteReader& g) const { return posix_from_yyyymmdd(g.u32(8), g.u32(12)); }

  void xyz88(const ByteReader& g, std::size_t end) {
    VendorPing p;
    p.offset = pos;
    p.id = g.u16(16);
    p.time = header_time(g);
    p.heading_deg = g.u16(20) * 0.01;
    p.has_sound_speed = true;
    p.sound_speed = g.u16(22) * 0.1;  // [dm/s] at the transducer
    p.tx_depth_m = p.depth_offset_m = g.f32(24);
    const std::size_t n = g.u16(28);
    if (n == 0) throw RecordError("ping with no beams");
    if (40 + 20 * n > end) throw RecordError(std::to_string(n) + " beams do not fit the datagram");
    if (!std::isfinite(p.tx_depth_m)) throw RecordError("transducer depth is not finite");
    p.beams.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t o = 40 + 20 * i;
      Beam& b = p.beams[i];
      b.beam = static_cast<int>(i);
      b.depth = static_cast<float>(g.f32(o) + p.tx_depth_m);
      b.across = g.f32(o + 4);
      b.along = g.f32(o + 8);
      const std::uint8_t detection = g.u8(o + 16);
      b.flag = (detection & 0x80) ? 1 : 0;
      if (!std::isfinite(b.depth) || !std::isfinite(b.across) || !std::isfinite(b.along)) {
        b.flag = 2, b.depth = b.across = b.along = 0;
      }
    }
    // Dual-head systems write one XYZ 88 per head (same counter and time, other serial
    // number); each becomes its own ping, the second head's beams numbered after the first's.
    const std::uint16_t serial = g.u16(18);
    auto head = std::find(serials.begin(), serials.end(), serial);
    if (head == serials.end()) head = serials.insert(serials.end(), serial);
    const int base = static_cast<int>(head - serials.begin()) * static_cast<int>(n);
    for (Beam& b : p.beams) b.beam += base;
    out.pings.push_back(std::move(p));
  }

  void depth(const ByteReader& g, std::size_t end) {
    VendorPing p;
    p.offset = pos;
    p.id = g.u16(16);
    p.time = header_time(g);
    p.heading_deg = g.u16(20) * 0.01;
    p.has_sound_speed = true;
    p.sound_speed = g.u16(22) * 0.1;  // [dm/s] at the transducer
    const std::size_t n = g.u8(27);
    const double z_res = g.u8(28) * 0.01, xy_res = g.u8(29) * 0.01;
    if (32 + 16 * n + 1 > end) throw RecordError(std::to_string(n) + " beams do not fit");
    p.tx_depth_m = p.depth_offset_m = g.u16(24) * 0.01 + 655.36 * g.i8(32 + 16 * n);
    const int model = g.u16(6);
    const bool unsigned_depth = model == 120 || model == 300;
    p.beams.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t o = 32 + 16 * i;
      Beam& b = p.beams[i];
      const double z = unsigned_depth ? g.u16(o) : g.i16(o);
      b.depth = static_cast<float>(z * z_res + p.tx_depth_m);
      b.across = static_cast<float>(g.i16(o + 2) * xy_res);
      b.along = static_cast<float>(g.i16(o + 4) * xy_res);
      b.beam = static_cast<int>(g.u8(o + 15)) - 1;
      b.flag = 0;  // 'D' lists valid beams only
    }
    depth_pings.push_back(std::move(p));
  }

  void position(const ByteReader& g) {
    const std::int32_t lat = g.i32(20), lon = g.i32(24);
    const double la = lat / 2e7, lo = lon / 1e7;
    if (lat == 0x7FFFFFFF || lon == 0x7FFFFFFF || std::abs(la) > 90 || std::abs(lo) > 180)
      throw RecordError("position outside the valid range");
    const std::uint8_t descriptor = g.u8(36);
    // Bit 7 set: the active positioning system; georeferencing prefers its fixes.
    out.fixes.push_back({header_time(g), la, lo, (descriptor & 0x80) != 0, pos});
  }

  void attitude(const ByteReader& g, std::size_t end) {
    const double t0 = header_time(g);
    const std::size_t n = g.u16(20);
    if (22 + 12 * n > end) throw RecordError(std::to_string(n) + " attitude samples do not fit");
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t o = 22 + 12 * i;
      AttitudeSample a;
      a.time = t0 + g.u16(o) * 1e-3;
      a.roll_deg = g.i16(o + 4) * 0.01;
      a.pitch_deg = g.i16(o + 6) * 0.01;
      a.heave_m = g.i16(o + 8) * 0.01;
      a.heading_deg = g.u16(o + 10) * 0.01;
      a.offset = pos;
      out.attitude.push_back(a);
    }
  }

  void installation(const ByteReader& g, std::size_t end) {
    // Header counter = survey line, serial; then the second head's serial (u16) and text.
    if (end < 22) throw RecordError("installation datagram too short");
    if (!out.installation.empty()) return;  // the first one describes the file
    parse_install_text(g.text(22, end - 22), &out.installation);
  }

  void sound_speed_profile(const ByteReader& g, std::size_t end) {
    const std::size_t n = g.u16(28);
    if (32 + 8 * n > end) throw RecordError(std::to_string(n) + " profile entries do not fit");
    ++out.svp_profiles;
  }

  /// Parses one framed datagram (g spans length field .. checksum). Throws RecordError.
  void datagram(const ByteReader& g) {
    const std::size_t end = g.size() - 3;  // offset of ETX
    const std::uint8_t type = g.u8(5);
    if (out.sonar.empty() && g.u16(6) > 0) out.sonar = "EM" + std::to_string(g.u16(6));
    switch (type) {
      case 'X':
        xyz88(g, end);
        break;
      case 'D':
        depth(g, end);
        break;
      case 'P':
        position(g);
        break;
      case 'A':
        attitude(g, end);
        break;
      case 'I':
      case 'i':
      case 'p':
        installation(g, end);
        break;
      case 'U':
        sound_speed_profile(g, end);
        break;
      case 'R':
        header_time(g);
        break;  // runtime parameters: checked, not needed downstream
      default:
        break;
    }
    ++counts[type];  // names are attached once at the end
  }
};

bool detect_order(const std::uint8_t* d, std::size_t n, std::size_t pos, bool* be) {
  std::uint32_t len;
  for (bool order : {false, true})
    if (!frame_problem(d, n, pos, order, &len)) return *be = order, true;
  return false;
}

}  // namespace

bool looks_like_kongsberg_all(const std::uint8_t* data, std::size_t size) {
  bool be;
  return detect_order(data, size, 0, &be);
}

VendorFile parse_kongsberg_all(const std::uint8_t* d, std::size_t n, const std::string& name) {
  VendorFile out;
  out.path = name;
  out.format = "kongsberg-all";
  out.bytes = n;
  bool be = false;
  std::size_t pos = 0;
  // A damaged first datagram is tolerated: look for the first valid one in the first MiB.
  const std::size_t probe = std::min<std::size_t>(n, 1u << 20);
  while (pos < probe && !detect_order(d, n, pos, &be)) ++pos;
  if (pos >= probe)
    throw InputError::in_file(name,
                              "not a Kongsberg .all file (no valid datagram with STX, ETX "
                              "and checksum in the first " +
                                  std::to_string(probe) + " bytes)");
  if (pos > 0) out.skipped.push_back({name, 0, "unframed bytes before the first datagram"});

  AllParser parser(out);
  while (pos < n) {
    std::uint32_t len = 0;
    if (const char* why = frame_problem(d, n, pos, be, &len)) {
      // Resynchronise on the next well-framed datagram.
      std::size_t q = pos + 1;
      while (q < n && frame_problem(d, n, q, be, &len)) ++q;
      out.skipped.push_back({name, pos,
                             std::string(why) + "; skipped " + std::to_string(q - pos) +
                                 " bytes to the next "
                                 "valid datagram"});
      pos = q;
      continue;
    }
    try {
      parser.pos = pos;
      parser.datagram(ByteReader(d + pos, len + 4, be));
    } catch (const RecordError& e) {
      out.skipped.push_back({name, pos, type_name(d[pos + 5]) + " datagram: " + e.what()});
    }
    pos += len + 4;
  }
  if (out.pings.empty()) out.pings = std::move(parser.depth_pings);
  for (int t = 0; t < 256; ++t)
    if (parser.counts[t]) out.records[type_name(static_cast<std::uint8_t>(t))] = parser.counts[t];
  return out;
}

}  // namespace slam
