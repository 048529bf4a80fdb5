#include "posegraph/variance_factors.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "posegraph/edge_residual.hpp"
#include "posegraph/information.hpp"
#include "posegraph/odometry_terms.hpp"

namespace slam {
namespace {

constexpr int kHorizontal[3] = {0, 1, 5};  // x, y, yaw of e = (x, y, z, rx, ry, rz)
constexpr int kVertical[3] = {2, 3, 4};    // z, roll, pitch

enum Group { kNone = -1, kOdometryXy = 0, kOdometryYaw = 1, kLoops = 2 };

Matrix6d symmetric(const Matrix6d& A) { return 0.5 * (A + A.transpose()); }

// The information with its horizontal and vertical parts decoupled (the covariance's cross
// blocks dropped): each part keeps its own marginal, and the rows of its square root (upper
// Cholesky factor, which keeps the block pattern) are either horizontal or vertical.
Matrix6d decoupled(const Matrix6d& information) {
  const Matrix6d C = symmetric(information.ldlt().solve(Matrix6d::Identity()));
  Matrix6d D = Matrix6d::Zero();
  for (const int* part : {kHorizontal, kVertical})
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) D(part[r], part[c]) = C(part[r], part[c]);
  return symmetric(D.inverse());
}

// Covariance multipliers of an edge's components under `f` (1 where not estimated).
Vector6d factors_of(const PoseGraphEdge& e, const VarianceFactors& f) {
  Vector6d s = Vector6d::Ones();
  s[0] = s[1] = e.is_loop ? f.loops : f.odometry_xy;
  s[5] = e.is_loop ? f.loops : f.odometry_yaw;
  return s;
}

Matrix6d scaled(const Matrix6d& information, const Vector6d& covariance_factor) {
  const Vector6d d = covariance_factor.cwiseSqrt().cwiseInverse();
  return symmetric(d.asDiagonal() * information * d.asDiagonal());
}

// The solver's robust weight rho'(s) of a loop edge with squared whitened residual s.
double robust_weight(const PoseGraphOptions& o, double s) {
  const double a = o.loss_scale;
  switch (o.loss) {
    case PoseGraphOptions::Loss::kNone:
      return 1;
    case PoseGraphOptions::Loss::kHuber:
      return s <= a * a ? 1 : a / std::sqrt(s);
    case PoseGraphOptions::Loss::kCauchy:
      return 1 / (1 + s / (a * a));
  }
  return 1;
}

// The linearised, whitened, robustly weighted rows of the graph at its poses: J over the
// tangent of every estimated node (kFour: x, y, z, yaw; kSix: t and the rotation vector of
// a left world rotation), v the residuals, and each row's group.
struct Rows {
  Eigen::MatrixXd J;
  Eigen::VectorXd v;
  std::vector<int> group;
  std::vector<int> first_row;  // per edge; -1 disabled
  std::vector<double> weight;  // per edge: the robust weight rho'
  std::vector<int> column;     // per node: first tangent column, -1 not estimated
};

struct NodeParameters {
  Eigen::VectorXd p;  // raw, as evaluate_edge_residual takes them
  Eigen::Quaterniond q_rp = Eigen::Quaterniond::Identity();
  int column = -1;  // first tangent column; -1 held fixed or unused
};

std::vector<NodeParameters> node_parameters(const PoseGraph& g, bool six) {
  std::vector<NodeParameters> nodes(g.nodes.size());
  for (std::size_t i = 0; i < g.nodes.size(); ++i) {
    const Eigen::Isometry3d& T = g.nodes[i].T_world_node;
    const Eigen::Quaterniond q(T.linear());
    NodeParameters& n = nodes[i];
    n.p.resize(six ? 7 : 4);
    n.p.head<3>() = T.translation();
    if (six) {
      n.p.tail<4>() = q.coeffs();
    } else {
      const double yaw = rpy_of(T.linear())[2];
      n.p[3] = yaw;
      n.q_rp =
          (Eigen::Quaterniond(Eigen::AngleAxisd(-yaw, Eigen::Vector3d::UnitZ())) * q).normalized();
    }
  }
  return nodes;
}

// d q / d w of q' = Exp(w) q at w = 0, q stored (x, y, z, w): 4 x 3.
Eigen::Matrix<double, 4, 3> quaternion_tangent(const Eigen::VectorXd& q_xyzw) {
  const Eigen::Vector3d v = q_xyzw.head<3>();
  const double w = q_xyzw[3];
  Eigen::Matrix<double, 4, 3> D;
  D.topRows<3>() = 0.5 * (w * Eigen::Matrix3d::Identity() - skew(v));
  D.row(3) = -0.5 * v.transpose();
  return D;
}

// The survey-wide odometry terms the solve estimates (posegraph/odometry_terms.hpp): indices
// into (scale, a, b), and each one's prior sigma.
std::vector<int> free_terms(const PoseGraphOptions& options) {
  std::vector<int> k;
  if (!options.estimates_odometry_terms()) return k;
  if (options.scale_prior > 0) k.push_back(0);
  if (options.deviation_prior > 0) k.insert(k.end(), {1, 2});
  return k;
}
double terms_prior_sigma(const PoseGraphOptions& options, int term) {
  return term == 0 ? options.scale_prior : deg2rad(options.deviation_prior);
}

// An odometry edge's rows with the terms: residual + UB g, and UB's columns of the free terms.
template <class Out>
void add_terms(Out& out, int row, int column, const std::vector<int>& terms, const PoseGraph& g,
               const PoseGraphEdge& e, bool six) {
  const Eigen::MatrixXd UB = posegraph_detail::whitened_terms_derivative(
      e, e.information, rpy_of(g.nodes[g.index_of(e.from)].T_world_node.linear())[2],
      rpy_of(g.nodes[g.index_of(e.to)].T_world_node.linear())[2], six);
  out.v.segment(row, UB.rows()) += UB * g.odometry_terms;
  for (std::size_t k = 0; k < terms.size(); ++k)
    out.J.block(row, column + static_cast<int>(k), UB.rows(), 1) = UB.col(terms[k]);
}

Rows linearise(const PoseGraph& g, const PoseGraphOptions& options, int* n_columns) {
  const bool six = options.dof == PoseGraphOptions::Dof::kSix;
  const int dof = six ? 6 : 4;
  std::vector<NodeParameters> nodes = node_parameters(g, six);
  bool any_fixed = false;
  for (const PoseGraphNode& n : g.nodes) any_fixed |= n.fixed;
  std::vector<bool> used(g.nodes.size(), false);
  int rows = 0;
  for (const PoseGraphEdge& e : g.edges) {
    if (!e.enabled) continue;
    used[g.index_of(e.from)] = used[g.index_of(e.to)] = true;
    rows += dof;
  }
  int cols = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i)
    if (used[i] && !(g.nodes[i].fixed || (!any_fixed && i == 0)))
      nodes[i].column = cols, cols += dof;
  const std::vector<int> terms = free_terms(options);
  const int terms_column = cols;
  cols += static_cast<int>(terms.size());
  rows += static_cast<int>(terms.size());
  *n_columns = cols;
  Rows out;
  out.J = Eigen::MatrixXd::Zero(rows, cols);
  out.v.resize(rows);
  out.group.assign(rows, kNone);
  int row = 0;
  const int comp4[4] = {0, 1, 2, 5};
  out.first_row.assign(g.edges.size(), -1);
  out.weight.assign(g.edges.size(), 1.0);
  for (const NodeParameters& n : nodes) out.column.push_back(n.column);
  for (std::size_t ei = 0; ei < g.edges.size(); ++ei) {
    const PoseGraphEdge& e = g.edges[ei];
    if (!e.enabled) continue;
    const NodeParameters &a = nodes[g.index_of(e.from)], &b = nodes[g.index_of(e.to)];
    const EdgeResidual r = evaluate_edge_residual(e, options, a.p, b.p, a.q_rp, b.q_rp);
    out.first_row[ei] = row;
    out.weight[ei] = e.is_loop ? robust_weight(options, r.residual.squaredNorm()) : 1;
    const double w = std::sqrt(out.weight[ei]);
    out.v.segment(row, dof) = w * r.residual;
    for (const auto& [node, J_raw] : {std::pair{&a, &r.J_from}, std::pair{&b, &r.J_to}}) {
      if (node->column < 0) continue;
      Eigen::MatrixXd Jt(dof, dof);
      if (six) {
        Jt.leftCols<3>() = J_raw->leftCols<3>();
        Jt.rightCols<3>() = J_raw->rightCols<4>() * quaternion_tangent(node->p.tail<4>());
      } else {
        Jt = *J_raw;
      }
      out.J.block(row, node->column, dof, dof) += w * Jt;
    }
    if (!terms.empty() && !e.is_loop) add_terms(out, row, terms_column, terms, g, e, six);
    for (int k = 0; k < dof; ++k) {
      const int c = six ? k : comp4[k];
      if (c == 0 || c == 1) out.group[row + k] = e.is_loop ? kLoops : kOdometryXy;
      if (c == 5) out.group[row + k] = e.is_loop ? kLoops : kOdometryYaw;
    }
    row += dof;
  }
  for (std::size_t k = 0; k < terms.size(); ++k) {  // the terms' priors (no group)
    const double sigma = terms_prior_sigma(options, terms[k]);
    out.v[row] = g.odometry_terms[terms[k]] / sigma;
    out.J(row++, terms_column + static_cast<int>(k)) = 1 / sigma;
  }
  return out;
}

}  // namespace

