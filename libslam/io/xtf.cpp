#include "io/xtf.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/text_format.hpp"
#include "io/byte_reader.hpp"
#include "io/vendor_time.hpp"

namespace slam {
namespace {

constexpr std::uint8_t kFileFormat = 123;        // first byte of every XTF file
constexpr std::uint16_t kMagic = 0xFACE;         // first two bytes of every packet
constexpr std::size_t kFileHeader = 1024;        // holds up to 6 CHANINFO blocks
constexpr std::size_t kPacketHeader = 14;        // magic .. NumBytesThisRecord
constexpr std::size_t kPingHeader = 256;         // XTFPINGHEADER (packet header included)
constexpr std::uint32_t kMaxPacket = 16u << 20;  // no real packet comes near this
constexpr double kPi = 3.14159265358979323846;

enum XtfPacket : std::uint8_t {
  kAttitude = 3,
  kQMultibeam = 28,
  kQinsyR2SonicBathy = 65,
  kPosRawNavigation = 107,
};

std::string packet_name(std::uint8_t type) {
  switch (type) {
    case 0:
      return "Sonar(0)";
    case 1:
      return "Notes(1)";
    case 2:
      return "Bathy(2)";
    case kAttitude:
      return "Attitude(3)";
    case 6:
      return "RawSerial(6)";
    case 11:
      return "HighSpeedSensor(11)";
    case 15:
      return "HighSpeedSensor2(15)";
    case 17:
      return "BathyXYZA(17)";
    case 19:
      return "BathySnippet(19)";
    case 23:
      return "Gyro(23)";
    case kQMultibeam:
      return "QMultibeam(28)";
    case 42:
      return "Navigation(42)";
    case 61:
      return "Reson7125(61)";
    case kQinsyR2SonicBathy:
      return "QinsyR2SonicBathy(65)";
    case 66:
      return "QinsyR2SonicFTS(66)";
    case 68:
      return "R2SonicBathy(68)";
    case 84:
      return "Gyro(84)";
    case kPosRawNavigation:
      return "PosRawNavigation(107)";
    default:
      return "type " + std::to_string(type);
  }
}

/// Why a packet cannot start at `pos`, or nullptr if its framing fits.
const char* frame_problem(const std::uint8_t* d, std::size_t n, std::size_t pos,
                          std::uint32_t* length) {
  if (pos > n || n - pos < kPacketHeader) return "truncated packet header";
  const ByteReader h(d + pos, n - pos, false);
  if (h.u16(0) != kMagic) return "missing 0xFACE packet magic";
  const std::uint32_t len = h.u32(10);
  if (len < kPacketHeader) return "packet length smaller than its header";
  if (len > kMaxPacket) return "absurd packet length";
  if (len > n - pos) return "packet length runs past the end of the file";
  *length = len;
  return nullptr;
}

/// Resynchronisation accepts a position only if the packet after it is framed too (or
/// the file ends there): 0xFACE alone can occur inside sonar data.
bool plausible(const std::uint8_t* d, std::size_t n, std::size_t pos) {
  std::uint32_t len = 0;
  if (frame_problem(d, n, pos, &len)) return false;
  return pos + len == n || !frame_problem(d, n, pos + len, &len);
}

/// Calendar time of a packet; `sub_second` in seconds. Throws RecordError if invalid.
double calendar_time(unsigned y, unsigned mo, unsigned day, unsigned h, unsigned mi, unsigned s,
                     double sub_second) {
  if (y < 1980 || y > 2100 || mo < 1 || mo > 12 || day < 1 || day > 31 || h > 23 || mi > 59 ||
      s > 60 || !(sub_second >= 0 && sub_second < 1))
    throw RecordError("invalid date/time " + std::to_string(y) + "-" + std::to_string(mo) + "-" +
                      std::to_string(day) + " " + std::to_string(h) + ":" + std::to_string(mi) +
                      ":" + std::to_string(s));
  return static_cast<double>(days_from_civil(y, mo, day)) * 86400.0 + h * 3600.0 + mi * 60.0 + s +
         sub_second;
}

bool finite_all(std::initializer_list<double> v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}

/// The beams of one R2Sonic BTH0 packet (big-endian), before attitude is applied.
struct Bth0 {
  std::string model;
  double time = 0;         ///< [s] POSIX, from section H0
  double sound_speed = 0;  ///< [m/s] surface sound speed used by the sonar
  std::size_t points = 0;
  std::vector<double> twtt;   ///< [s] two-way travel time per beam
  std::vector<double> angle;  ///< [rad] across, re array centreline, starboard positive
  std::vector<bool> quality_ok;
};

/// H0 (header), R0 (ranges), A0/A2 (angles), Q0 (quality); I1, G0, G1 and others are
/// stepped over. Offsets are from each section's start (its 2-byte name, 2-byte size).
Bth0 parse_bth0(const ByteReader& packet_rest) {
  const ByteReader b(packet_rest.data(), packet_rest.size(), /*big_endian=*/true);
  if (b.text(0, 4) != "BTH0") throw RecordError("no R2Sonic BTH0 packet after the ping header");
  const std::size_t size = b.u32(4);
  if (size < 12 || size > b.size()) throw RecordError("BTH0 size runs past the packet end");
  const ByteReader p = b.sub(0, size);
  Bth0 out;
  bool have_h0 = false, have_r0 = false, have_angles = false;
  for (std::size_t i = 12; i + 4 <= size;) {
    const std::string name = p.text(i, 2);
    const std::size_t ssize = p.u16(i + 2);
    if (ssize < 4 || ssize > size - i)
      throw RecordError("BTH0 section '" + name + "' at packet byte " + std::to_string(i) +
                        " has an impossible size " + std::to_string(ssize));
    const ByteReader s = p.sub(i, ssize);
    if (name == "H0") {
      out.model = s.text(4, 12);
      const double sec = s.u32(28), ns = s.u32(32);
      if (ns >= 1e9) throw RecordError("H0 nanoseconds out of range");
      out.time = sec + ns * 1e-9;
      out.sound_speed = s.f32(44);
      out.points = s.u16(114);
      if (out.points == 0) throw RecordError("BTH0 ping with no points");
      have_h0 = true;
    } else if (!have_h0 && (name == "R0" || name == "A0" || name == "A2" || name == "Q0")) {
      throw RecordError("BTH0 section '" + name + "' before its H0 header");
    } else if (name == "R0") {
      const double scale = s.f32(4);
      s.require(8, 2 * out.points, "R0 ranges");
      out.twtt.resize(out.points);
      for (std::size_t k = 0; k < out.points; ++k) out.twtt[k] = s.u16(8 + 2 * k) * scale;
      have_r0 = true;
    } else if (name == "A0") {
      const double first = s.f32(4), last = s.f32(8);
      out.angle.resize(out.points);
      const double step = out.points > 1 ? (last - first) / (out.points - 1) : 0;
      for (std::size_t k = 0; k < out.points; ++k) out.angle[k] = first + k * step;
      have_angles = true;
    } else if (name == "A2") {
      const double first = s.f32(4), scale = s.f32(8);
      s.require(32, 2 * out.points, "A2 angle steps");
      out.angle.resize(out.points);
      std::uint32_t sum = 0;  // the manual's 32-bit running sum
      for (std::size_t k = 0; k < out.points; ++k) {
        sum += s.u16(32 + 2 * k);
        out.angle[k] = first + sum * scale;
      }
      have_angles = true;
    } else if (name == "Q0") {
      // 4 bits per point, 8 points per 32-bit word, first point in the low nibble;
      // bit 0: brightness test passed, bit 1: colinearity test passed.
      s.require(4, 4 * ((out.points + 7) / 8), "Q0 quality");
      out.quality_ok.resize(out.points);
      for (std::size_t k = 0; k < out.points; ++k) {
        const std::uint32_t word = s.u32(4 + 4 * (k / 8));
        const unsigned nibble = (word >> (4 * (k % 8))) & 0xFu;
        out.quality_ok[k] = (nibble & 0x3u) == 0x3u;
      }
    }
    i += ssize;
  }
  if (!have_h0 || !have_r0 || !have_angles)
    throw RecordError("BTH0 packet without its H0, R0 and A0/A2 sections");
  return out;
}

std::size_t channel_count(const ByteReader& f) {
  return std::size_t{f.u16(166)} + f.u16(168) + f.u8(170) + f.u16(172) + f.u8(174);
}

/// 1024 bytes, plus 1024 for each further 8 CHANINFO blocks beyond the first 6.
std::size_t file_header_size(const ByteReader& f) {
  const std::size_t channels = channel_count(f);
  return kFileHeader + (channels > 6 ? (channels - 6 + 7) / 8 * kFileHeader : 0);
}

struct XtfParser {
  VendorFile& out;
  std::uint16_t nav_units = 0;  // 0: projected metres, 3: geographic degrees

