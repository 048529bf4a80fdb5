#include "io/kmall.hpp"

#include <cmath>

#include "core/error.hpp"
#include "io/byte_reader.hpp"
#include "io/install_text.hpp"

namespace slam {
namespace {

constexpr std::size_t kHeader = 20;  // numBytesDgm, type[4], version, system, sounder, time

bool printable_type(const std::uint8_t* t) {
  if (t[0] != '#') return false;
  for (int i = 1; i < 4; ++i)
    if (t[i] < 'A' || t[i] > 'Z') return false;
  return true;
}

/// Why a datagram cannot start at `pos`, or nullptr if it is well framed.
const char* frame_problem(const std::uint8_t* d, std::size_t n, std::size_t pos,
                          std::uint32_t* length) {
  if (n < 4 || pos > n - 4) return "truncated length field";
  const ByteReader head(d + pos, n - pos, false);
  const std::uint32_t len = head.u32(0);
  if (len < kHeader + 4) return "datagram length too small";
  if (len > n - pos) return "datagram length runs past the end of the file";
  if (!printable_type(d + pos + 4)) return "missing '#' datagram type";
  if (head.u32(len - 4) != len) return "trailing length does not match";
  *length = len;
  return nullptr;
}

/// Datagram versions (header byte 8) whose layout the reader knows: KMALL format revisions F
/// to I (#MRZ 0 to 3). The other types are counted, not read, whatever their version.
struct KnownVersions {
  const char* type;
  int first, last;
};
constexpr KnownVersions kKnownVersions[] = {{"#MRZ", 0, 3}, {"#SPO", 0, 0}, {"#SKM", 0, 1},
                                            {"#IIP", 0, 0}, {"#IOP", 0, 0}, {"#SVP", 0, 1}};

/// "#MRZ datagram version 99 not known (read: 0 to 3)" for a read type of an unknown
/// version, else "".
std::string unknown_version(const std::string& type, int version) {
  for (const KnownVersions& k : kKnownVersions)
    if (type == k.type && (version < k.first || version > k.last))
      return type + " datagram version " + std::to_string(version) +
             " not known (read: " + std::to_string(k.first) +
             (k.last > k.first ? " to " + std::to_string(k.last) : "") + ")";
  return "";
}

double header_time(const ByteReader& g) {
  const std::uint32_t ns = g.u32(16);
  if (ns >= 1000000000u) throw RecordError("nanoseconds out of range");
  return g.u32(12) + ns * 1e-9;
}

struct KmallParser {
  VendorFile& out;
  std::vector<std::uint8_t> split;  // MRZ partitions gathered so far
  std::uint16_t split_next = 0, split_total = 0;
  std::size_t split_offset = 0;
  double split_time = 0;
  long ping_wraps = 0;
  int last_ping_cnt = -1;

  void mrz(const ByteReader& g, std::size_t pos) {
    const std::uint16_t total = g.u16(kHeader), part = g.u16(kHeader + 2);
    const std::size_t body = kHeader + 4, body_end = g.size() - 4;
    if (total == 0 || part == 0 || part > total) throw RecordError("invalid partition numbers");
    if (total == 1) return mrz_body(g, g.sub(body, body_end - body), pos);
    if (part == 1) {
      if (split_total)
        out.skipped.push_back({out.path, split_offset,
                               "#MRZ ping incomplete: "
                               "partition " +
                                   std::to_string(split_next) + " missing"});
      split.assign(g.data() + body, g.data() + body_end);
      split_total = total, split_next = 2, split_offset = pos, split_time = header_time(g);
      return;
    }
    if (!split_total || part != split_next || total != split_total ||
        header_time(g) != split_time) {
      split_total = 0;
      throw RecordError("partition " + std::to_string(part) + "/" + std::to_string(total) +
                        " without its predecessors");
    }
    split.insert(split.end(), g.data() + body, g.data() + body_end);
    if (++split_next <= total) return;
    split_total = 0;
    mrz_body(g, ByteReader(split.data(), split.size(), false), split_offset);
  }

