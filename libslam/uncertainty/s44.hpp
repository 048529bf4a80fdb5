#pragma once
// IHO S-44 Edition 6.0 (2020) uncertainty limits at 95 %, and the best order a depth meets.
//   TVU limit = sqrt(a^2 + (b d)^2), d the depth [m];
//   Exclusive (a, b) = (0.15, 0.0075), THU 1 m;  Special (0.25, 0.0075), THU 2 m;
//   Order 1a and 1b (0.5, 0.013), THU 5 m + 5 % d;  Order 2 (1.0, 0.023), THU 20 m + 10 % d.
// Orders 1a and 1b differ in feature search and coverage, not in their uncertainty limits:
// a cell that meets one meets the other, and the best order is reported as 1a.
#include <array>
#include <cstddef>
#include <vector>

namespace slam {

enum class S44Order { kExclusive = 0, kSpecial, kOrder1a, kOrder1b, kOrder2, kNone };
constexpr int kS44Orders = 5;  ///< orders above, kNone excluded
const char* s44_name(
    S44Order order);  ///< "exclusive", "special", "order_1a", "order_1b", "order_2", "none"

double s44_tvu_limit(S44Order order, double depth);  ///< [m] at depth [m]
double s44_thu_limit(S44Order order, double depth);  ///< [m]
/// The most stringent order whose THU and TVU limits both hold (kNone if not even Order 2).
S44Order best_s44_order(double depth, double thu, double tvu);

/// Share of graded cells meeting each order (cumulative: a cell meeting Special meets every
/// order below it too), indexed by S44Order.
struct S44Shares {
  std::size_t cells = 0;
  std::array<double, kS44Orders> meets{};
};
S44Shares s44_shares(const std::vector<S44Order>& best_per_cell);

}  // namespace slam