  std::size_t file_header(const ByteReader& f) {
    const std::size_t channels = channel_count(f);
    nav_units = f.u16(164);
    auto& inst = out.installation;
    inst["xtf.recording_program"] = f.text(2, 8) + " " + f.text(10, 8);
    inst["xtf.sonar_name"] = f.text(18, 16);
    inst["xtf.sonar_type"] = std::to_string(f.u16(34));
    inst["xtf.nav_units"] = std::to_string(nav_units);
    inst["xtf.channels"] = std::to_string(channels);
    for (std::size_t c = 0; c < std::min<std::size_t>(channels, 6); ++c) {
      const std::size_t o = 256 + 128 * c;
      const std::string key = "xtf.channel" + std::to_string(c);
      inst[key + ".type"] = std::to_string(f.u8(o));
      inst[key + ".name"] = f.text(o + 12, 16);
      inst[key + ".offsets"] = "x " + fixed(f.f32(o + 48), 3) + " y " + fixed(f.f32(o + 52), 3) +
                               " z " + fixed(f.f32(o + 56), 3) + " m, yaw " +
                               fixed(f.f32(o + 60), 3) + " pitch " + fixed(f.f32(o + 64), 3) +
                               " roll " + fixed(f.f32(o + 68), 3) + " deg";
    }
    return file_header_size(f);
  }

