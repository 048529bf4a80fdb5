#pragma once
// Pose graph: nodes are poses T_world_node, edges relative-pose measurements.
// Shared by the survey pipeline (submaps as nodes, 4-DOF or 6-DOF) and by
// `bathyslam optimize` on g2o files.
//
// Edge error convention (right error, as g2o):
//   T_err = T_from_to^-1 * (T_world_from^-1 * T_world_to)
//   e     = (t_err, log(R_err))            order (x, y, z, rx, ry, rz)
// `information` is the inverse covariance of e. Files in g2o's quaternion-vector
// convention are converted on read/write (posegraph/g2o_io.hpp).
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/pose.hpp"

namespace slam {

struct PoseGraphNode {
  int id = 0;
  Eigen::Isometry3d T_world_node = Eigen::Isometry3d::Identity();
  bool fixed = false;  ///< held constant (gauge); if no node is fixed, the first one is
};

struct PoseGraphEdge {
  int from = 0, to = 0;                                         ///< node ids
  Eigen::Isometry3d T_from_to = Eigen::Isometry3d::Identity();  ///< measurement
  Matrix6d information = Matrix6d::Identity();                  ///< over e, see above
  bool enabled = true;   ///< switched-off edges are ignored by the solver
  bool is_loop = false;  ///< loop closure / registration (robust loss applies) vs odometry
  std::string label;     ///< free text for reports ("odom 3-4", "reg 2-9")
};

struct PoseGraph {
  std::vector<PoseGraphNode> nodes;
  std::vector<PoseGraphEdge> edges;
  /// Survey-wide dead-reckoning terms estimated with the poses when the options ask for them
  /// (posegraph/odometry_terms.hpp): DVL scale error [-], compass deviation a, b [rad] of
  /// eps(yaw) = a cos(yaw) + b sin(yaw). Zero otherwise; a solve starts from the current value.
  Eigen::Vector3d odometry_terms = Eigen::Vector3d::Zero();
  int index_of(int id) const;  ///< position in nodes, -1 if absent
};

struct PoseGraphOptions {
  enum class Dof { kFour, kSix };
  Dof dof = Dof::kFour;  ///< kFour: x, y, z, yaw (roll, pitch held); kSix: full SE(3)
  enum class Loss { kNone, kHuber, kCauchy };
  Loss loss = Loss::kCauchy;  ///< robust loss on loop edges: none|huber|cauchy
  double loss_scale = 3.0;    ///< [sigma] scale of the robust loss on whitened residuals
  int max_iterations = 200;
  double function_tolerance = 1e-10;
  int num_threads = 1;  ///< CHOLMOD assembly threads (posegraph/solver_threads.hpp); same answer
  /// Residual of each enabled edge. kLog: U e with e as above (the pipeline's). kG2o: g2o's
  /// error (t, vec(q), q.w >= 0) weighted by the information converted to g2o's convention,
  /// so 2 * cost is g2o's chi2. kChordal: SE-Sync's objective (posegraph/sesync_objective.hpp),
  /// 2 * cost is its value; kSix only, robust loss still applies to loop edges.
  enum class Objective { kLog, kG2o, kChordal };
  Objective objective = Objective::kLog;
  double gradient_tolerance = 1e-10;
  double parameter_tolerance = 1e-8;
  /// Levenberg-Marquardt's first trust region (1 / damping). Large values start as Gauss-Newton,
  /// right from a good initial estimate; Ceres' default 1e4 damps the slow modes of big graphs.
  double initial_trust_region_radius = 1e4;
  /// Accept steps that raise the cost briefly (Ceres' non-monotonic trust region): crosses
  /// curved valleys in far fewer steps (parking-garage ml: 9 instead of 21).
  bool nonmonotonic_steps = false;
  /// > 0: estimate a survey-wide compass deviation a cos(yaw) + b sin(yaw) with the poses, this
  /// the prior sigma of each of a and b [deg] (kLog objective; posegraph/odometry_terms.hpp).
  double deviation_prior = 0;
  /// > 0: likewise a DVL scale error of the odometry's translations, this its prior sigma [-].
  double scale_prior = 0;
  /// Whether a solve with these options estimates the odometry terms.
  bool estimates_odometry_terms() const {
    return objective == Objective::kLog && (deviation_prior > 0 || scale_prior > 0);
  }
};

template <>
struct EnumNames<PoseGraphOptions::Loss> {
  static const std::vector<std::pair<PoseGraphOptions::Loss, const char*>>& list() {
    using L = PoseGraphOptions::Loss;
    static const std::vector<std::pair<L, const char*>> l = {
        {L::kNone, "none"}, {L::kHuber, "huber"}, {L::kCauchy, "cauchy"}};
    return l;
  }
};

struct PoseGraphSummary {
  bool converged = false;
  int iterations = 0;
  double initial_cost = 0, final_cost = 0;  ///< 0.5 * sum of squared whitened residuals (with loss)
  double time_s = 0;
  std::string message;
  /// The survey-wide odometry terms when the solve estimated them (PoseGraph::odometry_terms).
  bool odometry_terms_estimated = false;
  Eigen::Vector3d odometry_terms = Eigen::Vector3d::Zero();  ///< scale [-], a, b [rad]
};

/// Optimises the node poses in place. For kFour the information of each edge is
/// reduced to the (x, y, z, yaw) marginal.
PoseGraphSummary optimize_pose_graph(PoseGraph& graph, const PoseGraphOptions& options);

/// Squared Mahalanobis norm e^T * information * e of one edge at the graph's poses
/// (all six components), for tests and reports.
double edge_chi2(const PoseGraph& graph, const PoseGraphEdge& edge);
/// The same over the components a solve in `dof` sees: kSix as above; kFour the (x, y, z, yaw)
/// components with the marginal information (chi2 with 4 degrees of freedom).
double edge_chi2(const PoseGraph& graph, const PoseGraphEdge& edge, PoseGraphOptions::Dof dof);

}  // namespace slam
