#include "io/gsf.hpp"

#include <array>
#include <cmath>
#include <cstdlib>

#include "core/error.hpp"
#include "io/byte_reader.hpp"

namespace slam {
namespace {

enum GsfRecord : std::uint32_t {
  kHeader = 1,
  kPing = 2,
  kSvp = 3,
  kProcessing = 4,
  kSensor = 5,
  kComment = 6,
  kHistory = 7,
  kNavError = 8,
  kSummary = 9,
  kSingleBeam = 10,
  kHvNavError = 11,
  kAttitude = 12,
  kLastId = 12
};
enum GsfArray : int {
  kDepth = 1,
  kAcross = 2,
  kAlong = 3,
  kBeamFlags = 16,
  kScaleFactors = 100,
  kEm4Specific = 134
};
constexpr std::uint32_t kMaxRecord = 64u << 20;           // no real GSF record comes near this
constexpr int kFirstKnownMajor = 1, kLastKnownMajor = 3;  // GSF-v01.xx .. GSF-v03.xx

/// Kongsberg sensor-specific subrecords (EM3: EM3000, EM1002, EM300, EM120, EM3002(D),
/// EM3000D, EM121A SIS, EM2000; EM4: EM710, EM302, EM122, EM2040). Both start with the model
/// number, ping counter and serial number (u16 each), then the surface sound speed
/// (u16, 0.1 m/s; 0 where the writer left the subrecord empty).
bool kongsberg_specific(int id) {
  return (id >= 118 && id <= 120) || (id >= 128 && id <= 135) || id == 139 || id == 149;
}

std::string record_name(std::uint32_t id) {
  static const char* names[] = {"",
                                "Header",
                                "SwathBathymetryPing",
                                "SoundVelocityProfile",
                                "ProcessingParameters",
                                "SensorParameters",
                                "Comment",
                                "History",
                                "NavigationError",
                                "SwathBathySummary",
                                "SingleBeamPing",
                                "HvNavigationError",
                                "Attitude"};
  return id >= 1 && id <= kLastId ? names[id] : "record " + std::to_string(id);
}

struct Frame {
  std::uint32_t id = 0, size = 0;
  bool checksum = false;
  std::size_t header = 8;
};

/// Why a record cannot start at `pos`, or nullptr if its header is plausible.
const char* frame_problem(const std::uint8_t* d, std::size_t n, std::size_t pos, Frame* f) {
  if (n < 8 || pos > n - 8) return "truncated record header";
  const ByteReader h(d + pos, n - pos, true);
  f->size = h.u32(0);
  const std::uint32_t word = h.u32(4);
  f->checksum = word & 0x80000000u;
  f->id = word & 0x003FFFFFu;
  f->header = f->checksum ? 12 : 8;
  if (word & 0x7FC00000u) return "reserved bits of the record id are set";
  if (f->id < 1 || f->id > kLastId) return "unknown record id";
  if (f->size > kMaxRecord) return "absurd record size";
  if (f->size > n - pos || f->header > n - pos - f->size)
    return "record size runs past the end of the file";
  return nullptr;
}

/// Resynchronisation accepts a position only if the two records after it are plausible
/// too (or the file ends): GSF has no sync marker, so one plausible header is not enough.
bool plausible_pair(const std::uint8_t* d, std::size_t n, std::size_t pos) {
  for (int k = 0; k < 3 && pos != n; ++k) {
    Frame f;
    if (frame_problem(d, n, pos, &f)) return false;
    pos += f.header + f.size;
  }
  return true;
}

struct Scale {
  double multiplier = 0, offset = 0;
};

struct GsfParser {
  explicit GsfParser(VendorFile& file) : out(file) {}
  VendorFile& out;
  std::array<Scale, 256> scale{};  // by array subrecord id; persists from ping to ping
  std::size_t ping_header = 56;    // v3 ping header; v1/v2 files lack height/separation
  std::size_t pos = 0;             // of the record being parsed
  std::array<long, kLastId + 1> counts{};
  std::string unknown_version;  // set by a HEADER of a version whose layout is not known

  void header(const ByteReader& r) {
    out.version = r.text(0, r.size());
    if (out.version.rfind("GSF-v", 0) != 0) throw RecordError("HEADER without GSF-v version");
    const int major = std::atoi(out.version.c_str() + 5);
    if (major < kFirstKnownMajor || major > kLastKnownMajor) {
      unknown_version = "GSF version '" + out.version + "' not known (read: v01 to v03)";
      out.gates.add(unknown_version, "byte " + std::to_string(pos));
      return;
    }
    unknown_version.clear();
    ping_header = major >= 3 ? 56 : 42;
  }

