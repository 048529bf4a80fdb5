#include "registration/icp_family.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/parallel.hpp"
#include "registration/icp_terms.hpp"
#include "registration/registration_covariance.hpp"

namespace slam {
namespace {

using icp::LinearSystem;
using icp::PairSet;
using icp::TermContext;

struct Sum {
  double value = 0;
  Sum& operator+=(const Sum& o) {
    value += o.value;
    return *this;
  }
};

// The correspondences of one iteration and what the optimiser asks of them, for one term
// (icp_terms.hpp): matching, the normal equations, the cost at a trial pose.
template <class Term>
class Loop {
 public:
  Loop(const IcpProblem& p, const RegistrationSettings& s)
      : p_(p), s_(s), n_(p.source->size()), kernel_(s.robust_kernel) {
    pairs_.target.assign(n_, -1);
    pairs_.sq_dist.assign(n_, 0);
    pairs_.e2.assign(n_, -1);
    pairs_.kept.assign(n_, 0);
    if (Term::kWeighted) pairs_.W.resize(n_);
  }

  // Nearest neighbours within the gate, local surfaces, residual norms, trimming.
  // Only "active" source points are searched: those within gate + margin at the last refresh.
  // The refresh happens when the pose has moved any source point by more than the margin
  // since then (bounded from the pose change), so no correspondence is ever missed.
  void match(const Eigen::Isometry3d& T) {
    const double gate = s_.max_correspondence_distance;
    const double max_sq = gate * gate;
    const TermContext c = context();
    if (needs_refresh(T)) refresh(T);
    parallel_for(active_.size(), s_.num_threads, [&](std::size_t a) {
      const int i = active_[a];
      pairs_.target[i] =
          Term::match(c, T * c.source(i), max_sq, &pairs_.sq_dist[i], pairs_.target[i]);
    });
    pairs_.found = 0;
    for (std::size_t i = 0; i < n_; ++i) pairs_.found += pairs_.target[i] >= 0;
    if (Term::needs_target_surfaces(s_)) p_.target_surfaces->ensure(pairs_.target, s_.num_threads);
    if (Term::kSourceSurfaces) {
      needed_.clear();
      for (std::size_t i = 0; i < n_; ++i)
        if (pairs_.target[i] >= 0) needed_.push_back(static_cast<int>(i));
      p_.source_surfaces->ensure(needed_, s_.num_threads);
    }
    parallel_for(active_.size(), s_.num_threads, [&](std::size_t a) {
      const int i = active_[a];
      if (Term::kWeighted && pairs_.target[i] >= 0)
        Term::weigh(c, T, i, pairs_.target[i], &pairs_.W[i]);
      pairs_.e2[i] = residual_sq(T, i);
    });
    keep_best();
  }

  // Normal equations of the kept pairs at T about pivot (IRLS weights from the current e2).
  LinearSystem linearize(const Eigen::Isometry3d& T, const Eigen::Vector3d& pivot) const {
    const TermContext c = context();
    return parallel_reduce<LinearSystem>(
        pairs_.num_kept, s_.num_threads, [&](LinearSystem& sys, std::size_t k) {
          const int i = pairs_.kept_list[k];
          const int j = pairs_.target[i];
          const double w = robust_weight(kernel_, pairs_.e2[i], s_.kernel_scale);
          const LocalSurface& surf = p_.target_surfaces->at(j);
          if (s_.degeneracy_aware && p_.target_surfaces->done(j) && surf.valid) {
            const RowVector6d Jn = surf.normal.transpose() * point_jacobian(T * c.source(i), pivot);
            sys.Hp.noalias() += Jn.transpose() * Jn;
          }
          Term::add(c, T, i, j, w, pivot, kernel_, sys);
          ++sys.n;
        });
  }

  // Robust cost of the kept pairs at T (correspondences fixed).
  double cost(const Eigen::Isometry3d& T) const {
    return parallel_reduce<Sum>(pairs_.num_kept, s_.num_threads,
                                [&](Sum& acc, std::size_t k) {
                                  const int i = pairs_.kept_list[k];
                                  const double e2 = residual_sq(T, i);
                                  if (e2 >= 0)
                                    acc.value += robust_cost(kernel_, e2, s_.kernel_scale);
                                })
        .value;
  }

