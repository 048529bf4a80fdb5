#pragma once
// Error terms of the trajectory refinement (Ceres, automatic differentiation). Included only
// by refine/*.cpp and its test: it pulls in Ceres. Every residual is whitened (divided by
// its standard deviation), so a robust loss scale is in standard deviations.
#include <ceres/ceres.h>

#include <cmath>

#include "refine/trajectory_model.hpp"

namespace slam::refine_detail {

/// Sounding to surface: a sounding of swath b, placed by its own ping's pose, against the
/// local plane of swath a, carried by the pose of the ping of a's sounding nearest to it:
///   r = n . (P_b - P_a - o) / sigma
/// n and the centroid c of a's neighbourhood come from the last outer iteration and are held
/// during the solve; o = c - P_a then, so the plane passes through the neighbourhood's
/// centroid, not through one noisy sounding (whose noise would otherwise pull the swaths
/// towards sounding-on-sounding alignment of their ping patterns), and moves with a's ping.
/// sigma^2 = n^T (S_a / k + S_b) n + surface_sigma^2 from the sonar noise (k neighbours).
/// Parameter blocks: a's knots k, k+1; b's knots k, k+1 (distinct from a's); deviation.
struct SurfaceResidual {
  KnotInterp wa, wb;
  Eigen::Vector3d qa, qb, n;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< o [m], world frame
  double inv_sigma = 1;

  template <class T>
  bool operator()(const T* a0, const T* a1, const T* b0, const T* b1, const T* dev, T* r) const {
    T pa[3], pb[3];
    place_point(wa, a0, a1, dev, qa, pa);
    place_point(wb, b0, b1, dev, qb, pb);
    r[0] = (T(n.x()) * (pb[0] - pa[0] - offset.x()) + T(n.y()) * (pb[1] - pa[1] - offset.y()) +
            T(n.z()) * (pb[2] - pa[2] - offset.z())) *
           T(inv_sigma);
    return true;
  }
  static ceres::CostFunction* Create(const SurfaceResidual& s) {
    return new ceres::AutoDiffCostFunction<SurfaceResidual, 1, kKnotSize, kKnotSize, kKnotSize,
                                           kKnotSize, 2>(new SurfaceResidual(s));
  }
};

/// Sounding to triangle: a sounding of swath b against the triangle of three soundings of
/// swath a (adjacent beams of two neighbouring pings around the matched position), every
/// point placed by its own ping's pose: the other swath's surface interpolated, not a plane
/// fitted to it (whose misfit of the seabed's relief is systematic, docs/results.md):
///   r = n . (P_b - V_0) / sigma,   n = (V_1 - V_0) x (V_2 - V_0) / |...|  (z up at the start)
/// the normal from the current vertices. sigma^2 = sum_i l_i^2 n^T S_i n + n^T S_b n +
/// surface_sigma^2 (l_i: P_b's barycentric coordinates when the triangle was chosen).
/// The vertices' pings lie in a's knot interval k, k+1. Parameter blocks as SurfaceResidual.
struct TriangleResidual {
  KnotInterp wv[3], wb;
  Eigen::Vector3d qv[3], qb;
  double inv_sigma = 1;

  template <class T>
  bool operator()(const T* a0, const T* a1, const T* b0, const T* b1, const T* dev, T* r) const {
    using std::sqrt;
    T v[3][3], pb[3];
    for (int i = 0; i < 3; ++i) place_point(wv[i], a0, a1, dev, qv[i], v[i]);
    place_point(wb, b0, b1, dev, qb, pb);
    const T e1[3] = {v[1][0] - v[0][0], v[1][1] - v[0][1], v[1][2] - v[0][2]};
    const T e2[3] = {v[2][0] - v[0][0], v[2][1] - v[0][1], v[2][2] - v[0][2]};
    const T nx = e1[1] * e2[2] - e1[2] * e2[1];
    const T ny = e1[2] * e2[0] - e1[0] * e2[2];
    const T nz = e1[0] * e2[1] - e1[1] * e2[0];
    const T len = sqrt(nx * nx + ny * ny + nz * nz);
    r[0] = (nx * (pb[0] - v[0][0]) + ny * (pb[1] - v[0][1]) + nz * (pb[2] - v[0][2])) / len *
           T(inv_sigma);
    return true;
  }
  static ceres::CostFunction* Create(const TriangleResidual& s) {
    return new ceres::AutoDiffCostFunction<TriangleResidual, 1, kKnotSize, kKnotSize, kKnotSize,
                                           kKnotSize, 2>(new TriangleResidual(s));
  }
};

/// Dead reckoning between knots k and k+1: the DR increment dp, corrected by the deviation
/// terms (small angle: dp + J (dc a_cos + ds a_sin)), rotated by the mean heading
/// correction, scaled by the speed-scale factor s, minus the displacement of the DVL
/// velocity bias (mean of the two knots', vehicle frame, M maps it to the world):
///   r = (p_k+1 - p_k - [s R(beta_mid) (dp + J a) - M (u_k + u_k+1) / 2]) / sigma
/// sigma = velocity_noise * sqrt(dt) (white DVL noise integrated over the interval).
struct DeadReckoningResidual {
  KnotInterval iv;
  double inv_sigma = 1;

