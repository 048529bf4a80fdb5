#pragma once
// The uncertainty of a run's products, in one call: marginal covariances of the optimised
// submap poses (and of dead reckoning: the odometry chain alone), every sounding's THU and
// TVU at 95 %, the grid with uncertainty, its IHO S-44 grades, and — for simulated surveys
// — how often the true error lies inside the stated bound (calibration).
#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <vector>

#include "core/survey.hpp"
#include "posegraph/marginals.hpp"
#include "posegraph/pose_graph.hpp"
#include "posegraph/variance_factors.hpp"
#include "submap/point_noise.hpp"
#include "submap/submap.hpp"
#include "uncertainty/s44.hpp"
#include "uncertainty/sounding_uncertainty.hpp"
#include "uncertainty/uncertainty_config.hpp"
#include "uncertainty/uncertainty_grid.hpp"

namespace slam {

/// Share of errors inside the stated 95 % bound (should be near 0.95), simulated surveys.
struct Coverage {
  std::size_t samples = 0;
  double within_thu = 0, within_tvu = 0;  ///< [-] shares; within_thu is unset for grid cells
  double median_thu = 0, median_tvu = 0;  ///< [m] stated bounds
  double median_h_error = 0, median_v_error = 0;  ///< [m] |true error|
  /// 95th percentile of |true error| / stated bound: 1 when calibrated, < 1 conservative.
  double ratio_h_95 = 0, ratio_v_95 = 0;
};

/// One submap: how far along the survey, and its soundings' median bounds, DR and optimised.
struct SubmapUncertainty {
  int id = 0;
  double track_from_start = 0;               ///< [m] of dead-reckoned track to the anchor ping
  double thu_dr = 0, thu_opt = 0;            ///< [m] median THU of its soundings
  double tvu_dr = 0, tvu_opt = 0;            ///< [m] median TVU
  double h_error_dr = -1, h_error_opt = -1;  ///< [m] median true horizontal error; -1 no truth
};

/// One map (dead reckoning or optimised): its pose marginals and everything from them.
struct MapUncertainty {
  PoseMarginals marginals;
  /// Per submap, per sounding: THU and TVU only (the variances are dropped after the grid).
  /// The optimised map only; dead reckoning keeps its summary (bounded memory, issue 18).
  std::vector<SoundingUncertainty> soundings;
  UncertaintyGrid grid;  ///< the optimised map only (dead reckoning: its S-44 and coverage)
  S44Shares s44;
  Coverage coverage, grid_coverage;  ///< filled when the truth is known
};

struct UncertaintyResult {
  bool computed = false;
  std::string message;  ///< why not computed, or a caveat (rank-deficient graph)
  MapUncertainty dr, optimized;
  /// The a-posteriori variance factors applied to the factor groups' horizontal covariances
  /// for both maps' marginals (all 1 when not estimated).
  VarianceFactors variance_factors;
  bool has_truth = false;
  std::vector<SubmapUncertainty> per_submap;
  double time_s = 0;  ///< [s]
};

struct UncertaintyInputs {
  PoseGraphOptions graph;  ///< the solver's DOF, objective and loss
  PointNoiseConfig sonar;  ///< range, beam angle, attitude, DR within a submap
  UncertaintyConfig config;
  double cell_size = 1.0;  ///< [m] the grid (output.dem_cell_size)
  int num_threads = 1;     ///< submaps in parallel; answers do not depend on it
};

/// `graph` is the final pose graph (nodes at the optimised poses, the enabled edges those the
/// solution kept); T_opt the poses the map is placed at (T_dr when the solution check fell
/// back to dead reckoning, `solution_used` false: then both maps get the DR uncertainty).
/// `seabed` (optional) is the true seabed height z(x, y) for the vertical calibration.
UncertaintyResult estimate_uncertainty(
    const Survey& survey, const std::vector<Submap>& submaps, const PoseGraph& graph,
    const std::vector<Eigen::Isometry3d>& T_dr, const std::vector<Eigen::Isometry3d>& T_opt,
    bool solution_used, const UncertaintyInputs& inputs,
    const std::function<double(double, double)>& seabed = nullptr);

}  // namespace slam
