#include "uncertainty/s44.hpp"

#include <cmath>

namespace slam {
namespace {
struct Limits {
  double a, b, thu_const, thu_rel;
};
constexpr Limits kLimits[kS44Orders] = {{0.15, 0.0075, 1.0, 0.0},
                                        {0.25, 0.0075, 2.0, 0.0},
                                        {0.5, 0.013, 5.0, 0.05},
                                        {0.5, 0.013, 5.0, 0.05},
                                        {1.0, 0.023, 20.0, 0.10}};
}  // namespace

const char* s44_name(S44Order o) {
  static const char* names[] = {"exclusive", "special", "order_1a", "order_1b", "order_2", "none"};
  return names[static_cast<int>(o)];
}

double s44_tvu_limit(S44Order o, double d) {
  const Limits& l = kLimits[static_cast<int>(o)];
  return std::hypot(l.a, l.b * d);
}

double s44_thu_limit(S44Order o, double d) {
  const Limits& l = kLimits[static_cast<int>(o)];
  return l.thu_const + l.thu_rel * d;
}

S44Order best_s44_order(double depth, double thu, double tvu) {
  for (int k = 0; k < kS44Orders; ++k) {
    const S44Order o = static_cast<S44Order>(k);
    if (thu <= s44_thu_limit(o, depth) && tvu <= s44_tvu_limit(o, depth)) return o;
  }
  return S44Order::kNone;
}

S44Shares s44_shares(const std::vector<S44Order>& best) {
  S44Shares s;
  std::array<std::size_t, kS44Orders> n{};
  for (S44Order o : best) {
    ++s.cells;
    // Limits loosen from Exclusive to Order 2, so meeting order k means meeting every k' > k.
    for (int k = static_cast<int>(o); k < kS44Orders; ++k) ++n[k];
  }
  for (int k = 0; k < kS44Orders; ++k)
    s.meets[k] = s.cells ? static_cast<double>(n[k]) / static_cast<double>(s.cells) : 0.0;
  return s;
}

}  // namespace slam