  /// cmnPart, pingInfo, sectors, rxInfo, extra classes, soundings.
  void mrz_body(const ByteReader& g, const ByteReader& m, std::size_t offset) {
    VendorPing p;
    p.offset = offset;
    p.time = header_time(g);
    const std::size_t info = m.u16(0);
    const int cnt = m.u16(2);
    if (last_ping_cnt >= 0 && cnt < last_ping_cnt && last_ping_cnt - cnt > 32768) ++ping_wraps;
    last_ping_cnt = cnt;
    p.id = ping_wraps * 65536 + cnt;
    const std::size_t info_len = m.u16(info);
    if (info_len < 144) throw RecordError("pingInfo too short");
    p.heading_deg = m.f32(info + 96);
    p.has_sound_speed = true;
    p.sound_speed = m.f32(info + 100);  // soundSpeedAtTxDepth_mPerSec
    p.tx_depth_m = m.f32(info + 104);
    const double z_water = m.f32(info + 108);
    p.depth_offset_m = -z_water;
    const double lat = m.f64(info + 124), lon = m.f64(info + 132);
    p.has_position =
        std::isfinite(lat) && std::isfinite(lon) && std::abs(lat) <= 90 && std::abs(lon) <= 180;
    p.lat = lat, p.lon = lon;
    if (!std::isfinite(p.heading_deg) || !std::isfinite(z_water))
      throw RecordError("heading or water level is not finite");
    const std::size_t sectors = info + info_len;
    const std::size_t rx = sectors + std::size_t{m.u16(info + 92)} * m.u16(info + 94);
    const std::size_t rx_len = m.u16(rx), n_main = m.u16(rx + 2), per = m.u16(rx + 6);
    const std::size_t n_extra = m.u16(rx + 26), classes = m.u16(rx + 28),
                      per_class = m.u16(rx + 30);
    if (rx_len < 32) throw RecordError("rxInfo too short");
    if (per < 108) throw RecordError("sounding struct too short");
    const std::size_t snd = rx + rx_len + classes * per_class;
    m.require(snd, (n_main + n_extra) * per, "soundings");
    if (n_main == 0) throw RecordError("ping with no soundings");
    p.beams.resize(n_main);
    for (std::size_t i = 0; i < n_main; ++i) {
      const std::size_t o = snd + i * per;
      Beam& b = p.beams[i];
      b.beam = m.u16(o);
      const std::uint8_t type = m.u8(o + 3), method = m.u8(o + 4);
      b.flag = (type == 2 || method == 0) ? 1 : 0;  // rejected, or no valid detection
      b.depth = static_cast<float>(m.f32(o + 96) - z_water);
      b.across = m.f32(o + 100);
      b.along = m.f32(o + 104);
      // The sonar's detection uncertainty (1 sigma, from its quality factor), where given.
      const float sv = m.f32(o + 20), sh = m.f32(o + 24);
      if (std::isfinite(sv) && std::isfinite(sh) && sv > 0 && sh >= 0)
        b.sigma_vertical = sv, b.sigma_horizontal = sh;
      if (!std::isfinite(b.depth) || !std::isfinite(b.across) || !std::isfinite(b.along))
        b.flag = 2, b.depth = b.across = b.along = 0;
    }
    out.pings.push_back(std::move(p));
  }

  void spo(const ByteReader& g, std::size_t pos) {
    const std::size_t data = kHeader + g.u16(kHeader);
    const double lat = g.f64(data + 12), lon = g.f64(data + 20);
    if (!(std::abs(lat) <= 90 && std::abs(lon) <= 180)) throw RecordError("position out of range");
    out.fixes.push_back({header_time(g), lat, lon, true, pos});
  }

