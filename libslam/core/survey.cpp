#include "core/survey.hpp"

#include <algorithm>
#include <cassert>

#include "core/free_memory.hpp"
#include "core/pose.hpp"

namespace slam {

std::size_t Survey::sounding_count(bool valid_only) const {
  std::size_t n = valid_only ? released_valid_ : released_all_;
  for (const Ping& p : pings)
    for (const Beam& b : p.beams) n += (!valid_only || b.flag == 0);
  return n;
}

void Survey::release_beams() {
  release_beams(0, pings.size());
  return_free_memory();  // the freed beams are many small blocks: their pages go back
}

void Survey::release_beams(std::size_t first, std::size_t end) {
  for (std::size_t i = first; i < end && i < pings.size(); ++i) {
    Ping& p = pings[i];
    std::vector<Beam> kept;
    for (const Beam& b : p.beams) {
      if (b.sigma_vertical > 0) {
        kept.push_back(b);
        continue;
      }
      ++released_all_;
      released_valid_ += b.flag == 0;
    }
    p.beams.swap(kept);  // shrinks: the old storage goes with `kept`
  }
}

NavSample interpolate_nav(const std::vector<NavSample>& nav, double t) {
  assert(!nav.empty());
  if (t <= nav.front().time) return nav.front();
  if (t >= nav.back().time) return nav.back();
  const auto it = std::upper_bound(nav.begin(), nav.end(), t,
                                   [](double v, const NavSample& s) { return v < s.time; });
  const NavSample& b = *it;
  const NavSample& a = *(it - 1);
  const double u = (t - a.time) / (b.time - a.time);
  auto lerp = [u](double p, double q) { return p + u * (q - p); };
  auto lerp_deg = [u](double p, double q) {
    double d = std::fmod(q - p, 360.0);
    if (d > 180) d -= 360;
    if (d < -180) d += 360;
    double h = std::fmod(p + u * d, 360.0);
    return h < 0 ? h + 360 : h;
  };
  NavSample s;
  s.time = t;
  s.x = lerp(a.x, b.x);
  s.y = lerp(a.y, b.y);
  s.depth = lerp(a.depth, b.depth);
  s.heading_deg = lerp_deg(a.heading_deg, b.heading_deg);
  s.roll_deg = lerp(a.roll_deg, b.roll_deg);
  s.pitch_deg = lerp(a.pitch_deg, b.pitch_deg);
  return s;
}

Eigen::Isometry3d vehicle_pose(const NavSample& n) {
  return make_pose(n.x, n.y, -n.depth, 0, 0, heading_to_yaw(n.heading_deg));
}

}  // namespace slam