  /// Array subrecord -> values in metres (or raw flags), using the current scale factors.
  std::vector<double> array(const ByteReader& s, int id, std::size_t beams, bool is_signed) {
    const std::size_t per = beams ? s.size() / beams : 0;
    if ((per != 1 && per != 2 && per != 4) || s.size() - per * beams >= 4)
      throw RecordError("array subrecord " + std::to_string(id) + " of " +
                        std::to_string(s.size()) + " bytes does not hold " + std::to_string(beams) +
                        " beams");
    const bool scaled = id != kBeamFlags;
    if (scaled && scale[id].multiplier == 0)
      throw RecordError("array subrecord " + std::to_string(id) + " without a scale factor");
    std::vector<double> v(beams);
    for (std::size_t i = 0; i < beams; ++i) {
      double raw;  // (each branch converts on its own: no common unsigned type)
      if (per == 1)
        raw = is_signed ? static_cast<double>(s.i8(i)) : static_cast<double>(s.u8(i));
      else if (per == 2)
        raw = is_signed ? static_cast<double>(s.i16(2 * i)) : static_cast<double>(s.u16(2 * i));
      else
        raw = is_signed ? static_cast<double>(s.i32(4 * i)) : static_cast<double>(s.u32(4 * i));
      v[i] = scaled ? raw / scale[id].multiplier - scale[id].offset : raw;
    }
    return v;
  }

  void scale_factors(const ByteReader& s) {
    const std::int32_t n = s.i32(0);
    if (n < 0 || n > 255) throw RecordError("absurd number of scale factors");
    s.require(4, 12 * static_cast<std::size_t>(n), "scale factors");
    for (std::int32_t i = 0; i < n; ++i) {
      const std::size_t o = 4 + 12 * i;
      const int id = s.u32(o) >> 24;
      const std::int32_t mult = s.i32(o + 4);
      if (mult <= 0) throw RecordError("scale factor multiplier " + std::to_string(mult));
      scale[id] = {static_cast<double>(mult), static_cast<double>(s.i32(o + 8))};
    }
  }

  void ping(const ByteReader& r) {
    VendorPing p;
    p.offset = pos;
    p.id = static_cast<long>(out.pings.size());  // GSF pings carry no ping number
    const std::int32_t sec = r.i32(0), nsec = r.i32(4);
    if (sec < 0 || nsec < 0 || nsec >= 1000000000) throw RecordError("invalid ping time");
    p.time = sec + nsec * 1e-9;
    p.lon = r.i32(8) * 1e-7;  // GSF stores longitude first
    p.lat = r.i32(12) * 1e-7;
    p.has_position = std::abs(p.lat) <= 90 && std::abs(p.lon) <= 180;
    if (!p.has_position) throw RecordError("ping position out of range");
    const int beams = r.i16(16);
    if (beams <= 0) throw RecordError("ping with " + std::to_string(beams) + " beams");
    p.heading_deg = r.u16(30) * 0.01;
    p.pitch_deg = r.i16(32) * 0.01;
    p.roll_deg = r.i16(34) * 0.01;
    std::vector<double> depth, across, along, flags;
    for (std::size_t o = ping_header; o + 4 <= r.size();) {
      const std::uint32_t w = r.u32(o);
      const int id = w >> 24;
      const std::size_t size = w & 0xFFFFFFu;
      if (!r.has(o + 4, size)) {
        // Some writers size the trailing intensity/sensor subrecords loosely; only the
        // arrays read here must fit.
        if (id == kScaleFactors || id == kDepth || id == kAcross || id == kAlong ||
            id == kBeamFlags)
          throw RecordError("subrecord " + std::to_string(id) + " runs past the record end");
        break;
      }
      const ByteReader s = r.sub(o + 4, size);
      if (kongsberg_specific(id) && size >= 8) {
        const int model = s.u16(0);
        if (id == kEm4Specific && out.sonar.empty() && model >= 100 && model <= 9999)
          out.sonar = "EM" + std::to_string(model);
        if (const std::uint16_t c = s.u16(6); c != 0)
          p.has_sound_speed = true, p.sound_speed = c * 0.1;
      }
      if (id == kScaleFactors)
        scale_factors(s);
      else if (id == kDepth)
        depth = array(s, id, beams, false);
      else if (id == kAcross)
        across = array(s, id, beams, true);
      else if (id == kAlong)
        along = array(s, id, beams, true);
      else if (id == kBeamFlags)
        flags = array(s, id, beams, false);
      o += 4 + size;
      if (w == 0) break;  // padding at the end of the record
    }
    if (depth.empty() || across.empty()) throw RecordError("ping without depth or across-track");
    p.beams.resize(beams);
    for (int i = 0; i < beams; ++i) {
      Beam& b = p.beams[i];
      b.beam = i;
      b.depth = static_cast<float>(depth[i]);
      b.across = static_cast<float>(across[i]);
      b.along = along.empty() ? 0.f : static_cast<float>(along[i]);
      // Beam flag bit 0: ignore this beam. The other bits only say why.
      b.flag = flags.empty() ? 0 : (static_cast<int>(flags[i]) & 1);
    }
    out.fixes.push_back({p.time, p.lat, p.lon, true, pos});
    out.pings.push_back(std::move(p));
  }