  void skm(const ByteReader& g, std::size_t pos) {
    const std::size_t info = kHeader, n = g.u16(info + 6), per = g.u16(info + 8);
    const std::size_t samples = info + g.u16(info);
    if (per < 56) throw RecordError("attitude sample too short");
    g.require(samples, n * per, "attitude samples");
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t o = samples + i * per;
      if (g.text(o, 4) != "#KMB") throw RecordError("attitude sample without #KMB tag");
      AttitudeSample a;
      a.time = g.u32(o + 8) + g.u32(o + 12) * 1e-9;
      a.roll_deg = g.f32(o + 40);
      a.pitch_deg = g.f32(o + 44);
      a.heading_deg = g.f32(o + 48);
      a.heave_m = -g.f32(o + 52);  // KMB heave is positive down
      a.offset = pos;
      out.attitude.push_back(a);
    }
  }

  void text(const ByteReader& g, bool install) {
    const std::size_t start = kHeader + 6, end = g.size() - 4;
    if (end < start) throw RecordError("text datagram too short");
    if (install && out.installation.empty())
      parse_install_text(g.text(start, end - start), &out.installation);
  }

  void datagram(const ByteReader& g, std::size_t pos) {
    const std::string type = g.text(4, 4);
    if (out.sonar.empty() && g.u16(10) > 0) out.sonar = "EM" + std::to_string(g.u16(10));
    header_time(g);
    const std::string unknown = unknown_version(type, g.u8(8));
    if (!unknown.empty()) {  // layout not known: counted with its offset, never read
      out.gates.add(unknown, "byte " + std::to_string(pos));
      return;
    }
    if (type == "#MRZ")
      mrz(g, pos);
    else if (type == "#SPO")
      spo(g, pos);
    else if (type == "#SKM")
      skm(g, pos);
    else if (type == "#IIP")
      text(g, true);
    else if (type == "#IOP")
      text(g, false);
    else if (type == "#SVP")
      g.require(kHeader, 28 + std::size_t{g.u16(kHeader + 2)} * 20, "SVP");
    if (type == "#SVP") ++out.svp_profiles;
    ++out.records[type.substr(1)];
  }
};

}  // namespace

bool looks_like_kmall(const std::uint8_t* data, std::size_t size) {
  std::uint32_t len;
  return !frame_problem(data, size, 0, &len);
}

VendorFile parse_kmall(const std::uint8_t* d, std::size_t n, const std::string& name) {
  VendorFile out;
  out.path = name;
  out.format = "kmall";
  out.bytes = n;
  std::uint32_t len = 0;
  std::size_t pos = 0;
  const std::size_t probe = std::min<std::size_t>(n, 1u << 20);
  while (pos < probe && frame_problem(d, n, pos, &len)) ++pos;
  if (pos >= probe)
    throw InputError::in_file(name, "not a Kongsberg .kmall file (no valid datagram in the first " +
                                        std::to_string(probe) + " bytes)");
  if (pos > 0) out.skipped.push_back({name, 0, "unframed bytes before the first datagram"});
  KmallParser parser{out, {}};
  while (pos < n) {
    if (const char* why = frame_problem(d, n, pos, &len)) {
      std::size_t q = pos + 1;
      while (q < n && frame_problem(d, n, q, &len)) ++q;
      out.skipped.push_back({name, pos,
                             std::string(why) + "; skipped " + std::to_string(q - pos) +
                                 " bytes to the next valid datagram"});
      pos = q;
      continue;
    }
    try {
      parser.datagram(ByteReader(d + pos, len, false), pos);
    } catch (const RecordError& e) {
      out.skipped.push_back(
          {name, pos, ByteReader(d + pos, len, false).text(4, 4) + " datagram: " + e.what()});
    }
    pos += len;
  }
  if (parser.split_total)
    out.skipped.push_back({name, parser.split_offset, "#MRZ ping incomplete at end of file"});
  return out;
}

}  // namespace slam
