#pragma once
// Submap clouds of a simulated survey with every point's label (seabed, spike,
// water-column clutter), built with the TRUE navigation so that world coordinates can
// be compared with the true seabed. Beams are taken whatever their flag (the gates are
// measured separately), so precision and recall count every injected outlier.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/survey.hpp"
#include "filters/beam_gates.hpp"
#include "sim/simulator.hpp"
#include "submap/submap.hpp"

namespace slam::test {

struct LabelledCloud {
  PointCloud cloud;                 ///< submap frame
  std::vector<std::uint32_t> ping;  ///< ping index per point
  std::vector<char> label;          ///< 0 seabed, 1 spike, 2 clutter
  std::vector<const Beam*> beam;    ///< the beam of every point
  Eigen::Isometry3d T_world_submap = Eigen::Isometry3d::Identity();
};

inline std::vector<LabelledCloud> labelled_submaps(const SimulatedSurvey& sim) {
  std::vector<LabelledCloud> out;
  const Survey& s = sim.survey;
  const std::vector<NavSample>& nav = *s.nav_truth;
  for (const SubmapSpan& span : split_into_submaps(s, s.nav, SubmapConfig{})) {
    LabelledCloud c;
    c.T_world_submap = vehicle_pose(interpolate_nav(nav, s.pings[span.anchor_ping].time));
    const Eigen::Isometry3d T_submap_world = c.T_world_submap.inverse();
    for (std::size_t i = span.first_ping; i <= span.last_ping; ++i) {
      const Eigen::Isometry3d T =
          T_submap_world * vehicle_pose(interpolate_nav(nav, s.pings[i].time));
      for (std::size_t j = 0; j < s.pings[i].beams.size(); ++j) {
        const Beam& b = s.pings[i].beams[j];
        if (!beam_has_value(b)) continue;
        c.cloud.points.push_back(T * beam_point(b));
        c.ping.push_back(static_cast<std::uint32_t>(i));
        c.label.push_back(sim.spike_truth[i][j]);
        c.beam.push_back(&b);
      }
    }
    if (c.cloud.size() > 500) out.push_back(std::move(c));
  }
  return out;
}

/// Removal counts of a filter against the labels.
struct Score {
  std::size_t outliers = 0, removed = 0, true_removed = 0, seabed_removed = 0, seabed = 0;
  double precision() const { return removed ? static_cast<double>(true_removed) / removed : 1.0; }
  double recall() const { return outliers ? static_cast<double>(true_removed) / outliers : 1.0; }
  double seabed_loss() const { return seabed ? static_cast<double>(seabed_removed) / seabed : 0.0; }
  void add(const std::vector<char>& label, const std::vector<bool>& keep) {
    for (std::size_t i = 0; i < label.size(); ++i) {
      const bool out = label[i] != 0;
      outliers += out, seabed += !out;
      if (!keep[i]) ++removed, true_removed += out, seabed_removed += !out;
    }
  }
  void print(const std::string& name) const {
    std::printf("| %-26s | %8zu | %8zu | %7.4f | %7.4f | %8.5f |\n", name.c_str(), outliers,
                removed, precision(), recall(), seabed_loss());
  }
};

/// Horizontal distance [m] of (x, y) to the nearest pipeline axis or pockmark rim.
inline double distance_to_feature(const Terrain& t, double x, double y) {
  double d = 1e9;
  for (const Pockmark& p : t.pockmarks)
    d = std::min(d, std::abs(std::hypot(x - p.x, y - p.y) - p.radius));
  for (const Pipeline& p : t.pipelines) {
    const Eigen::Vector2d a(p.x0, p.y0), b(p.x1, p.y1), q(x, y);
    const double s = std::clamp((q - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    d = std::min(d, (a + s * (b - a) - q).norm());
  }
  return d;
}

}  // namespace slam::test