  void attitude(const ByteReader& g, std::size_t pos) {
    AttitudeSample a;
    a.pitch_deg = g.f32(30);
    a.roll_deg = g.f32(34);
    a.heave_m = g.f32(38);
    a.heading_deg = g.f32(50);
    const unsigned ms = g.u16(61);
    if (ms > 999) throw RecordError("attitude milliseconds out of range");
    a.time = calendar_time(g.u16(54), g.u8(56), g.u8(57), g.u8(58), g.u8(59), g.u8(60), ms * 1e-3);
    if (!finite_all({a.pitch_deg, a.roll_deg, a.heave_m, a.heading_deg}))
      throw RecordError("attitude values are not finite");
    a.offset = pos;
    out.attitude.push_back(a);
  }

  void position(const ByteReader& g, std::size_t pos) {
    const unsigned tenth_ms = g.u16(21);  // 0..9999: units of 0.1 ms
    if (tenth_ms > 9999) throw RecordError("position sub-second field out of range");
    const double t =
        calendar_time(g.u16(14), g.u8(16), g.u8(17), g.u8(18), g.u8(19), g.u8(20), tenth_ms * 1e-4);
    const double y = g.f64(23), x = g.f64(31);
    if (nav_units != 3) return;  // projected coordinates: no projection in the file to undo
    if (!(std::abs(y) <= 90 && std::abs(x) <= 180)) throw RecordError("position out of range");
    out.fixes.push_back({t, y, x, true, pos});
  }

