#include "io/vendor.hpp"

#include <GeographicLib/Constants.hpp>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numeric>
#include <ostream>

#include "core/error.hpp"
#include "core/georef.hpp"
#include "core/progress.hpp"
#include "io/gsf.hpp"
#include "io/kmall.hpp"
#include "io/kongsberg_all.hpp"
#include "io/vendor_gates.hpp"
#include "io/xtf.hpp"

namespace slam {
namespace {

std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

/// Cheap magic test on the first bytes (the readers verify framing fully).
VendorFormat format_by_magic(const std::uint8_t* d, std::size_t n) {
  if (n >= 13 && std::memcmp(d, "\0\0\0\x0c\0\0\0\x01GSF-v", 13) == 0) return VendorFormat::kGsf;
  if (n >= 8 && d[4] == '#' && std::isupper(d[5]) && std::isupper(d[6]) && std::isupper(d[7]))
    return VendorFormat::kKmall;
  if (n >= 6 && d[4] == 0x02 && std::isalnum(d[5])) return VendorFormat::kKongsbergAll;
  // XTF: format byte 123, then the recording program's name (e.g. "QINSy", "HYPACK").
  if (n >= 3 && d[0] == 123 && std::isalpha(d[2])) return VendorFormat::kXtf;
  return VendorFormat::kUnknown;
}

VendorFormat format_by_extension(const std::filesystem::path& p) {
  const std::string e = lower_extension(p);
  if (e == ".all") return VendorFormat::kKongsbergAll;
  if (e == ".kmall") return VendorFormat::kKmall;
  if (e == ".gsf") return VendorFormat::kGsf;
  if (e == ".xtf") return VendorFormat::kXtf;
  return VendorFormat::kUnknown;
}

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& file, std::size_t limit) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError::in_file(file.string(), "cannot open");
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw InputError::in_file(file.string(), "cannot read the file size");
  std::vector<std::uint8_t> data(std::min<std::uintmax_t>(size, limit));
  in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size()));
  if (in.gcount() != static_cast<std::streamsize>(data.size()))
    throw InputError::in_file(file.string(), "read error");
  return data;
}

/// Linear interpolation in time, clamped at the ends. Precondition: v non-empty, sorted.
template <typename T, typename F>
double interp(const std::vector<T>& v, double t, F value) {
  if (t <= v.front().time) return value(v.front());
  if (t >= v.back().time) return value(v.back());
  const auto it =
      std::upper_bound(v.begin(), v.end(), t, [](double a, const T& s) { return a < s.time; });
  const T& b = *it;
  const T& a = *(it - 1);
  const double u = (t - a.time) / (b.time - a.time);
  return value(a) + u * (value(b) - value(a));
}

struct Projected {
  double time, x, y;
};

struct Item {
  Ping ping;
  NavSample nav;
  std::size_t file = 0;      ///< index in the merged files
  std::uint64_t offset = 0;  ///< [byte] of the ping's record in its file
};

/// Same ping logged in two files: time within 1 ms, position within 1 m, same beams with
/// soundings within 5 cm (docs/formats_vendor.md, "Georeferencing and merging").
bool same_ping(const Item& a, const Item& b) {
  constexpr double kTime = 1e-3, kPosition = 1.0, kSounding = 0.05;  // [s], [m], [m]
  if (std::abs(a.ping.time - b.ping.time) > kTime) return false;
  if (std::hypot(a.nav.x - b.nav.x, a.nav.y - b.nav.y) > kPosition) return false;
  const std::vector<Beam>&x = a.ping.beams, &y = b.ping.beams;
  if (x.size() != y.size()) return false;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i].beam != y[i].beam || !(std::abs(x[i].along - y[i].along) <= kSounding) ||
        !(std::abs(x[i].across - y[i].across) <= kSounding) ||
        !(std::abs(x[i].depth - y[i].depth) <= kSounding))
      return false;
  return true;
}

