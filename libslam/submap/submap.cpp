#include "submap/submap.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/pose.hpp"

namespace slam {
namespace {

double heading_diff(double a, double b) {
  double d = std::fmod(a - b + 540.0, 360.0) - 180.0;
  return std::abs(d);
}

}  // namespace

std::vector<SubmapSpan> split_into_submaps(const Survey& survey, const std::vector<NavSample>& nav,
                                           const SubmapConfig& c) {
  std::vector<SubmapSpan> spans;
  const std::size_t n = survey.pings.size();
  if (n == 0) return spans;
  std::vector<NavSample> at(n);
  for (std::size_t i = 0; i < n; ++i) at[i] = interpolate_nav(nav, survey.pings[i].time);

  // 1. Break points: gaps, turns (relative to the piece's first heading), caps.
  std::vector<std::pair<std::size_t, std::size_t>> pieces;  // inclusive ranges
  std::size_t start = 0;
  double length = 0;
  for (std::size_t i = 1; i <= n; ++i) {
    bool cut = i == n;
    if (!cut) {
      const double step = std::hypot(at[i].x - at[i - 1].x, at[i].y - at[i - 1].y);
      cut = survey.pings[i].time - survey.pings[i - 1].time > c.max_time_gap;
      if (c.split == SubmapSplit::kTurns)
        cut |= heading_diff(at[i].heading_deg, at[start].heading_deg) > c.turn_threshold;
      if (c.split == SubmapSplit::kPings) cut |= static_cast<int>(i - start) >= c.max_pings;
      if (c.split == SubmapSplit::kLength) cut |= length + step > c.max_length;
      if (!cut) length += step;
    }
    if (cut) {
      pieces.emplace_back(start, i - 1);
      start = i;
      length = 0;
    }
  }
  // 2. For "turns": split long straight pieces into equal parts no longer than max_length.
  auto track = [&](std::size_t a, std::size_t b) {
    double L = 0;
    for (std::size_t k = a + 1; k <= b; ++k)
      L += std::hypot(at[k].x - at[k - 1].x, at[k].y - at[k - 1].y);
    return L;
  };
  std::vector<std::pair<std::size_t, std::size_t>> parts;
  for (const auto& [a, b] : pieces) {
    const double L = track(a, b);
    const int k = c.split == SubmapSplit::kTurns
                      ? std::max({1, static_cast<int>(std::ceil(L / c.max_length - 1e-9)),
                                  static_cast<int>(std::ceil((b - a + 1.0) / c.max_pings - 1e-9))})
                      : 1;
    std::size_t s = a;
    // Equal division by track length.
    std::vector<std::size_t> cuts;
    double acc = 0;
    int next = 1;
    for (std::size_t q = a + 1; q <= b && next < k; ++q) {
      acc += std::hypot(at[q].x - at[q - 1].x, at[q].y - at[q - 1].y);
      if (acc >= L * next / k) cuts.push_back(q), ++next;
    }
    for (std::size_t cidx : cuts) parts.emplace_back(s, cidx - 1), s = cidx;
    parts.emplace_back(s, b);
  }
  // 3. Merge pieces shorter than min_length into their predecessor (when contiguous).
  for (const auto& [a, b] : parts) {
    const double L = track(a, b);
    const bool contiguous = !spans.empty() && spans.back().last_ping + 1 == a &&
                            survey.pings[a].time - survey.pings[a - 1].time <= c.max_time_gap;
    if (L < c.min_length && contiguous) {
      spans.back().last_ping = b;
      spans.back().track_length += L;
      continue;
    }
    SubmapSpan sp;
    sp.first_ping = a;
    sp.last_ping = b;
    sp.track_length = L;
    spans.push_back(sp);
  }
  for (std::size_t i = 0; i < spans.size(); ++i) {
    spans[i].id = static_cast<int>(i);
    spans[i].anchor_ping = (spans[i].first_ping + spans[i].last_ping) / 2;
  }
  return spans;
}

Submap make_submap(const Survey& survey, const SubmapSpan& span, const std::vector<NavSample>& nav,
                   const std::function<bool(const Beam&)>& use_beam) {
  Submap m;
  m.span = span;
  m.anchor_time = survey.pings[span.anchor_ping].time;
  m.T_world_submap = vehicle_pose(interpolate_nav(nav, m.anchor_time));
  const Eigen::Isometry3d T_submap_world = m.T_world_submap.inverse();
  std::size_t beams = 0;  // reserved up front: no growth copies, no capacity to spare
  for (std::size_t i = span.first_ping; i <= span.last_ping; ++i)
    beams += survey.pings[i].beams.size();
  m.cloud.points.reserve(beams);
  m.ping_of_point.reserve(beams);
  for (std::size_t i = span.first_ping; i <= span.last_ping; ++i) {
    const Ping& p = survey.pings[i];
    const Eigen::Isometry3d T_submap_vehicle =
        T_submap_world * vehicle_pose(interpolate_nav(nav, p.time));
    for (const Beam& b : p.beams) {
      if (use_beam ? !use_beam(b) : b.flag != 0) continue;
      m.cloud.points.push_back(T_submap_vehicle * beam_point(b));
      m.ping_of_point.push_back(static_cast<std::uint32_t>(i));
    }
  }
  return m;
}

std::vector<Eigen::Vector3d> world_points(const Submap& submap,
                                          const Eigen::Isometry3d& T_world_submap) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(submap.cloud.size());
  for (const auto& p : submap.cloud.points) out.push_back(T_world_submap * p);
  return out;
}

}  // namespace slam
