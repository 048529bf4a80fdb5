#pragma once
// Ceres error terms of the pose graph. Private to libslam/posegraph/*.cpp (includes Ceres);
// the public entry points are pose_graph.hpp and edge_residual.hpp.
//
// Relative-pose error (right error, as g2o), nodes a = from, b = to, measurement m = T_a_b:
//   q_ab = q_a^* q_b,  t_ab = q_a^* (t_b - t_a)          (T_a^-1 T_b)
//   q_e  = q_m^* q_ab, t_e  = q_m^* (t_ab - t_m)          (T_m^-1 T_a^-1 T_b)
//   e    = (t_e, w(q_e)), w = log (angle-axis) or vec(q_e) with q_e.w >= 0 (g2o's vector)
// Residual r = U e with U = L^T, information = L L^T, so |r|^2 = e^T information e for any
// (non-diagonal) information; Ceres' example multiplies by L instead, which is wrong there.
#include <ceres/autodiff_cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/rotation.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "posegraph/pose_graph.hpp"

namespace slam::posegraph_detail {

enum class RotationError { kLog, kQuaternionVector };

/// e (6) of T_m^-1 T_a^-1 T_b for quaternions stored (x, y, z, w) as Eigen does.
template <typename T>
void relative_pose_error(const T* t_a, const T* q_a, const T* t_b, const T* q_b,
                         const Eigen::Vector3d& t_m, const Eigen::Quaterniond& q_m,
                         RotationError mode, T* e) {
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  using Quat = Eigen::Quaternion<T>;
  const Eigen::Map<const Vec3> ta(t_a), tb(t_b);
  const Eigen::Map<const Quat> qa(q_a), qb(q_b);
  const Quat qa_inv = qa.conjugate();
  const Quat q_ab = qa_inv * qb;
  const Vec3 t_ab = qa_inv * (tb - ta);
  const Quat qm_inv = q_m.conjugate().template cast<T>();
  const Quat q_e = qm_inv * q_ab;
  const Vec3 t_e = qm_inv * (t_ab - t_m.template cast<T>());
  e[0] = t_e[0];
  e[1] = t_e[1];
  e[2] = t_e[2];
  if (mode == RotationError::kLog) {
    const T wxyz[4] = {q_e.w(), q_e.x(), q_e.y(), q_e.z()};
    ceres::QuaternionToAngleAxis(wxyz, e + 3);
  } else {
    // g2o: normalise, choose the hemisphere w >= 0, keep the vector part.
    T s = T(1) / q_e.norm();
    if (q_e.w() < T(0)) s = -s;
    e[3] = s * q_e.x();
    e[4] = s * q_e.y();
    e[5] = s * q_e.z();
  }
}

/// 6-DOF edge: parameters t_a(3), q_a(4), t_b(3), q_b(4); residual U e (6).
struct SixDofError {
  SixDofError(const Eigen::Isometry3d& T_a_b, const Matrix6d& sqrt_info_upper, RotationError mode)
      : t_m(T_a_b.translation()), q_m(T_a_b.linear()), U(sqrt_info_upper), mode(mode) {}

  template <typename T>
  bool operator()(const T* t_a, const T* q_a, const T* t_b, const T* q_b, T* r) const {
    T e[6];
    relative_pose_error(t_a, q_a, t_b, q_b, t_m, q_m, mode, e);
    const Eigen::Map<const Eigen::Matrix<T, 6, 1>> ev(e);
    Eigen::Map<Eigen::Matrix<T, 6, 1>> rv(r);
    rv = U.cast<T>() * ev;
    return true;
  }
  static ceres::CostFunction* Create(const Eigen::Isometry3d& T_a_b, const Matrix6d& U,
                                     RotationError mode) {
    return new ceres::AutoDiffCostFunction<SixDofError, 6, 3, 4, 3, 4>(
        new SixDofError(T_a_b, U, mode));
  }

  Eigen::Vector3d t_m;
  Eigen::Quaterniond q_m;
  Matrix6d U;
  RotationError mode;
};

/// 4-DOF edge: parameters (x, y, z, yaw) of a and b; each node's rotation is
/// Rz(yaw) * q_rp with q_rp = Ry(pitch) Rx(roll) held at its initial value. Residual U4 e4,
/// e4 = (e_x, e_y, e_z, e_rz) of the 6-DOF error and U4 from the (x, y, z, yaw) marginal.
struct FourDofError {
  FourDofError(const Eigen::Isometry3d& T_a_b, const Eigen::Matrix4d& sqrt_info_upper,
               const Eigen::Quaterniond& q_rp_a, const Eigen::Quaterniond& q_rp_b,
               RotationError mode)
      : t_m(T_a_b.translation()),
        q_m(T_a_b.linear()),
        U(sqrt_info_upper),
        rp_a(q_rp_a),
        rp_b(q_rp_b),
        mode(mode) {}

  template <typename T>
  static Eigen::Quaternion<T> yaw_times(const T& yaw, const Eigen::Quaterniond& q_rp) {
    const Eigen::Quaternion<T> qz(ceres::cos(yaw / T(2)), T(0), T(0), ceres::sin(yaw / T(2)));
    return qz * q_rp.cast<T>();
  }

  template <typename T>
  bool operator()(const T* p_a, const T* p_b, T* r) const {
    const Eigen::Quaternion<T> qa = yaw_times(p_a[3], rp_a), qb = yaw_times(p_b[3], rp_b);
    T e[6];
    relative_pose_error(p_a, qa.coeffs().data(), p_b, qb.coeffs().data(), t_m, q_m, mode, e);
    const Eigen::Matrix<T, 4, 1> e4(e[0], e[1], e[2], e[5]);
    Eigen::Map<Eigen::Matrix<T, 4, 1>> rv(r);
    rv = U.cast<T>() * e4;
    return true;
  }
  static ceres::CostFunction* Create(const Eigen::Isometry3d& T_a_b, const Eigen::Matrix4d& U,
                                     const Eigen::Quaterniond& q_rp_a,
                                     const Eigen::Quaterniond& q_rp_b, RotationError mode) {
    return new ceres::AutoDiffCostFunction<FourDofError, 4, 4, 4>(
        new FourDofError(T_a_b, U, q_rp_a, q_rp_b, mode));
  }

  Eigen::Vector3d t_m;
  Eigen::Quaterniond q_m;
  Eigen::Matrix4d U;
  Eigen::Quaterniond rp_a, rp_b;
  RotationError mode;
};

/// The robust loss of loop edges for `options` (nullptr for none); the caller owns it.
ceres::LossFunction* make_loss(const PoseGraphOptions& options);

/// The solver's cost of one edge for `options` (objective, dof); parameter blocks as above.
ceres::CostFunction* make_edge_cost(const PoseGraphEdge& edge, const PoseGraphOptions& options,
                                    const Eigen::Quaterniond& q_rp_from,
                                    const Eigen::Quaterniond& q_rp_to);

}  // namespace slam::posegraph_detail
