#include "uncertainty/horizontal_95.hpp"

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>

namespace slam {
namespace {

// P(|e| <= r) for e ~ N(0, diag(1, rho^2)), 0 < rho <= 1. In polar coordinates the radial
// integral is closed: P = 1 / (2 pi rho) * int_0^2pi (1 - exp(-r^2 a / 2)) / a dphi with
// a(phi) = cos^2 phi + sin^2 phi / rho^2.
double inside(double r, double rho) {
  const int steps = 720;
  double sum = 0;
  for (int k = 0; k < steps; ++k) {
    const double phi = (k + 0.5) * 2 * M_PI / steps;
    const double a = std::pow(std::cos(phi), 2) + std::pow(std::sin(phi) / rho, 2);
    sum += (1 - std::exp(-r * r * a / 2)) / a;
  }
  return sum * (2 * M_PI / steps) / (2 * M_PI * rho);
}

constexpr int kTable = 101;  // rho = 0, 0.01, ..., 1

// k(rho): r95 = sigma_major * k(sigma_minor / sigma_major), solved once by bisection.
const std::array<double, kTable>& table() {
  static const std::array<double, kTable> t = [] {
    std::array<double, kTable> k{};
    k[0] = kVertical95;  // flat: one-dimensional
    for (int i = 1; i < kTable; ++i) {
      const double rho = i / double(kTable - 1);
      double lo = 1.5, hi = 2.6;
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (lo + hi);
        (inside(mid, rho) < 0.95 ? lo : hi) = mid;
      }
      k[i] = 0.5 * (lo + hi);
    }
    return k;
  }();
  return t;
}

}  // namespace

double horizontal_radius_95(const Eigen::Matrix2d& C) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(0.5 * (C + C.transpose()),
                                                          Eigen::EigenvaluesOnly);
  const double major = std::sqrt(std::max(0.0, es.eigenvalues()[1]));
  if (!(major > 0)) return 0;
  const double rho = std::sqrt(std::max(0.0, es.eigenvalues()[0])) / major;
  const double x = std::min(1.0, rho) * (kTable - 1);
  const int i = std::min(kTable - 2, static_cast<int>(x));
  const double u = x - i;
  const auto& k = table();
  return major * (k[i] + u * (k[i + 1] - k[i]));
}

}  // namespace slam