  /// QINSy R2Sonic bathymetry: XTF ping header (attitude at ping time), then BTH0.
  void r2sonic(const ByteReader& g, std::size_t pos) {
    if (g.size() < kPingHeader) throw RecordError("packet shorter than an XTF ping header");
    // "BTH0": the trailing digit is the version of R2Sonic's bathymetry layout.
    if (g.has(kPingHeader, 4)) {
      const std::string tag = g.text(kPingHeader, 4);
      if (tag.size() == 4 && tag.compare(0, 3, "BTH") == 0 && tag != "BTH0") {
        out.gates.add("R2Sonic bathymetry version '" + echo(tag) + "' not known (read: BTH0)",
                      "byte " + std::to_string(pos));
        return;
      }
    }
    const Bth0 b = parse_bth0(g.sub(kPingHeader, g.size() - kPingHeader));
    VendorPing p;
    p.offset = pos;
    p.id = g.u32(28);
    p.time = b.time;
    p.heading_deg = g.f32(212);
    p.pitch_deg = g.f32(204);
    p.roll_deg = g.f32(208);
    const double heave = g.f32(216);  // [m] positive up
    const double lat = g.f64(160), lon = g.f64(168);
    if (!finite_all({p.heading_deg, p.pitch_deg, p.roll_deg, heave}) || std::abs(p.roll_deg) > 90 ||
        std::abs(p.pitch_deg) > 90)
      throw RecordError("ping attitude is not finite or out of range");
    p.has_position =
        nav_units == 3 && std::abs(lat) <= 90 && std::abs(lon) <= 180 && !(lat == 0 && lon == 0);
    p.lat = lat, p.lon = lon;
    // The sonar's own surface sound speed, else the ping header's (XTF stores one-way, half
    // speed); an implausible one is kept here and the ping rejected by the gates.
    using L = PlausibilityLimits;
    double c = b.sound_speed;
    if (!(c >= L::kMinSoundSpeed && c <= L::kMaxSoundSpeed)) c = 2.0 * g.f32(32);
    p.has_sound_speed = true;
    p.sound_speed = c;
    p.depth_offset_m = -heave;
    if (out.sonar.empty() && !b.model.empty()) out.sonar = "R2Sonic " + b.model;
    // Straight rays at the surface sound speed (10 m of water: bending is negligible).
    // Beam unit vector in the vessel frame (0, sin a, cos a), rotated by roll (starboard
    // down positive) then pitch (bow up positive) into the level frame.
    const double roll = p.roll_deg * kPi / 180, pitch = p.pitch_deg * kPi / 180;
    p.beams.resize(b.points);
    for (std::size_t k = 0; k < b.points; ++k) {
      Beam& beam = p.beams[k];
      beam.beam = static_cast<int>(k);
      const double r = 0.5 * c * b.twtt[k], a = b.angle[k] - roll;
      beam.across = static_cast<float>(r * std::sin(a));
      beam.along = static_cast<float>(r * std::cos(a) * std::sin(pitch));
      beam.depth = static_cast<float>(r * std::cos(a) * std::cos(pitch) - heave);
      const bool ok = b.twtt[k] > 0 && (b.quality_ok.empty() || b.quality_ok[k]);
      beam.flag = ok ? 0 : 1;
      if (!std::isfinite(beam.depth) || !std::isfinite(beam.across) || !std::isfinite(beam.along))
        beam.flag = 2, beam.depth = beam.across = beam.along = 0;
    }
    out.pings.push_back(std::move(p));
  }

  void packet(const ByteReader& g, std::size_t pos) {
    const std::uint8_t type = g.u8(2);
    switch (type) {
      case kAttitude:
        attitude(g, pos);
        break;
      case kPosRawNavigation:
        position(g, pos);
        break;
      case kQinsyR2SonicBathy:
        r2sonic(g, pos);
        break;
      default:
        break;  // counted, not read
    }
    ++out.records[packet_name(type)];
  }
};

}  // namespace

bool looks_like_xtf(const std::uint8_t* data, std::size_t size) {
  if (size < kFileHeader || data[0] != kFileFormat) return false;
  const std::size_t header = file_header_size(ByteReader(data, kFileHeader, false));
  std::uint32_t len = 0;
  return size == header || (header < size && !frame_problem(data, size, header, &len));
}

VendorFile parse_xtf(const std::uint8_t* d, std::size_t n, const std::string& name) {
  if (n < kFileHeader || d[0] != kFileFormat)
    throw InputError::in_file(name,
                              "not an XTF file (no 1024-byte file header starting with "
                              "format byte 123)");
  VendorFile out;
  out.path = name;
  out.format = "xtf";
  out.bytes = n;
  XtfParser parser{out};
  std::size_t pos = parser.file_header(ByteReader(d, kFileHeader, false));
  out.version = out.installation["xtf.recording_program"];
  if (pos > n) {
    out.skipped.push_back({name, 0,
                           "file header of " + std::to_string(pos) +
                               " bytes (channel count) runs past the end of the file"});
    return out;
  }
  while (pos < n) {
    std::uint32_t len = 0;
    if (const char* why = frame_problem(d, n, pos, &len)) {
      std::size_t q = pos + 1;
      while (q < n && !plausible(d, n, q)) ++q;
      out.skipped.push_back({name, pos,
                             std::string(why) + "; skipped " + std::to_string(q - pos) +
                                 " bytes to the next valid packet"});
      pos = q;
      continue;
    }
    const ByteReader g(d + pos, len, false);
    try {
      parser.packet(g, pos);
    } catch (const RecordError& e) {
      out.skipped.push_back({name, pos, packet_name(g.u8(2)) + " packet: " + e.what()});
    }
    pos += len;
  }
  // Pings take their position from the 107 fixes interpolated at ping time (the ping
  // header holds the latest fix, not one at ping time); the header only if no fix.
  if (!out.fixes.empty())
    for (VendorPing& p : out.pings) p.has_position = false;
  return out;
}

}  // namespace slam
