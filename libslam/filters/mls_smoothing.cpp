#include "filters/mls_smoothing.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "filters/grid_index.hpp"
#include "spatial/kdtree.hpp"

namespace slam {
namespace {

// Projection of point `i` onto the local MLS surface; false if it cannot be fitted.
// `near` holds the neighbours' indices; `w` receives their weights.
bool project(const std::vector<Eigen::Vector3d>& pts, const std::vector<int>& near, std::size_t i,
             const MlsConfig& c, std::vector<double>& w, Eigen::Vector3d* out) {
  const Eigen::Vector3d& p = pts[i];
  const double h2 = 0.25 * c.radius * c.radius;
  w.resize(near.size());
  double W = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < near.size(); ++k) {
    w[k] = std::exp(-(pts[near[k]] - p).squaredNorm() / h2);
    W += w[k];
    centroid += w[k] * pts[near[k]];
  }
  centroid /= W;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < near.size(); ++k) {
    const Eigen::Vector3d d = pts[near[k]] - centroid;
    C += w[k] * d * d.transpose();
  }
  // Closed form for the 3 x 3 (the frame needs no more accuracy; the quadric absorbs a tilt).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(C);
  if (es.info() != Eigen::Success) return false;
  Eigen::Vector3d nrm = es.eigenvectors().col(0);  // smallest eigenvalue: the normal
  if (nrm.z() < 0) nrm = -nrm;
  const Eigen::Vector3d e1 = es.eigenvectors().col(2), e2 = nrm.cross(e1);
  const Eigen::Vector3d dp = p - centroid;
  const double up = dp.dot(e1), vp = dp.dot(e2);
  double w_at = 0;  // the plane through the centroid
  if (c.order >= 2) {
    // Weighted least squares for w = a0 + a1 u + a2 v + a3 u^2 + a4 u v + a5 v^2.
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    for (std::size_t k = 0; k < near.size(); ++k) {
      const Eigen::Vector3d d = pts[near[k]] - centroid;
      const double u = d.dot(e1), v = d.dot(e2);
      Eigen::Matrix<double, 6, 1> m;
      m << 1, u, v, u * u, u * v, v * v;
      A.noalias() += w[k] * m * m.transpose();
      b.noalias() += w[k] * d.dot(nrm) * m;
    }
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(A);
    // A neighbourhood along one line (a single ping) cannot fix the quadric: plane then.
    const double cond = ldlt.vectorD().cwiseAbs().minCoeff() / ldlt.vectorD().cwiseAbs().maxCoeff();
    if (ldlt.info() == Eigen::Success && cond > 1e-9) {
      const Eigen::Matrix<double, 6, 1> a = ldlt.solve(b);
      w_at = a(0) + a(1) * up + a(2) * vp + a(3) * up * up + a(4) * up * vp + a(5) * vp * vp;
    }
  }
  *out = centroid + up * e1 + vp * e2 + w_at * nrm;
  return out->allFinite();
}

struct ShiftSum {
  std::size_t moved = 0, kept = 0;
  double sum = 0, max = 0;
  ShiftSum& operator+=(const ShiftSum& o) {
    moved += o.moved, kept += o.kept, sum += o.sum, max = std::max(max, o.max);
    return *this;
  }
};

}  // namespace

MlsResult mls_smooth(PointCloud& cloud, const MlsConfig& c, int threads, NeighbourSearch search) {
  MlsResult r;
  const std::size_t n = cloud.size();
  if (n == 0) return r;
  const std::vector<Eigen::Vector3d> original = cloud.points;
  // Columns of half the radius: two rings of them cover the radius, so the grid always
  // settles the query.
  std::unique_ptr<GridIndex> index;
  std::unique_ptr<KdTree> tree;
  if (search == NeighbourSearch::grid)
    index = std::make_unique<GridIndex>(original, 0.5 * c.radius);
  else
    tree = std::make_unique<KdTree>(original);
  const std::size_t chunks = (n + kParallelChunk - 1) / kParallelChunk;
  std::vector<ShiftSum> partial(chunks);
  parallel_chunks(chunks, threads, [&](std::size_t chunk) {
    std::vector<int> near(c.max_neighbors);
    std::vector<double> d2(c.max_neighbors), w;
    ShiftSum& s = partial[chunk];
    const std::size_t end = std::min(n, (chunk + 1) * kParallelChunk);
    for (std::size_t i = chunk * kParallelChunk; i < end; ++i) {
      // The max_neighbors nearest within the radius (closest first).
      near.resize(c.max_neighbors);
      int found = 0;
      if (index) {
        found = index->knn(original[i], c.max_neighbors, c.radius, 2, near.data(), d2.data());
      } else {
        found = tree->knn(original[i], c.max_neighbors, near.data(), d2.data());
        while (found > 0 && d2[found - 1] > c.radius * c.radius) --found;
      }
      near.resize(std::max(found, 0));
      Eigen::Vector3d q;
      if (found < c.min_neighbors || !project(original, near, i, c, w, &q)) {
        ++s.kept;
        continue;
      }
      const double shift = (q - original[i]).norm();
      if (shift > c.max_shift) {
        ++s.kept;
        continue;
      }
      cloud.points[i] = q;
      ++s.moved, s.sum += shift, s.max = std::max(s.max, shift);
    }
  });
  ShiftSum total;
  for (const ShiftSum& s : partial) total += s;
  r.moved = total.moved, r.kept = total.kept, r.max_applied = total.max;
  r.mean_shift = total.moved ? total.sum / total.moved : 0;
  return r;
}

void validate(const MlsConfig& c, const char* prefix) {
  const std::string p(prefix);
  if (!(c.radius > 0)) throw ConfigError(p + "radius", "must be positive");
  if (c.order != 1 && c.order != 2)
    throw ConfigError(p + "order", "must be 1 (plane) or 2 (quadric)");
  if (c.min_neighbors < 3) throw ConfigError(p + "min_neighbors", "must be at least 3");
  if (c.max_neighbors < c.min_neighbors)
    throw ConfigError(p + "max_neighbors", "must be at least min_neighbors");
  if (!(c.max_shift > 0)) throw ConfigError(p + "max_shift", "must be positive");
}

}  // namespace slam