PoseGraph scale_horizontal_covariances(const PoseGraph& graph, const VarianceFactors& f) {
  PoseGraph g = graph;
  for (PoseGraphEdge& e : g.edges)
    if (e.enabled) e.information = scaled(e.information, factors_of(e, f));
  return g;
}

VarianceFactors estimate_variance_factors(const PoseGraph& graph, const PoseGraphOptions& options,
                                          const VarianceFactorOptions& vce) {
  VarianceFactors f;
  if (options.objective != PoseGraphOptions::Objective::kLog) {
    f.message = "variance factors: only the log objective is supported";
    return f;
  }
  PoseGraph base = graph;
  for (PoseGraphEdge& e : base.edges)
    if (e.enabled) e.information = decoupled(e.information);
  double* factor[3] = {&f.odometry_xy, &f.odometry_yaw, &f.loops};
  double* redundancy[3] = {&f.redundancy_odometry_xy, &f.redundancy_odometry_yaw,
                           &f.redundancy_loops};
  bool any = false;
  for (f.iterations = 1; f.iterations <= vce.max_iterations; ++f.iterations) {
    PoseGraph g = scale_horizontal_covariances(base, f);
    optimize_pose_graph(g, options);  // the solution under the current weights
    int cols = 0;
    const Rows rows = linearise(g, options, &cols);
    if (cols == 0 || cols > vce.max_parameters) {
      f.message = cols == 0 ? "variance factors: no estimated poses"
                            : "variance factors: graph too large for dense leverages";
      return f;
    }
    const Eigen::MatrixXd H = rows.J.transpose() * rows.J;
    const Eigen::LLT<Eigen::MatrixXd> llt(H);
    if (llt.info() != Eigen::Success) {
      f.message = "variance factors: the information is rank deficient";
      return f;
    }
    const Eigen::MatrixXd X = llt.solve(rows.J.transpose());  // H^-1 J^T
    double sum_v2[3] = {0, 0, 0}, r[3] = {0, 0, 0};
    for (int i = 0; i < rows.J.rows(); ++i) {
      const int grp = rows.group[i];
      if (grp == kNone) continue;
      sum_v2[grp] += rows.v[i] * rows.v[i];
      r[grp] += 1 - rows.J.row(i).dot(X.col(i));
    }
    bool settled = true;
    any = false;
    for (int k = 0; k < 3; ++k) {
      *redundancy[k] = r[k];
      if (r[k] < vce.min_redundancy) {
        *factor[k] = 1;
        continue;
      }
      any = true;
      // Bounded step: a group with no residual at all would otherwise get weight infinity.
      const double step = std::clamp(sum_v2[k] / r[k], 1e-3, 1e3);
      *factor[k] *= step;
      settled = settled && std::abs(step - 1) <= vce.tolerance;
    }
    if (!any || settled) break;
  }
  f.iterations = std::min(f.iterations, vce.max_iterations);
  f.estimated = any;
  f.message = any ? "variance factors estimated: odometry xy " + std::to_string(f.odometry_xy) +
                        ", yaw " + std::to_string(f.odometry_yaw) + ", loops " +
                        std::to_string(f.loops)
                  : "variance factors: too little redundancy (factors 1)";
  if (vce.inflate_only) {
    for (double* k : factor) *k = std::max(1.0, *k);
    if (any) f.message += " (applied only where > 1)";
  }
  return f;
}

}  // namespace slam
