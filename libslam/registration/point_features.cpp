#include "registration/point_features.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <unordered_map>

#include "core/parallel.hpp"

namespace slam {

constexpr double kPiApprox = 3.14159265358979323846;

PointCloud voxel_downsample(const PointCloud& cloud, double voxel_size) {
  if (voxel_size <= 0 || cloud.empty()) return cloud;
  const bool with_cov = cloud.has_sensor_covariances();
  std::unordered_map<std::int64_t, int> slot_of;
  slot_of.reserve(cloud.size());
  std::vector<Eigen::Vector3d> sum;
  std::vector<Eigen::Matrix3d> cov_sum;
  std::vector<int> count;
  const double inv = 1.0 / voxel_size;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    // 21 bits per axis, offset so that negative cells pack too.
    auto cell = [&](double v) {
      return (static_cast<std::int64_t>(std::floor(v * inv)) + (1 << 20)) & 0x1FFFFF;
    };
    const std::int64_t key = (cell(p.x()) << 42) | (cell(p.y()) << 21) | cell(p.z());
    auto [it, inserted] = slot_of.emplace(key, static_cast<int>(sum.size()));
    if (inserted) {
      sum.push_back(Eigen::Vector3d::Zero());
      count.push_back(0);
      if (with_cov) cov_sum.push_back(Eigen::Matrix3d::Zero());
    }
    sum[it->second] += p;
    ++count[it->second];
    if (with_cov) cov_sum[it->second] += cloud.sensor_covariances[i];
  }
  PointCloud out;
  out.points.resize(sum.size());
  if (with_cov) out.sensor_covariances.resize(sum.size());
  for (std::size_t s = 0; s < sum.size(); ++s) {
    out.points[s] = sum[s] / count[s];
    if (with_cov) out.sensor_covariances[s] = cov_sum[s] / (double(count[s]) * count[s]);
  }
  return out;
}

namespace {

// Surface from the count, mean and (population) covariance of a neighbourhood.
// `support_floor` [m]: least in-plane standard deviation the support gate assumes.
LocalSurface surface_from_moments(int count, const Eigen::Vector3d& mean, const Eigen::Matrix3d& C,
                                  double plane_epsilon, double support_floor = 0) {
  LocalSurface s;
  if (count < 5) return s;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(C);
  const Eigen::Matrix3d V = es.eigenvectors();  // ascending eigenvalues
  s.normal = V.col(0);
  if (s.normal.z() < 0) s.normal = -s.normal;
  s.mean = mean;
  s.normal_variance = std::max(0.0, es.eigenvalues()(0));
  s.covariance = V * Eigen::Vector3d(plane_epsilon, 1.0, 1.0).asDiagonal() * V.transpose();
  const double f2 = std::max(support_floor * support_floor, 1e-12);
  const double l1 = std::max(es.eigenvalues()(1), f2), l2 = std::max(es.eigenvalues()(2), f2);
  s.support.row(0) = V.col(1).transpose() / std::sqrt(l1);
  s.support.row(1) = V.col(2).transpose() / std::sqrt(l2);
  s.valid = es.eigenvalues()(1) > 0 && std::isfinite(s.normal_variance);
  return s;
}

std::int64_t pack_key(std::int64_t x, std::int64_t y, std::int64_t z) {
  const std::int64_t m = 0x1FFFFF, o = 1 << 20;
  return (((x + o) & m) << 42) | (((y + o) & m) << 21) | ((z + o) & m);
}

}  // namespace

LocalSurface fit_local_surface(const std::vector<Eigen::Vector3d>& points, const int* neighbors,
                               int count, double plane_epsilon) {
  if (count < 5) return LocalSurface();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int k = 0; k < count; ++k) mean += points[neighbors[k]];
  mean /= count;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3d d = points[neighbors[k]] - mean;
    C += d * d.transpose();
  }
  return surface_from_moments(count, mean, C / (count - 1), plane_epsilon);
}

