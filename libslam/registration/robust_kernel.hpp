#pragma once
// Robust kernels on a residual norm s (metres, or sigmas for whitened residuals):
// rho(s) for the cost and the IRLS weight w(s) = rho'(s) / s.
#include <cmath>
#include <string>

#include "core/enum_names.hpp"

namespace slam {

enum class RobustKernel { kNone, kHuber, kCauchy, kGemanMcClure };
template <>
struct EnumNames<RobustKernel> {
  static const std::vector<std::pair<RobustKernel, const char*>>& list() {
    static const std::vector<std::pair<RobustKernel, const char*>> l = {
        {RobustKernel::kNone, "none"},
        {RobustKernel::kHuber, "huber"},
        {RobustKernel::kCauchy, "cauchy"},
        {RobustKernel::kGemanMcClure, "geman-mcclure"}};
    return l;
  }
};

/// rho of a squared norm s2 = s^2 (rho(s) = s^2 / 2 for kNone).
inline double robust_cost(RobustKernel k, double s2, double scale) {
  const double c2 = scale * scale;
  switch (k) {
    case RobustKernel::kNone:
      return 0.5 * s2;
    case RobustKernel::kHuber: {
      const double s = std::sqrt(s2);
      return s <= scale ? 0.5 * s2 : scale * s - 0.5 * c2;
    }
    case RobustKernel::kCauchy:
      return 0.5 * c2 * std::log1p(s2 / c2);
    case RobustKernel::kGemanMcClure:
      return 0.5 * s2 / (1.0 + s2 / c2);
  }
  return 0.5 * s2;
}

/// IRLS weight at squared norm s2.
inline double robust_weight(RobustKernel k, double s2, double scale) {
  const double c2 = scale * scale;
  switch (k) {
    case RobustKernel::kNone:
      return 1.0;
    case RobustKernel::kHuber: {
      const double s = std::sqrt(s2);
      return s <= scale ? 1.0 : scale / s;
    }
    case RobustKernel::kCauchy:
      return 1.0 / (1.0 + s2 / c2);
    case RobustKernel::kGemanMcClure: {
      const double d = 1.0 + s2 / c2;
      return 1.0 / (d * d);
    }
  }
  return 1.0;
}

}  // namespace slam
