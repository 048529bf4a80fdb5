#include "io/plausibility.hpp"

#include <cmath>

namespace slam {
namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
constexpr std::size_t kFirstShown = 5;
}  // namespace

long GateReport::total() const {
  long n = 0;
  for (const auto& [why, count] : rejected) n += count;
  return n;
}

void GateReport::add(const std::string& reason, const std::string& where) {
  if (first.size() < kFirstShown) first.push_back(where + ": " + reason);
  ++rejected[reason];
}

std::string GateReport::summary() const {
  if (rejected.empty()) return "";
  std::string s = file + ": " + std::to_string(total()) + " implausible value(s) rejected (";
  bool comma = false;
  for (const auto& [why, count] : rejected)
    s += (comma ? ", " : "") + why + ": " + std::to_string(count), comma = true;
  s += "); first at ";
  for (std::size_t i = 0; i < first.size(); ++i) s += (i ? ", " : "") + first[i];
  return s;
}

const char* beam_problem(const Beam& b) {
  using L = PlausibilityLimits;
  if (!std::isfinite(b.along) || !std::isfinite(b.across) || !std::isfinite(b.depth))
    return "beam value not finite";
  if (b.depth < L::kMinDepth || b.depth > L::kMaxDepth) return "beam depth out of range";
  const double h = std::max(1.0, std::abs(static_cast<double>(b.depth)));
  if (std::abs(b.across) > std::tan(L::kMaxSwathAngle * kDegToRad) * h + L::kDistanceMargin)
    return "across-track distance impossible at its depth";
  if (std::abs(b.along) > std::tan(L::kMaxAlongAngle * kDegToRad) * h + L::kDistanceMargin)
    return "along-track distance impossible at its depth";
  return nullptr;
}

const char* nav_problem(const NavSample& n) {
  using L = PlausibilityLimits;
  if (!(std::abs(n.x) <= L::kMaxLocalXY) || !(std::abs(n.y) <= L::kMaxLocalXY))
    return "position out of range";
  if (!(n.depth >= L::kMinDepth && n.depth <= L::kMaxDepth)) return "vehicle depth out of range";
  if (!(std::abs(n.heading_deg) <= 720)) return "heading out of range";
  if (!(std::abs(n.roll_deg) <= 180) || !(std::abs(n.pitch_deg) <= 180))
    return "roll or pitch out of range";
  return nullptr;
}

}  // namespace slam