SurfaceModel::SurfaceModel(const std::vector<Eigen::Vector3d>& points, const KdTree& tree,
                           int num_neighbors, double plane_epsilon, double voxel,
                           double support_floor)
    : points_(points),
      tree_(tree),
      k_(std::max(5, num_neighbors)),
      eps_(plane_epsilon),
      support_floor_(support_floor) {
  if (voxel < 0 && !points.empty()) {
    // Edge such that a 3x3 block of a 2.5-D surface holds ~k points: 9 v^2 = pi r_k^2, with
    // r_k the median distance to the k-th neighbour over a deterministic sample.
    std::vector<double> rk;
    const std::size_t stride = std::max<std::size_t>(1, points.size() / 200);
    int nb[64];
    double d2[64];
    const int k = std::min(k_, 64);
    for (std::size_t i = 0; i < points.size(); i += stride) {
      const int found = tree.knn(points[i], k, nb, d2);
      if (found == k) rk.push_back(std::sqrt(d2[k - 1]));
    }
    if (!rk.empty()) {
      std::nth_element(rk.begin(), rk.begin() + rk.size() / 2, rk.end());
      voxel = std::max(1e-3, rk[rk.size() / 2] * std::sqrt(kPiApprox) / 3.0);
    } else {
      voxel = 0;
    }
  }
  voxel_ = std::max(0.0, voxel);
  if (voxel_ > 0) {
    origin_ = points.front();
    const double inv = 1.0 / voxel_;
    slot_of_.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d d = (points[i] - origin_) * inv;
      const std::int64_t key = pack_key(static_cast<std::int64_t>(std::floor(d.x())),
                                        static_cast<std::int64_t>(std::floor(d.y())),
                                        static_cast<std::int64_t>(std::floor(d.z())));
      auto [it, inserted] = slot_of_key_.emplace(key, static_cast<int>(key_of_slot_.size()));
      if (inserted) {
        key_of_slot_.push_back(key);
        first_point_of_slot_.push_back(static_cast<int>(i));
        moments_.resize(moments_.size() + 10, 0.0);
      }
      slot_of_[i] = it->second;
      double* m = &moments_[10 * it->second];
      const Eigen::Vector3d p = points[i] - origin_;
      m[0] += 1;
      m[1] += p.x(), m[2] += p.y(), m[3] += p.z();
      m[4] += p.x() * p.x(), m[5] += p.x() * p.y(), m[6] += p.x() * p.z();
      m[7] += p.y() * p.y(), m[8] += p.y() * p.z(), m[9] += p.z() * p.z();
    }
    surfaces_.resize(key_of_slot_.size());
    state_.assign(key_of_slot_.size(), 0);
  } else {
    surfaces_.resize(points.size());
    state_.assign(points.size(), 0);
  }
}

LocalSurface SurfaceModel::compute(int slot) const {
  if (voxel_ <= 0) {
    int nb[64];
    double d2[64];
    const int found = tree_.knn(points_[slot], std::min(k_, 64), nb, d2);
    return fit_local_surface(points_, nb, found, eps_);
  }
  const std::int64_t key = key_of_slot_[slot];
  const std::int64_t o = 1 << 20;
  const std::int64_t x = ((key >> 42) & 0x1FFFFF) - o, y = ((key >> 21) & 0x1FFFFF) - o,
                     z = (key & 0x1FFFFF) - o;
  double m[10] = {0};
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = slot_of_key_.find(pack_key(x + dx, y + dy, z + dz));
        if (it == slot_of_key_.end()) continue;
        const double* v = &moments_[10 * it->second];
        for (int c = 0; c < 10; ++c) m[c] += v[c];
      }
  const double n = m[0];
  if (n < 5) return LocalSurface();
  const Eigen::Vector3d mean(m[1] / n, m[2] / n, m[3] / n);
  Eigen::Matrix3d C;
  C << m[4] / n, m[5] / n, m[6] / n, m[5] / n, m[7] / n, m[8] / n, m[6] / n, m[8] / n, m[9] / n;
  C -= mean * mean.transpose();
  C *= n / (n - 1);
  // A block whose points lie on one line (pings stacked over a short strip: soundings
  // centimetres apart across, a few centimetres of spread along) has almost no in-plane
  // spread along the track, and the support gate would reject a point a decimetre beside
  // it; support_floor_ (e.g. half a voxel; a filled block has 3 v / sqrt(12) = 0.87 v)
  // binds only for such thin patches.
  return surface_from_moments(static_cast<int>(n), mean + origin_, C, eps_, support_floor_);
}

int SurfaceModel::point_in_voxel_of(const Eigen::Vector3d& q) const {
  if (voxel_ <= 0) return -1;
  const Eigen::Vector3d d = (q - origin_) / voxel_;
  const auto it = slot_of_key_.find(pack_key(static_cast<std::int64_t>(std::floor(d.x())),
                                             static_cast<std::int64_t>(std::floor(d.y())),
                                             static_cast<std::int64_t>(std::floor(d.z()))));
  return it == slot_of_key_.end() ? -1 : first_point_of_slot_[it->second];
}

void SurfaceModel::ensure(const std::vector<int>& indices, int threads) {
  pending_.clear();
  for (int i : indices) {
    if (i < 0) continue;
    const int s = slot(i);
    if (state_[s]) continue;
    state_[s] = 1;
    pending_.push_back(s);
  }
  parallel_for(pending_.size(), threads,
               [&](std::size_t n) { surfaces_[pending_[n]] = compute(pending_[n]); });
  computed_ += pending_.size();
}

void SurfaceModel::ensure_all(int threads) {
  std::vector<int> all(points_.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  ensure(all, threads);
}

}  // namespace slam
