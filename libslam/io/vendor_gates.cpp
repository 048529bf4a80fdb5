#include "io/vendor_gates.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace slam {
namespace {

using L = PlausibilityLimits;

bool plausible_time(double t) { return t >= L::kMinTime && t <= L::kMaxTime; }
bool plausible_latlon(double lat, double lon) {
  return std::abs(lat) <= 90 && std::abs(lon) <= 180;  // false for NaN
}
std::string at_byte(std::uint64_t offset) { return "byte " + std::to_string(offset); }

bool same_beams(const std::vector<Beam>& a, const std::vector<Beam>& b) {
  auto same = [](const Beam& x, const Beam& y) {
    return x.beam == y.beam && x.along == y.along && x.across == y.across && x.depth == y.depth &&
           x.flag == y.flag;
  };
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), same);
}

const char* ping_problem(const VendorPing& p, double t_first, double t_last) {
  if (!plausible_time(p.time)) return "ping time before 1980 or after 2100";
  if (p.time < t_first || p.time > t_last)
    return "ping time outside the span of the position fixes";
  if (!(p.tx_depth_m >= L::kMinDepth && p.tx_depth_m <= L::kMaxDepth))
    return "transducer depth out of range";
  if (!(std::abs(p.depth_offset_m) <= L::kMaxDepth)) return "depth offset out of range";
  if (p.has_sound_speed &&
      !(p.sound_speed >= L::kMinSoundSpeed && p.sound_speed <= L::kMaxSoundSpeed))
    return "sound speed at the transducer outside 1400-1600 m/s";
  if (!(std::abs(p.heading_deg) <= 720)) return "ping heading not finite or out of range";
  if (!(std::abs(p.roll_deg) <= 180) || !(std::abs(p.pitch_deg) <= 180))
    return "ping attitude not finite or out of range";
  return nullptr;
}

}  // namespace

void gate_vendor_file(VendorFile& f) {
  GateReport& g = f.gates;
  g.file = f.path;
  // Position fixes and attitude samples, with the offset of their record (GSF: the ping's).
  auto bad_fix = [](const GeoFix& x) {
    return !plausible_time(x.time) || !plausible_latlon(x.lat, x.lon);
  };
  for (const GeoFix& x : f.fixes)
    if (bad_fix(x)) g.add("position fix time or coordinates out of range", at_byte(x.offset));
  f.fixes.erase(std::remove_if(f.fixes.begin(), f.fixes.end(), bad_fix), f.fixes.end());
  auto bad_att = [](const AttitudeSample& a) {
    return !plausible_time(a.time) || !(std::abs(a.roll_deg) <= 180) ||
           !(std::abs(a.pitch_deg) <= 180) || !(std::abs(a.heave_m) <= 100) ||
           !(std::abs(a.heading_deg) <= 720);
  };
  for (const AttitudeSample& a : f.attitude)
    if (bad_att(a)) g.add("attitude sample out of range", at_byte(a.offset));
  f.attitude.erase(std::remove_if(f.attitude.begin(), f.attitude.end(), bad_att), f.attitude.end());

  // Ping times must fall within the span of the file's separate position fixes (GSF pings
  // carry their own position; their fixes are the pings).
  double t_first = -INFINITY, t_last = INFINITY;
  if (f.format != "gsf" && f.fixes.size() >= 2) {
    const auto [lo, hi] =
        std::minmax_element(f.fixes.begin(), f.fixes.end(),
                            [](const GeoFix& a, const GeoFix& b) { return a.time < b.time; });
    t_first = lo->time - L::kSpanMargin, t_last = hi->time + L::kSpanMargin;
  }
  // A repeat is the same number, time and soundings: dual-head / dual-swath systems give two
  // records of one ping number and time with different soundings, and both are kept.
  std::multimap<std::pair<long, double>, std::size_t> seen;  // -> index in kept
  std::vector<VendorPing> kept;
  kept.reserve(f.pings.size());
  for (VendorPing& p : f.pings) {
    if (const char* why = ping_problem(p, t_first, t_last)) {
      g.add(why, at_byte(p.offset));
      continue;
    }
    if (p.has_position && !plausible_latlon(p.lat, p.lon)) {
      g.add("ping position out of range", at_byte(p.offset));
      p.has_position = false;  // interpolated from the fixes instead
    }
    std::vector<Beam>& beams = p.beams;
    std::size_t w = 0;
    for (std::size_t i = 0; i < beams.size(); ++i) {
      if (const char* why = beam_problem(beams[i])) {
        g.add(why, at_byte(p.offset) + " (ping " + std::to_string(p.id) + ", beam " +
                       std::to_string(beams[i].beam) + ")");
        continue;
      }
      beams[w++] = beams[i];
    }
    beams.resize(w);
    const auto key = std::make_pair(p.id, p.time);
    const auto [lo, hi] = seen.equal_range(key);
    if (std::any_of(lo, hi,
                    [&](const auto& e) { return same_beams(kept[e.second].beams, beams); })) {
      g.add("duplicate ping (same number, time and soundings)", at_byte(p.offset));
      continue;
    }
    seen.emplace(key, kept.size());
    kept.push_back(std::move(p));
  }
  f.pings = std::move(kept);
}

}  // namespace slam