  template <class T>
  bool operator()(const T* k0, const T* k1, const T* u0, const T* u1, const T* scale, const T* dev,
                  T* r) const {
    using std::cos;
    using std::sin;
    const T ex = T(iv.dp.x()) - (dev[0] * iv.a_cos.y() + dev[1] * iv.a_sin.y());
    const T ey = T(iv.dp.y()) + (dev[0] * iv.a_cos.x() + dev[1] * iv.a_sin.x());
    const T b = 0.5 * (k0[3] + k1[3]);
    const T c = cos(b), s = sin(b);
    const T ux = 0.5 * (u0[0] + u1[0]), uy = 0.5 * (u0[1] + u1[1]);
    const T px = scale[0] * (c * ex - s * ey) - (T(iv.M(0, 0)) * ux + T(iv.M(0, 1)) * uy);
    const T py = scale[0] * (s * ex + c * ey) - (T(iv.M(1, 0)) * ux + T(iv.M(1, 1)) * uy);
    r[0] = (k1[0] - k0[0] - px) * T(inv_sigma);
    r[1] = (k1[1] - k0[1] - py) * T(inv_sigma);
    return true;
  }
  static ceres::CostFunction* Create(const KnotInterval& iv, double sigma) {
    return new ceres::AutoDiffCostFunction<DeadReckoningResidual, 2, kKnotSize, kKnotSize, 2, 2, 1,
                                           2>(new DeadReckoningResidual{iv, 1.0 / sigma});
  }
};

/// Random walk of the knot states between knots: heading correction (index 3) and depth
/// correction (index 2), r = (x_k+1 - x_k) / sigma per component.
struct KnotWalkResidual {
  double inv_sigma_z = 1, inv_sigma_beta = 1;
  template <class T>
  bool operator()(const T* k0, const T* k1, T* r) const {
    r[0] = (k1[2] - k0[2]) * T(inv_sigma_z);
    r[1] = (k1[3] - k0[3]) * T(inv_sigma_beta);
    return true;
  }
  static ceres::CostFunction* Create(double sigma_z, double sigma_beta) {
    return new ceres::AutoDiffCostFunction<KnotWalkResidual, 2, kKnotSize, kKnotSize>(
        new KnotWalkResidual{1.0 / sigma_z, 1.0 / sigma_beta});
  }
};

/// Random walk of the DVL velocity bias: r = (u_k+1 - u_k) / sigma.
struct VelocityWalkResidual {
  double inv_sigma = 1;
  template <class T>
  bool operator()(const T* u0, const T* u1, T* r) const {
    r[0] = (u1[0] - u0[0]) * T(inv_sigma);
    r[1] = (u1[1] - u0[1]) * T(inv_sigma);
    return true;
  }
  static ceres::CostFunction* Create(double sigma) {
    return new ceres::AutoDiffCostFunction<VelocityWalkResidual, 2, 2, 2>(
        new VelocityWalkResidual{1.0 / sigma});
  }
};

/// Pressure depth of a knot: its depth correction about the depth offset, r = (c_k - d) / sigma.
struct DepthResidual {
  double inv_sigma = 1;
  template <class T>
  bool operator()(const T* k, const T* d, T* r) const {
    r[0] = (k[2] - d[0]) * T(inv_sigma);
    return true;
  }
  static ceres::CostFunction* Create(double sigma) {
    return new ceres::AutoDiffCostFunction<DepthResidual, 1, kKnotSize, 1>(
        new DepthResidual{1.0 / sigma});
  }
};

/// Prior on a global state of size N: r = (x - mean) / sigma.
template <int N>
struct PriorResidual {
  double mean = 0, inv_sigma = 1;
  template <class T>
  bool operator()(const T* x, T* r) const {
    for (int i = 0; i < N; ++i) r[i] = (x[i] - T(mean)) * T(inv_sigma);
    return true;
  }
  static ceres::CostFunction* Create(double mean, double sigma) {
    return new ceres::AutoDiffCostFunction<PriorResidual, N, N>(
        new PriorResidual{mean, 1.0 / sigma});
  }
};

/// Absolute fix (USBL, LBL, GNSS) of the vehicle at a time:
///   r = ((p_xy(t) - fix_xy) / sigma_h, (z(t) - fix_z) / sigma_v)   (z only if the fix has depth)
struct FixResidual {
  KnotInterp w;
  Eigen::Vector3d fix;                      ///< x, y, z (z = -depth)
  double inv_sigma_h = 1, inv_sigma_v = 0;  ///< inv_sigma_v = 0: horizontal only
  template <class T>
  bool operator()(const T* k0, const T* k1, const T* dev, T* r) const {
    T p[3];
    place_point(w, k0, k1, dev, Eigen::Vector3d::Zero(), p);
    r[0] = (p[0] - T(fix.x())) * T(inv_sigma_h);
    r[1] = (p[1] - T(fix.y())) * T(inv_sigma_h);
    r[2] = (p[2] - T(fix.z())) * T(inv_sigma_v);
    return true;
  }
  static ceres::CostFunction* Create(const FixResidual& f) {
    return new ceres::AutoDiffCostFunction<FixResidual, 3, kKnotSize, kKnotSize, 2>(
        new FixResidual(f));
  }
};

}  // namespace slam::refine_detail
