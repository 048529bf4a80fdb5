#include "eval/map_metrics.hpp"

#include "core/progress.hpp"

namespace slam {

MapMetrics evaluate_map(const std::vector<std::vector<Eigen::Vector3d>>& maps,
                        const ConsistencyConfig& config,
                        const std::vector<Eigen::Vector3d>& anchors,
                        const std::vector<Eigen::Vector3d>& truth_anchors,
                        const std::vector<NavSample>& nav, const std::vector<NavSample>* nav_truth,
                        const std::function<double(double, double)>& seabed) {
  return evaluate_map(
      maps.size(), [&maps](std::size_t s) { return maps[s]; }, config, anchors, truth_anchors, nav,
      nav_truth, seabed);
}

MapMetrics evaluate_map(std::size_t count, const SubmapPoints& points,
                        const ConsistencyConfig& config,
                        const std::vector<Eigen::Vector3d>& anchors,
                        const std::vector<Eigen::Vector3d>& truth_anchors,
                        const std::vector<NavSample>& nav, const std::vector<NavSample>* nav_truth,
                        const std::function<double(double, double)>& seabed) {
  MapMetrics m;
  m.valid = true;
  HeightSums height;  // taken as each submap's points pass into the consistency buckets
  const SubmapPoints scored = [&](std::size_t s) {
    std::vector<Eigen::Vector3d> p = points(s);
    if (seabed) height.add(p, seabed);
    return p;
  };
  m.consistency = consistency_error(count, scored, config);
  if (!truth_anchors.empty() && nav_truth) {
    m.has_truth = true;
    m.submap_ate = trajectory_error(anchors, truth_anchors);
    m.nav_ate = nav_trajectory_error(nav, *nav_truth);
  }
  if (seabed) {
    m.has_height = true;
    m.height = height.result();
  }
  return m;
}

MapMetrics evaluate_placement(const MapPlacement& m, const ConsistencyConfig& config,
                              const std::vector<Eigen::Vector3d>& truth_anchors,
                              const std::vector<NavSample>* nav_truth,
                              const std::function<double(double, double)>& seabed) {
  if (!m.make_points)
    return evaluate_map(m.points, config, m.anchors, truth_anchors, *m.nav, nav_truth, seabed);
  return evaluate_map(m.anchors.size(), m.make_points, config, m.anchors, truth_anchors, *m.nav,
                      nav_truth, seabed);
}

SurveyMapMetrics evaluate_survey_maps(const MapPlacement& dr, const MapPlacement& evaluated,
                                      const MapPlacement* truth, const ConsistencyConfig& config,
                                      const std::function<double(double, double)>& seabed) {
  SurveyMapMetrics out;
  Progress progress("evaluation", truth ? 3 : 2, "maps");
  const std::vector<NavSample>* nav_truth = truth ? truth->nav : nullptr;
  const std::vector<Eigen::Vector3d> no_anchors;
  const std::vector<Eigen::Vector3d>& truth_anchors = truth ? truth->anchors : no_anchors;
  out.dr = evaluate_placement(dr, config, truth_anchors, nav_truth, seabed);
  progress.advance();
  out.evaluated = evaluate_placement(evaluated, config, truth_anchors, nav_truth, seabed);
  progress.advance();
  if (truth) {
    out.truth = evaluate_placement(*truth, config, truth->anchors, nav_truth, seabed);
    progress.advance();
  }
  progress.finish();
  return out;
}

}  // namespace slam