/// Drops from time-sorted `items` each ping that a ping of another file already kept repeats.
std::vector<Item> drop_repeated_pings(std::vector<Item> items, const std::vector<VendorFile>& files,
                                      DuplicatePingReport* report) {
  constexpr std::size_t kFirstShown = 5;
  std::vector<Item> kept;
  kept.reserve(items.size());
  for (Item& it : items) {
    const Item* repeated = nullptr;
    for (std::size_t j = kept.size(); j-- > 0 && kept[j].ping.time >= it.ping.time - 1e-3;)
      if (kept[j].file != it.file && same_ping(kept[j], it)) {
        repeated = &kept[j];
        break;
      }
    if (!repeated) {
      kept.push_back(std::move(it));
      continue;
    }
    if (report) {
      if (report->first.size() < kFirstShown)
        report->first.push_back(files[it.file].path + ": byte " + std::to_string(it.offset) +
                                " (ping " + std::to_string(it.ping.id) + ") repeats " +
                                files[repeated->file].path + ": byte " +
                                std::to_string(repeated->offset));
      ++report->dropped;
    }
  }
  return kept;
}

/// UTM projection in geo's zone; false for a position the zone cannot hold (polar, or a
/// damaged value), which is then dropped (a fix) or interpolated from the fixes (a ping).
bool project(const GeoReference& geo, double lat, double lon, Eigen::Vector2d* xy) {
  if (!(lat >= -80.0 && lat <= 84.0)) return false;
  try {
    *xy = latlon_to_local(geo, lat, lon);
  } catch (const GeographicLib::GeographicErr&) {
    return false;
  }
  return std::isfinite(xy->x()) && std::isfinite(xy->y());
}

/// Pings of one file with their navigation sample in geo's local frame.
void project_file(VendorFile& f, std::size_t index, const GeoReference& geo,
                  std::vector<Item>& items) {
  if (f.pings.empty()) return;
  std::vector<Projected> fixes;
  std::stable_sort(f.fixes.begin(), f.fixes.end(),
                   [](const GeoFix& a, const GeoFix& b) { return a.time < b.time; });
  const bool any_active =
      std::any_of(f.fixes.begin(), f.fixes.end(), [](const GeoFix& g) { return g.active; });
  for (const GeoFix& g : f.fixes) {
    if (any_active && !g.active) continue;
    if (!fixes.empty() && g.time <= fixes.back().time) continue;
    Eigen::Vector2d xy;
    if (project(geo, g.lat, g.lon, &xy)) fixes.push_back({g.time, xy.x(), xy.y()});
  }
  // GSF pings carry their own roll and pitch; the others take them from the attitude.
  const bool use_attitude = f.format != "gsf" && !f.attitude.empty();
  auto by_time = [](const AttitudeSample& a, const AttitudeSample& b) { return a.time < b.time; };
  if (use_attitude && !std::is_sorted(f.attitude.begin(), f.attitude.end(), by_time))
    std::stable_sort(f.attitude.begin(), f.attitude.end(), by_time);
  for (VendorPing& p : f.pings) {
    Item it;
    it.nav.time = p.time;
    Eigen::Vector2d xy;
    if (p.has_position && project(geo, p.lat, p.lon, &xy)) {
      it.nav.x = xy.x(), it.nav.y = xy.y();
    } else if (!fixes.empty()) {
      it.nav.x = interp(fixes, p.time, [](const Projected& q) { return q.x; });
      it.nav.y = interp(fixes, p.time, [](const Projected& q) { return q.y; });
    } else if (!f.fixes.empty() || p.has_position) {
      throw InputError::in_file(
          f.path, "positions cannot be projected into UTM zone " + std::to_string(geo.utm_zone) +
                      (geo.north ? "N" : "S") +
                      " (the survey's zone, set by its first position): read files that lie "
                      "far apart as separate surveys");
    } else {
      throw InputError::in_file(f.path, "has pings but no valid position to georeference them");
    }
    it.nav.heading_deg = p.heading_deg;
    it.nav.roll_deg = p.roll_deg, it.nav.pitch_deg = p.pitch_deg;
    if (use_attitude) {
      it.nav.roll_deg =
          interp(f.attitude, p.time, [](const AttitudeSample& a) { return a.roll_deg; });
      it.nav.pitch_deg =
          interp(f.attitude, p.time, [](const AttitudeSample& a) { return a.pitch_deg; });
    }
    it.file = index, it.offset = p.offset;
    it.ping.id = p.id;
    it.ping.time = p.time;
    it.ping.beams = std::move(p.beams);
    items.push_back(std::move(it));
  }
  f.pings.clear();
}

}  // namespace