  void attitude(const ByteReader& r) {
    const double t0 = r.i32(0) + r.i32(4) * 1e-9;
    const int n = r.i16(8);
    if (n < 0) throw RecordError("negative attitude count");
    r.require(10, 10 * static_cast<std::size_t>(n), "attitude measurements");
    for (int i = 0; i < n; ++i) {
      const std::size_t o = 10 + 10 * i;
      AttitudeSample a;
      a.time = t0 + r.i16(o) * 1e-3;
      a.pitch_deg = r.i16(o + 2) * 0.01;
      a.roll_deg = r.i16(o + 4) * 0.01;
      a.heave_m = r.i16(o + 6) * 0.01;
      a.heading_deg = r.u16(o + 8) * 0.01;
      a.offset = pos;
      out.attitude.push_back(a);
    }
  }

  void processing(const ByteReader& r) {
    const int n = r.i16(8);
    std::size_t o = 10;
    for (int i = 0; i < n; ++i) {
      const std::size_t len = r.u16(o);
      const std::string text = r.text(o + 2, len);
      const std::size_t eq = text.find('=');
      if (eq != std::string::npos)
        out.installation.emplace(text.substr(0, eq), text.substr(eq + 1));
      o += 2 + len;
    }
  }

  void record(std::uint32_t id, const ByteReader& r) {
    if (!unknown_version.empty() && (id == kPing || id == kAttitude)) {
      // The layout of this version's records is not known: counted, never read.
      out.gates.add(record_name(id) + " record of an unknown GSF version",
                    "byte " + std::to_string(pos));
      return;
    }
    switch (id) {
      case kHeader:
        header(r);
        break;
      case kPing:
        ping(r);
        break;
      case kAttitude:
        attitude(r);
        break;
      case kProcessing:
        processing(r);
        break;
      case kSvp:
        r.require(28, 8 * static_cast<std::size_t>(std::max(0, r.i32(24))), "SVP");
        ++out.svp_profiles;
        break;
      default:
        break;
    }
    ++counts[id];  // names are attached once at the end: this loop is the hot path
  }
};

}  // namespace

bool looks_like_gsf(const std::uint8_t* data, std::size_t size) {
  Frame f;
  return !frame_problem(data, size, 0, &f) && f.id == kHeader && f.size >= 5 &&
         std::string(reinterpret_cast<const char*>(data) + f.header, 5) == "GSF-v";
}

VendorFile parse_gsf(const std::uint8_t* d, std::size_t n, const std::string& name) {
  if (!looks_like_gsf(d, n))
    throw InputError::in_file(name, "not a GSF file (no HEADER record with \"GSF-v\" at byte 0)");
  VendorFile out;
  out.path = name;
  out.format = "gsf";
  out.bytes = n;
  GsfParser parser(out);
  std::size_t pos = 0;
  while (pos < n) {
    Frame f;
    if (const char* why = frame_problem(d, n, pos, &f)) {
      std::size_t q = pos + 1;
      while (q < n && !plausible_pair(d, n, q)) ++q;
      out.skipped.push_back({name, pos,
                             std::string(why) + "; skipped " + std::to_string(q - pos) +
                                 " bytes to the next plausible record"});
      pos = q;
      continue;
    }
    const ByteReader r(d + pos + f.header, f.size, true);
    try {
      if (f.checksum) {
        std::uint32_t sum = 0;
        for (std::size_t i = 0; i < f.size; ++i) sum += r.data()[i];
        if (sum != ByteReader(d + pos + 8, 4, true).u32(0)) throw RecordError("checksum mismatch");
      }
      parser.pos = pos;
      parser.record(f.id, r);
    } catch (const RecordError& e) {
      out.skipped.push_back({name, pos, record_name(f.id) + " record: " + e.what()});
    }
    pos += f.header + f.size;
  }
  for (std::uint32_t id = 1; id <= kLastId; ++id)
    if (parser.counts[id]) out.records[record_name(id)] = parser.counts[id];
  return out;
}

}  // namespace slam