  // Pivot and lever arm: centroid and RMS radius of the kept pairs at X, so that rotation and
  // translation stay apart and the degeneracy test compares like with like.
  Eigen::Vector3d pivot(const Eigen::Isometry3d& X, double* lever) const {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    std::size_t n = 0;
    for (std::size_t i = 0; i < n_; ++i)
      if (pairs_.kept[i]) c += X * (*p_.source)[i], ++n;
    c /= static_cast<double>(std::max<std::size_t>(n, 1));
    double l2 = 0;
    for (std::size_t i = 0; i < n_; ++i)
      if (pairs_.kept[i]) l2 += (X * (*p_.source)[i] - c).squaredNorm();
    *lever = std::sqrt(l2 / static_cast<double>(std::max<std::size_t>(n, 1)));
    return c;
  }

  // Foot of the perpendicular from the transformed source point onto its target plane, for
  // the kept pairs; p receives the transformed source points q.
  void foot_points(const Eigen::Isometry3d& T, std::vector<Eigen::Vector3d>* p,
                   std::vector<Eigen::Vector3d>* f) const {
    p->clear();
    f->clear();
    for (int i : pairs_.kept_list) {
      const LocalSurface& st = p_.target_surfaces->at(pairs_.target[i]);
      const Eigen::Vector3d q = T * (*p_.source)[i];
      p->push_back(q);
      f->push_back(q - st.normal * st.normal.dot(q - st.mean));
    }
  }