VendorFormat vendor_format(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(file, ec)) {
    try {
      const auto head = read_bytes(file, 16);
      const VendorFormat m = format_by_magic(head.data(), head.size());
      if (m != VendorFormat::kUnknown) return m;
    } catch (const InputError&) {
    }
  }
  return format_by_extension(file);
}

bool is_vendor_file(const std::filesystem::path& file) {
  return vendor_format(file) != VendorFormat::kUnknown;
}

VendorFile read_vendor_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw InputError::in_file(file.string(), "not a readable file");
  const std::vector<std::uint8_t> data = read_bytes(file, SIZE_MAX);
  VendorFormat f = format_by_magic(data.data(), data.size());
  if (f == VendorFormat::kUnknown) f = format_by_extension(file);
  const std::string name = file.string();
  auto gated = [](VendorFile v) {
    gate_vendor_file(v);
    return v;
  };
  switch (f) {
    case VendorFormat::kKongsbergAll:
      return gated(parse_kongsberg_all(data.data(), data.size(), name));
    case VendorFormat::kKmall:
      return gated(parse_kmall(data.data(), data.size(), name));
    case VendorFormat::kGsf:
      return gated(parse_gsf(data.data(), data.size(), name));
    case VendorFormat::kXtf:
      return gated(parse_xtf(data.data(), data.size(), name));
    default:
      break;
  }
  throw InputError::in_file(name,
                            "not a Kongsberg .all/.kmall, GSF or XTF file (unrecognised "
                            "magic bytes and extension)");
}

std::string DuplicatePingReport::summary() const {
  if (dropped == 0) return "";
  std::string s = std::to_string(dropped) + " duplicate ping(s) across files dropped; first: ";
  for (std::size_t i = 0; i < first.size(); ++i) s += (i ? ", " : "") + first[i];
  return s;
}

Survey georeference_vendor_files(std::vector<VendorFile> files, const VendorReadOptions& options,
                                 DuplicatePingReport* duplicates) {
  auto start = [](const VendorFile& f) {
    double t = INFINITY;
    for (const VendorPing& p : f.pings) t = std::min(t, p.time);
    for (const GeoFix& g : f.fixes) t = std::min(t, g.time);
    return t;
  };
  std::stable_sort(files.begin(), files.end(),
                   [&](const VendorFile& a, const VendorFile& b) { return start(a) < start(b); });
  Survey s;
  s.name = files.empty() ? "" : std::filesystem::path(files.front().path).filename().string();
  if (files.size() > 1) s.name += " + " + std::to_string(files.size() - 1) + " more";
  // Origin: the first UTM-projectable position of the earliest file (pings, then active
  // fixes, then any fix).
  auto try_origin = [&](double lat, double lon) {
    if (!s.geo.valid && lat >= -80.0 && lat <= 84.0 && std::abs(lon) <= 180.0)
      s.geo = make_georeference(lat, lon, options.utm_zone);
  };
  for (const VendorFile& f : files) {
    for (const VendorPing& p : f.pings)
      if (p.has_position) try_origin(p.lat, p.lon);
    for (const GeoFix& g : f.fixes)
      if (g.active) try_origin(g.lat, g.lon);
    for (const GeoFix& g : f.fixes) try_origin(g.lat, g.lon);
  }
  if (!s.geo.valid) {
    for (const VendorFile& f : files)
      if (!f.pings.empty())
        throw InputError::in_file(f.path, "has pings but no valid position to georeference them");
  }
  std::vector<Item> items;
  for (std::size_t i = 0; i < files.size(); ++i) project_file(files[i], i, s.geo, items);
  std::stable_sort(items.begin(), items.end(),
                   [](const Item& a, const Item& b) { return a.ping.time < b.ping.time; });
  if (files.size() > 1) items = drop_repeated_pings(std::move(items), files, duplicates);
  long id_offset = 0, last_id = 0;
  for (Item& it : items) {
    // Ping numbers from several files or a counter wrap: keep them non-decreasing.
    if (!s.pings.empty() && it.ping.id + id_offset < last_id) id_offset = last_id - it.ping.id + 1;
    it.ping.id += id_offset;
    last_id = it.ping.id;
    if (s.nav.empty() || it.nav.time > s.nav.back().time) s.nav.push_back(it.nav);
    s.pings.push_back(std::move(it.ping));
  }
  return s;
}