  /// Median over the kept pairs of the vertical distance of T * source point above the plane
  /// of its target patch, the plane taken level along `short_axis` (a strip's patches are
  /// tilted along it by the pings' disagreement, which would turn an along-strip offset into
  /// a height error); patches steeper than 60 degrees are skipped. NaN if none.
  double median_height_above_patches(const Eigen::Isometry3d& T,
                                     const Eigen::Vector2d& short_axis) {
    scratch_.clear();
    const Eigen::Vector3d a(short_axis.x(), short_axis.y(), 0.0);
    for (int i : pairs_.kept_list) {
      const LocalSurface& st = p_.target_surfaces->at(pairs_.target[i]);
      if (!st.valid) continue;
      const Eigen::Vector3d n = (st.normal - st.normal.dot(a) * a).normalized();
      if (!(n.z() > 0.5)) continue;
      scratch_.push_back(n.dot(T * (*p_.source)[i] - st.mean) / n.z());
    }
    if (scratch_.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::nth_element(scratch_.begin(), scratch_.begin() + scratch_.size() / 2, scratch_.end());
    return scratch_[scratch_.size() / 2];
  }

  const PairSet& pairs() const { return pairs_; }
  std::size_t size() const { return n_; }
  const IcpProblem& problem() const { return p_; }

 private:
  TermContext context() const { return TermContext{p_, s_, pairs_}; }

  bool needs_refresh(const Eigen::Isometry3d& T) const {
    if (!refreshed_) return true;
    const Eigen::Isometry3d D = T * T_ref_.inverse();
    const double moved =
        (D * c_ref_ - c_ref_).norm() + Eigen::AngleAxisd(D.linear()).angle() * r_ref_;
    return moved > margin();
  }
  double margin() const { return s_.max_correspondence_distance; }

  void refresh(const Eigen::Isometry3d& T) {
    const auto& src = *p_.source;
    const double wide = s_.max_correspondence_distance + margin();
    std::vector<std::uint8_t> near(n_, 0);
    parallel_for(n_, s_.num_threads, [&](std::size_t i) {
      double d2;
      near[i] = p_.target_tree->nearest(T * src[i], wide * wide, &d2) >= 0;
    });
    active_.clear();
    for (std::size_t i = 0; i < n_; ++i) {
      if (near[i])
        active_.push_back(static_cast<int>(i));
      else
        pairs_.target[i] = -1, pairs_.e2[i] = -1;
    }
    c_ref_.setZero();
    for (std::size_t i = 0; i < n_; ++i) c_ref_ += T * src[i];
    c_ref_ /= static_cast<double>(std::max<std::size_t>(n_, 1));
    r_ref_ = 0;
    for (std::size_t i = 0; i < n_; ++i) r_ref_ = std::max(r_ref_, (T * src[i] - c_ref_).norm());
    T_ref_ = T;
    refreshed_ = true;
  }

  // Least trimmed squares: keep the best trim_fraction of the usable pairs.
  void keep_best() {
    double threshold = std::numeric_limits<double>::infinity();
    if (s_.trim_fraction < 1.0) {
      scratch_.clear();
      for (std::size_t i = 0; i < n_; ++i)
        if (pairs_.e2[i] >= 0) scratch_.push_back(pairs_.e2[i]);
      if (!scratch_.empty()) {
        const std::size_t k =
            std::min(scratch_.size() - 1,
                     static_cast<std::size_t>(std::ceil(s_.trim_fraction * scratch_.size())) - 1);
        std::nth_element(scratch_.begin(), scratch_.begin() + k, scratch_.end());
        threshold = scratch_[k];
      }
    }
    pairs_.num_kept = 0;
    pairs_.kept_list.clear();
    for (std::size_t i = 0; i < n_; ++i) {
      pairs_.kept[i] = pairs_.e2[i] >= 0 && pairs_.e2[i] <= threshold;
      if (pairs_.kept[i]) pairs_.kept_list.push_back(static_cast<int>(i));
    }
    pairs_.num_kept = pairs_.kept_list.size();
  }

  // Squared residual norm of pair i at T (whitened for GICP/PICP/NDT); -1 if unusable: no
  // match, or (surface_support_gate) a source point beyond the extent of its target patch.
  // Weighted terms use the weight cached at the matching pose: the Gauss-Newton model's
  // cost, also for the LM acceptance test.
  double residual_sq(const Eigen::Isometry3d& T, std::size_t i) const {
    const int j = pairs_.target[i];
    if (j < 0) return -1;
    if (s_.surface_support_gate > 0) {
      const LocalSurface& st = p_.target_surfaces->at(j);
      if (!st.valid) return -1;
      const double g = s_.surface_support_gate;
      if ((st.support * (T * (*p_.source)[i] - st.mean)).squaredNorm() > g * g) return -1;
    }
    return Term::error(context(), T, i, j);
  }

  const IcpProblem& p_;
  const RegistrationSettings& s_;
  std::size_t n_;
  RobustKernel kernel_ = RobustKernel::kNone;
  PairSet pairs_;
  std::vector<int> needed_;
  std::vector<double> scratch_;
  std::vector<int> active_;
  bool refreshed_ = false;
  Eigen::Isometry3d T_ref_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d c_ref_ = Eigen::Vector3d::Zero();
  double r_ref_ = 0;
};

// Solves (H + lambda diag(H)) d = -b over the active DOF. With `degeneracy_aware`, only in
// the subspace the point-to-plane information constrains (rotations scaled by the lever arm,
// eigenvalues above ratio x largest): along degenerate directions the pose keeps its initial
// guess instead of drifting with sampling noise. False if the solution is not finite.
// `held`: directions (about the pivot, unit) the step must not move along.
bool solve_step(const LinearSystem& sys, double lambda, const RegistrationSettings& s, double lever,
                const std::vector<Vector6d>& held, Vector6d* delta) {
  static const int kAll[6] = {0, 1, 2, 3, 4, 5};
  static const int kFour[4] = {0, 1, 2, 5};
  const int* idx = s.four_dof ? kFour : kAll;
  const int n = s.four_dof ? 4 : 6;
  const double L = std::max(lever, 1.0);
  auto scale = [&](int k) { return idx[k] < 3 ? 1.0 : L; };
  Eigen::MatrixXd A(n, n), P(n, n);
  Eigen::VectorXd g(n);
  double max_diag = 0;
  for (int i = 0; i < n; ++i)
    max_diag = std::max(max_diag, sys.H(idx[i], idx[i]) / (scale(i) * scale(i)));
  for (int i = 0; i < n; ++i) {
    g(i) = -sys.b(idx[i]) / scale(i);
    for (int j = 0; j < n; ++j) {
      A(i, j) = sys.H(idx[i], idx[j]) / (scale(i) * scale(j));
      P(i, j) = sys.Hp(idx[i], idx[j]) / (scale(i) * scale(j));
    }
  }
  for (int i = 0; i < n; ++i) A(i, i) += lambda * A(i, i) + 1e-12 * max_diag;
  // The step lives in the span B of the directions not held; with degeneracy_aware, only in
  // the part of B that the point-to-plane information constrains.
  std::vector<double> scales(n);
  for (int i = 0; i < n; ++i) scales[i] = scale(i);
  const Eigen::MatrixXd B =
      complement_basis(held_basis(held, std::vector<int>(idx, idx + n), scales), n);
  Eigen::VectorXd x;
  if (s.degeneracy_aware && P.trace() > 0) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(B.transpose() * P * B);
    const double lmax = es.eigenvalues().maxCoeff();
    std::vector<int> keep;
    for (int k = 0; k < static_cast<int>(B.cols()); ++k)
      if (es.eigenvalues()(k) > s.degeneracy_ratio * lmax) keep.push_back(k);
    Eigen::MatrixXd V(n, keep.size());
    for (std::size_t k = 0; k < keep.size(); ++k) V.col(k) = B * es.eigenvectors().col(keep[k]);
    const Eigen::MatrixXd Ar = V.transpose() * A * V;
    x = V * Ar.ldlt().solve(V.transpose() * g);
  } else if (B.cols() < n) {
    x = B * (B.transpose() * A * B).ldlt().solve(B.transpose() * g);
  } else {
    x = A.ldlt().solve(g);
  }
  if (!x.allFinite()) return false;
  delta->setZero();
  for (int i = 0; i < n; ++i) (*delta)(idx[i]) = x(i) / scale(i);
  return true;
}

std::string fmt(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

/// Horizontal spread of the kept pairs at T: extents (sqrt(12) sigma) along the principal
/// axes, and the directions a strip narrower than min_overlap_extent cannot observe.
struct StripShape {
  double length = 0, width = 0;
  Eigen::Vector2d short_axis = Eigen::Vector2d::UnitX();
  std::vector<Vector6d> held;
};
template <class Term>
StripShape strip_shape(const Loop<Term>& loop, const Eigen::Isometry3d& T,
                       const RegistrationSettings& s) {
  StripShape out;
  const PairSet& pr = loop.pairs();
  const std::vector<Eigen::Vector3d>& source = *loop.problem().source;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  Eigen::Matrix2d C = Eigen::Matrix2d::Zero();
  std::size_t n = 0;
  for (std::size_t i = 0; i < loop.size(); ++i)
    if (pr.kept[i]) c += (T * source[i]).head<2>(), ++n;
  if (n < 2) return out;
  c /= static_cast<double>(n);
  for (std::size_t i = 0; i < loop.size(); ++i)
    if (pr.kept[i]) {
      const Eigen::Vector2d d = (T * source[i]).head<2>() - c;
      C += d * d.transpose();
    }
  C /= static_cast<double>(n);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(C);  // ascending
  out.width = std::sqrt(12.0 * std::max(0.0, es.eigenvalues()(0)));
  out.length = std::sqrt(12.0 * std::max(0.0, es.eigenvalues()(1)));
  out.short_axis = es.eigenvectors().col(0);
  if (s.min_overlap_extent > 0 && out.width < s.min_overlap_extent) {
    const Eigen::Vector2d a = out.short_axis, l = es.eigenvectors().col(1);
    Vector6d along, yaw, tilt;
    along << a.x(), a.y(), 0, 0, 0, 0;
    yaw << 0, 0, 0, 0, 0, 1;
    tilt << 0, 0, 0, l.x(), l.y(), 0;  // rotation about the long axis tilts the short one
    out.held = {along, yaw};
    if (!s.four_dof) out.held.push_back(tilt);
  }
  return out;
}

/// A failure that ends the registration (status and human text), or none.
struct Stop {
  RegistrationStatus status = RegistrationStatus::kConverged;
  std::string why;
  bool stopped() const { return !why.empty(); }
};

/// Whether the pairs of this iteration are enough to go on.
Stop check_pairs(const PairSet& pairs, const RegistrationSettings& s) {
  if (pairs.found == 0)
    return {RegistrationStatus::kNoOverlap, "no correspondences within " +
                                                fmt(s.max_correspondence_distance) +
                                                " m: the clouds do not overlap at this guess"};
  if (pairs.num_kept < static_cast<std::size_t>(std::max(6, s.min_correspondences)))
    return {RegistrationStatus::kTooFewCorrespondences,
            "only " + std::to_string(pairs.num_kept) + " usable correspondences (minimum " +
                std::to_string(s.min_correspondences) + ")"};
  return {};
}

/// Semi-PICP's step: the closed-form (Kabsch) alignment of the transformed source points
/// onto their foot points, as in standard ICP. Sets *converged when the move is below the
/// tolerances.
template <class Term>
Stop closed_form_step(const Loop<Term>& loop, const RegistrationSettings& s, Eigen::Isometry3d* T,
                      bool* converged) {
  std::vector<Eigen::Vector3d> p, f;
  loop.foot_points(*T, &p, &f);
  const Eigen::Isometry3d D = closed_form_alignment(p, f, s.four_dof);  // q -> foot points
  const Eigen::Isometry3d T_new = D * *T;
  if (!T_new.matrix().allFinite())
    return {RegistrationStatus::kNumericalFailure, "non-finite closed-form solution"};
  *T = T_new;
  if (D.translation().norm() < s.translation_tolerance &&
      Eigen::AngleAxisd(D.linear()).angle() < s.rotation_tolerance)
    *converged = true;
  return {};
}

/// Levenberg-Marquardt steps on this iteration's correspondences (inner_iterations of them:
/// the nearest-neighbour search is the expensive part, the normal equations are cheap).
/// A step is accepted if it does not raise the cost; lambda is adapted across calls. No
/// decrease possible (or a negligible one) right after matching means a (local) minimum:
/// *converged.
struct LevenbergMarquardt {
  double lambda = 1e-6;

  template <class Term>
  Stop steps(const Loop<Term>& loop, const Eigen::Vector3d& pivot, double lever,
             const std::vector<Vector6d>& held, const RegistrationSettings& s, Eigen::Isometry3d* T,
             bool* converged) {
    for (int inner = 0; inner < std::max(1, s.inner_iterations); ++inner) {
      const LinearSystem sys = loop.linearize(*T, pivot);
      if (!sys.H.allFinite() || !std::isfinite(sys.cost))
        return {RegistrationStatus::kNumericalFailure, "non-finite normal equations"};
      Vector6d delta = Vector6d::Zero();
      const bool accepted = damped_step(loop, sys, pivot, lever, held, s, T, &delta);
      const bool small = delta.head<3>().norm() < s.translation_tolerance &&
                         delta.tail<3>().norm() < s.rotation_tolerance;
      if (inner == 0 && (!accepted || small)) *converged = true;
      if (!accepted || small) break;
    }
    return {};
  }

  // Up to 10 tries of the step with growing damping until the cost does not rise.
  template <class Term>
  bool damped_step(const Loop<Term>& loop, const LinearSystem& sys, const Eigen::Vector3d& pivot,
                   double lever, const std::vector<Vector6d>& held, const RegistrationSettings& s,
                   Eigen::Isometry3d* T, Vector6d* delta) {
    for (int attempt = 0; attempt < 10; ++attempt) {
      if (!solve_step(sys, lambda, s, lever, held, delta)) {
        lambda *= 10;
        continue;
      }
      const Eigen::Isometry3d T_new = pivot_update(*T, *delta, pivot);
      const double c_new = loop.cost(T_new);
      if (std::isfinite(c_new) && c_new <= sys.cost) {
        *T = T_new;
        lambda = std::max(lambda * 0.1, 1e-9);
        return true;
      }
      lambda *= 10;
    }
    return false;
  }
};

/// Correspondences flipping between a few sets make the pose cycle (or wander within a tiny
/// ball) with a step larger than the tolerance: returning to one of the last 8 poses, or
/// staying within 30x the tolerances over the last 8 searches, is convergence too.
class CycleDetector {
 public:
  explicit CycleDetector(const RegistrationSettings& s) : s_(s) {}
  bool cycling(const Eigen::Isometry3d& T) const {
    auto close = [&](const Eigen::Isometry3d& A, double f) {
      const Eigen::Isometry3d D = A * T.inverse();
      return D.translation().norm() < f * s_.translation_tolerance &&
             Eigen::AngleAxisd(D.linear()).angle() < f * s_.rotation_tolerance;
    };
    for (std::size_t k = 2; k <= 8 && k <= history_.size(); ++k)
      if (close(history_[history_.size() - k], 1.0)) return true;
    if (history_.size() < 8) return false;
    for (std::size_t k = 1; k <= 8; ++k)
      if (!close(history_[history_.size() - k], 30.0)) return false;
    return true;
  }
  void push(const Eigen::Isometry3d& T) { history_.push_back(T); }

 private:
  const RegistrationSettings& s_;
  std::vector<Eigen::Isometry3d> history_;  // recent poses
};

// Strip overlaps: the patches of a strip about a metre wide are tilted along it by the pings'
// small disagreements, so the plane-based optimum under-reads the vertical offset
// (docs/registration.md). The observable vertical offset is then taken as the median height
// of the matched source points above their target patches (a 2.5-D height difference).
template <class Term>
void reread_strip_height(Loop<Term>& loop, const RegistrationSettings& s, Eigen::Isometry3d* T) {
  if (s.min_overlap_extent <= 0) return;
  loop.match(*T);
  const StripShape strip = strip_shape(loop, *T, s);
  if (strip.held.empty()) return;
  const double dz = loop.median_height_above_patches(*T, strip.short_axis);
  if (std::isfinite(dz)) T->pretranslate(Eigen::Vector3d(0, 0, -dz));
}

// Covariance at the solution: the method's own Hessian about the pairs' centroid scaled by
// its residual variance, or the point-to-plane model of the matched planes.
template <class Term>
RegistrationCovariance solution_covariance(const Loop<Term>& loop, const Eigen::Isometry3d& T,
                                           const std::vector<PlaneObservation>& obs,
                                           const StripShape& strip, const RegistrationSettings& s) {
  CovarianceOptions co;
  co.four_dof = s.four_dof;
  co.degeneracy_ratio = s.degeneracy_ratio;
  co.degenerate_variance = s.degenerate_variance;
  co.scale = s.covariance_scale;
  co.blocks = s.covariance_blocks;
  co.held = strip.held;
  if (s.covariance_model != CovarianceModel::kHessian)
    return point_to_plane_covariance(obs, s.covariance_model == CovarianceModel::kCensi, co);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double lever2 = 0;
  for (const auto& o : obs) c += o.q;
  c /= std::max<double>(1, obs.size());
  for (const auto& o : obs) lever2 += (o.q - c).squaredNorm();
  const LinearSystem sc = loop.linearize(T, c);
  const double nk = static_cast<double>(loop.pairs().num_kept);
  const double sigma2 =
      2.0 * sc.cost / std::max(1.0, Term::kResidualDim * nk - (s.four_dof ? 4 : 6));
  RegistrationCovariance cov = sandwich_covariance(
      sc.H, sigma2 * sc.H, c, std::sqrt(lever2 / std::max<double>(1, obs.size())), co);
  cov.residual_variance = sigma2;
  return cov;
}

// Statistics, Hessian and covariance at the solution T (correspondences matched again).
template <class Term>
RegistrationResult solution(Loop<Term>& loop, const Eigen::Isometry3d& T, int iterations,
                            bool converged, const RegistrationSettings& s) {
  RegistrationResult result;
  result.iterations = iterations;
  result.T_target_source = T;
  const IcpProblem& problem = loop.problem();
  loop.match(T);
  const PairSet& pairs = loop.pairs();
  if (pairs.num_kept < static_cast<std::size_t>(std::max(6, s.min_correspondences))) {
    result.status = RegistrationStatus::kTooFewCorrespondences;
    result.failure =
        "only " + std::to_string(pairs.num_kept) + " usable correspondences at the solution";
    return result;
  }
  const LinearSystem final_sys = loop.linearize(T, Eigen::Vector3d::Zero());
  double sum_d2 = 0, sum_e2 = 0;
  std::vector<PlaneObservation> obs;
  obs.reserve(pairs.num_kept);
  std::vector<int> kept_targets;
  for (std::size_t i = 0; i < loop.size(); ++i)
    if (pairs.kept[i]) kept_targets.push_back(pairs.target[i]);
  problem.target_surfaces->ensure(kept_targets, s.num_threads);
  for (std::size_t i = 0; i < loop.size(); ++i) {
    if (!pairs.kept[i]) continue;
    sum_d2 += pairs.sq_dist[i];
    sum_e2 += pairs.e2[i];
    const int j = pairs.target[i];
    const LocalSurface& st = problem.target_surfaces->at(j);
    if (!st.valid) continue;
    const Eigen::Vector3d q = T * (*problem.source)[i];
    obs.push_back({q, st.normal, st.normal.dot(q - (*problem.target)[j]), j});
  }
  const double nk = static_cast<double>(pairs.num_kept);
  result.num_inliers = pairs.num_kept;
  result.inlier_ratio = nk / static_cast<double>(loop.size());
  result.rms_distance = std::sqrt(sum_d2 / nk);
  result.final_error = std::sqrt(sum_e2 / nk);
  result.H = final_sys.H;
  const StripShape strip = strip_shape(loop, T, s);
  result.overlap_length = strip.length;
  result.overlap_width = strip.width;
  result.overlap_short_axis = strip.short_axis;
  result.strip_degenerate = !strip.held.empty();
  const RegistrationCovariance cov = solution_covariance(loop, T, obs, strip, s);
  result.covariance = cov.covariance;
  result.degenerate_directions = cov.degenerate_directions;
  result.residual_variance = cov.residual_variance;
  result.converged = converged;
  result.status = converged ? RegistrationStatus::kConverged : RegistrationStatus::kIterationLimit;
  if (!converged)
    result.failure = "no convergence in " + std::to_string(s.max_iterations) + " iterations";
  return result;
}

// The loop for one term: match, then a minimisation step on those matches (LM, or the closed
// form for semi-PICP), until converged or max_iterations; then the solution's statistics.
template <class Term>
RegistrationResult align(const IcpProblem& problem, const Eigen::Isometry3d& T_init,
                         const RegistrationSettings& s, bool closed_form) {
  Loop<Term> loop(problem, s);
  Eigen::Isometry3d T = T_init;
  LevenbergMarquardt lm;
  CycleDetector cycles(s);
  bool converged = false;
  int it = 0;
  for (; it < s.max_iterations && !converged; ++it) {
    loop.match(T);
    Stop stop = check_pairs(loop.pairs(), s);
    if (!stop.stopped()) {
      double lever = 1;
      const Eigen::Vector3d pivot = loop.pivot(T, &lever);
      const StripShape strip = strip_shape(loop, T, s);
      stop = closed_form ? closed_form_step(loop, s, &T, &converged)
                         : lm.steps(loop, pivot, lever, strip.held, s, &T, &converged);
    }
    if (stop.stopped()) {
      RegistrationResult failed;
      failed.status = stop.status;
      failed.failure = stop.why;
      failed.iterations = it;
      return failed;
    }
    if (!converged) converged = cycles.cycling(T);
    cycles.push(T);
  }
  reread_strip_height(loop, s, &T);
  return solution(loop, T, it, converged, s);
}

}  // namespace

Eigen::Isometry3d closed_form_alignment(const std::vector<Eigen::Vector3d>& p,
                                        const std::vector<Eigen::Vector3d>& f, bool four_dof) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (p.empty() || p.size() != f.size()) return T;
  Eigen::Vector3d cp = Eigen::Vector3d::Zero(), cf = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) cp += p[i], cf += f[i];
  cp /= static_cast<double>(p.size());
  cf /= static_cast<double>(p.size());
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (four_dof) {
    double sxx = 0, sxy = 0;  // yaw maximising sum of (f - cf) . Rz (p - cp)
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector3d a = p[i] - cp, b = f[i] - cf;
      sxx += a.x() * b.x() + a.y() * b.y();
      sxy += a.x() * b.y() - a.y() * b.x();
    }
    R = Eigen::AngleAxisd(std::atan2(sxy, sxx), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  } else {
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) S += (f[i] - cf) * (p[i] - cp).transpose();
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
    if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) D(2, 2) = -1;
    R = svd.matrixU() * D * svd.matrixV().transpose();
  }
  T.linear() = R;
  T.translation() = cf - R * cp;
  return T;
}

RegistrationResult align_icp_family(IcpFactorType type, const IcpProblem& problem,
                                    const Eigen::Isometry3d& T_init,
                                    const RegistrationSettings& s) {
  switch (type) {
    case IcpFactorType::kPointToPoint:
      return align<icp::PointToPointTerm>(problem, T_init, s, false);
    case IcpFactorType::kPointToPlane:
      return align<icp::PointToPlaneTerm>(problem, T_init, s, false);
    case IcpFactorType::kGicp:
      return align<icp::GicpTerm>(problem, T_init, s, false);
    case IcpFactorType::kNdt:
      return align<icp::NdtTerm>(problem, T_init, s, false);
    case IcpFactorType::kPicp:
      return align<icp::PicpTerm>(problem, T_init, s, false);
    case IcpFactorType::kSemiPicp:
      return align<icp::PicpTerm>(problem, T_init, s, true);
  }
  return align<icp::GicpTerm>(problem, T_init, s, false);
}

}  // namespace slam