Survey read_vendor_files(const std::vector<std::filesystem::path>& paths,
                         const VendorReadOptions& options, VendorReadReport* report) {
  if (paths.empty()) throw InputError("no vendor files given");
  std::vector<VendorFile> files;
  std::size_t total = 0, done = 0;
  std::error_code ec;
  for (const auto& p : paths) {
    const auto size = std::filesystem::file_size(p, ec);
    if (!ec) total += static_cast<std::size_t>(size);
  }
  Progress progress("reading " + std::to_string(paths.size()) + " vendor file(s)", total, "bytes");
  for (const auto& p : paths) {
    files.push_back(read_vendor_file(p));
    progress.set_done(done += static_cast<std::size_t>(files.back().bytes));
    const VendorFile& f = files.back();
    if (report) {
      VendorFileReport r;
      r.path = f.path, r.format = f.format, r.sonar = f.sonar, r.bytes = f.bytes;
      r.records = f.records;
      for (const auto& [type, n] : f.records) r.records_read += n;
      r.pings = static_cast<long>(f.pings.size());
      r.fixes = static_cast<long>(f.fixes.size());
      r.attitude_samples = static_cast<long>(f.attitude.size());
      r.gates = f.gates;
      report->files.push_back(std::move(r));
      report->skipped.insert(report->skipped.end(), f.skipped.begin(), f.skipped.end());
    }
  }
  return georeference_vendor_files(std::move(files), options,
                                   report ? &report->duplicates : nullptr);
}

std::vector<std::filesystem::path> vendor_files_in(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.is_regular_file() && format_by_extension(e.path()) != VendorFormat::kUnknown)
      out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

Survey load_vendor_survey(const std::filesystem::path& path, const VendorReadOptions& options,
                          std::ostream* log) {
  std::vector<std::filesystem::path> files;
  if (std::filesystem::is_directory(path))
    files = vendor_files_in(path);
  else if (is_vendor_file(path))
    files = {path};
  if (files.empty())
    throw InputError::in_file(path.string(),
                              "neither a Kongsberg .all/.kmall, GSF or XTF file nor "
                              "a directory holding such files");
  VendorReadReport report;
  Survey s = read_vendor_files(files, options, &report);
  if (log) {
    for (const SkippedRecord& r : report.skipped)
      *log << "warning: " << r.file << ": byte " << r.offset << ": " << r.why << " (skipped)\n";
    for (const VendorFileReport& f : report.files)
      if (f.gates.total() > 0) *log << "warning: " << f.gates.summary() << "\n";
    if (report.duplicates.dropped > 0) *log << "warning: " << report.duplicates.summary() << "\n";
  }
  return s;
}

Survey read_vendor_files(const std::vector<std::filesystem::path>& files,
                         VendorReadReport* report) {
  return read_vendor_files(files, VendorReadOptions{}, report);
}

}  // namespace slam
