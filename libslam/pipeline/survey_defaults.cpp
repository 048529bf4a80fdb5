#include "pipeline/survey_defaults.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace slam {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

double clamp_round(double v, double lo, double hi, double step) {
  return std::clamp(std::round(v / step) * step, lo, hi);
}

// Replaces the setting `key` (or appends it).
void set(std::vector<DerivedSetting>& s, const std::string& key, const std::string& value,
         const std::string& reason) {
  for (DerivedSetting& d : s)
    if (d.key == key) {
      d = {key, value, reason};
      return;
    }
  s.push_back({key, value, reason});
}

// A narrow strip (is_narrow_strip): every line covers less seabed along track than a quarter
// swath. Its pairs overlap in a band one swath long and centimetres to decimetres wide, so the
// along-strip position and yaw are not observable; what the pair measures is the vertical
// offset (and the cross-strip position). Off everywhere else: none of these rules changes a
// survey whose lines are longer than a quarter swath.
void apply_strip_rules(const SurveyGeometry& g, double voxel, std::vector<DerivedSetting>& s) {
  const std::string strip = "narrow strip: a line covers " + num(g.footprint_along) +
                            " m along track, under a quarter of the " + num(g.swath_width) +
                            " m swath; ";
  const double w = g.swath_width;
  set(s, "overlap.cell_size", num(clamp_round(w / 40, 0.05, 8.0, 0.05)),
      strip + "swath / 40 puts 40 cells along the strip, twice overlap.min_shared_cells (20)");
  set(s, "registration.min_overlap_extent", num(clamp_round(w / 4, 0.1, 100.0, 0.1)),
      strip +
          "an overlap narrower than a quarter swath holds its short-axis translation and yaw at "
          "the prediction");
  const double patch = clamp_round(w / 16, 0.05, 4.0, 0.05);
  set(s, "registration.surface_voxel", num(patch),
      strip +
          "swath / 16: a local surface spans many beams across the strip (the automatic "
          "edge assumes soundings spread in both directions)");
  set(s, "registration.surface_support_floor", num(patch / 2),
      strip + "half the surface_voxel: a patch of stacked ping lines accepts points beside it");
  set(s, "registration.degeneracy_ratio", "0.01",
      strip +
          "one seabed profile: a direction with under 1 % of the strongest information is held");
  set(s, "validation.basin_offset", num(clamp_round(g.footprint_along / 2, 0.05, 2.0, 0.05)),
      strip + "the basin test restarts within the strip (half its along-track extent)");
  set(s, "validation.basin_covariance", "false",
      strip +
          "along the strip nothing returns to a basin by design (held); the chi2 basin test "
          "under the registration's covariance judges the pair");
  if (g.vehicle_depth < 1.0) {
    // A surface vessel: its vertical reference is the water surface, and passes over a strip
    // are usually separated in time (here the survey spans time_span).
    constexpr double kTidePerHour = 1.0;  // [m/h] upper end of tide rates
    set(s, "odometry.sigma_z_per_hour", num(kTidePerHour),
        strip + "surface vessel (navigation depth " + num(g.vehicle_depth) +
            " m): passes differ by the tide, up to ~1 m/h");
    const double tide = std::min(3.0, 3 * kTidePerHour * g.time_span / 3600.0);
    set(s, "registration.max_correspondence_distance",
        num(std::max(4 * voxel, std::round(tide * 20) / 20)),
        strip + "max(4 x voxel, 3 x the tide over the survey's " + num(g.time_span / 60) +
            " min, at most 3 m): partners across the vertical offset between passes");
  }
}

// Along track: distance between consecutive pings (along_spacing, track_length) and the
// straight runs (line_length); a run ends where the heading has turned 25 deg from its start.
void measure_track(const Survey& survey, SurveyGeometry& g) {
  std::vector<double> step, runs;
  double run = 0, run_heading = 0;
  bool have_prev = false;
  NavSample prev;
  for (const Ping& p : survey.pings) {
    if (p.time < survey.nav.front().time || p.time > survey.nav.back().time) continue;
    const NavSample n = interpolate_nav(survey.nav, p.time);
    if (have_prev) {
      const double ds = std::hypot(n.x - prev.x, n.y - prev.y);
      step.push_back(ds);
      g.track_length += ds;
      const double turn = std::abs(std::remainder(n.heading_deg - run_heading, 360.0));
      if (turn > 25 || p.time - prev.time > 10) {
        if (run > 0) runs.push_back(run);
        run = 0, run_heading = n.heading_deg;
      } else {
        run += ds;
      }
    } else {
      run_heading = n.heading_deg;
    }
    prev = n, have_prev = true;
  }
  if (run > 0) runs.push_back(run);
  g.along_spacing = median(step);
  // The median of runs longer than two swath widths (turns and transits are short).
  std::vector<double> long_runs;
  for (double r : runs)
    if (r > 2 * g.swath_width) long_runs.push_back(r);
  g.line_length = long_runs.empty() ? median(runs) : median(long_runs);
}

}  // namespace

SurveyGeometry measure_survey(const Survey& survey) {
  SurveyGeometry g;
  g.pings = survey.pings.size();
  g.soundings = survey.sounding_count();
  if (survey.pings.empty() || survey.nav.empty()) return g;
  // At most ~4000 pings evenly spread: the medians settle long before that.
  const std::size_t stride = std::max<std::size_t>(1, survey.pings.size() / 4000);
  std::vector<double> width, spacing, range, water, noise, along_spread;
  std::vector<std::pair<double, double>> xd;  // (across, depth) of one ping
  for (std::size_t i = 0; i < survey.pings.size(); i += stride) {
    const Ping& p = survey.pings[i];
    xd.clear();
    float along_lo = INFINITY, along_hi = -INFINITY;
    for (const Beam& b : p.beams)
      if (b.flag == 0 && std::isfinite(b.across) && std::isfinite(b.depth)) {
        xd.emplace_back(b.across, b.depth);
        if (std::isfinite(b.along))
          along_lo = std::min(along_lo, b.along), along_hi = std::max(along_hi, b.along);
      }
    if (xd.size() < 8) continue;
    along_spread.push_back(along_hi >= along_lo ? along_hi - along_lo : 0.0);
    std::sort(xd.begin(), xd.end());
    const double w = xd.back().first - xd.front().first;
    width.push_back(w);
    spacing.push_back(w / static_cast<double>(xd.size() - 1));
    // Nadir range: the median depth of the soundings nearest the track.
    std::vector<double> near;
    for (const auto& [a, d] : xd)
      if (std::abs(a) < 0.1 * w) near.push_back(d);
    if (near.empty()) continue;
    const double r = median(near);
    range.push_back(r);
    if (p.time >= survey.nav.front().time && p.time <= survey.nav.back().time)
      water.push_back(r + interpolate_nav(survey.nav, p.time).depth);
    std::vector<double> d2;
    for (std::size_t k = 1; k + 1 < xd.size(); ++k)
      d2.push_back(std::abs(xd[k - 1].second - 2 * xd[k].second + xd[k + 1].second));
    noise.push_back(1.4826 * median(d2) / std::sqrt(6.0));
  }
  g.swath_width = median(width);
  g.across_spacing = median(spacing);
  g.range = median(range);
  g.water_depth = water.empty() ? g.range : median(water);
  g.depth_noise = median(noise);
  g.ping_along_spread = median(along_spread);
  g.time_span = survey.pings.back().time - survey.pings.front().time;
  std::vector<double> depth;
  for (std::size_t i = 0; i < survey.nav.size();
       i += std::max<std::size_t>(1, survey.nav.size() / 4000))
    depth.push_back(survey.nav[i].depth);
  g.vehicle_depth = median(depth);
  measure_track(survey, g);
  g.footprint_along = g.line_length + g.ping_along_spread;
  return g;
}

bool is_narrow_strip(const SurveyGeometry& g) {
  return g.swath_width > 0 && g.footprint_along < g.swath_width / 4;
}

std::vector<DerivedSetting> derive_settings(const SurveyGeometry& g) {
  std::vector<DerivedSetting> s;
  if (g.swath_width <= 0 || g.across_spacing <= 0)
    return s;  // nothing measurable: library defaults
  const double spacing =
      std::sqrt(std::max(g.across_spacing, 1e-3) * std::max(g.along_spacing, 1e-3));
  // Registration: downsample to about the survey's own sounding spacing; look for partners
  // within four cells.
  const double voxel = clamp_round(1.1 * spacing, 0.05, 2.0, 0.05);
  s.push_back({"registration.voxel_size", num(voxel),
               "1.1 x the sounding spacing (sqrt(across " + num(g.across_spacing) + " m x along " +
                   num(g.along_spacing) + " m))"});
  s.push_back({"registration.max_correspondence_distance", num(4 * voxel), "4 x the voxel size"});
  s.push_back({"registration.max_iterations", "100", "fixed"});
  s.push_back({"registration.four_dof", "true", "roll and pitch come from the attitude sensor"});
  s.push_back({"registration.degeneracy_ratio", "1e-05",
               "use weak seabed texture too; the basin spread (below) puts what it cannot pin into "
               "the covariance"});
  s.push_back({"graph.dof", "4", "x, y, z, yaw: what dead reckoning gets wrong"});
  // Submaps: long enough to hold a few swath widths of seabed, short enough that the DR
  // bending inside one stays small; never longer than a line.
  double len = std::clamp(2.5 * g.swath_width, 60.0, 300.0);
  if (g.line_length > 0) {
    // Cut each line into equal pieces no longer than `len`.
    const double pieces = std::max(1.0, std::ceil(g.line_length / len - 0.1));
    len = g.line_length / pieces + 1.0;
  }
  s.push_back({"submaps.max_length", num(std::round(len)),
               "about 2.5 swath widths (" + num(g.swath_width) + " m), lines of " +
                   num(g.line_length) + " m cut into equal pieces"});
  // Overlap grid: a twentieth of the swath width, so that a footprint is ~20 cells across.
  const double cell = clamp_round(g.swath_width / 20, 0.25, 8.0, 0.25);
  s.push_back({"overlap.cell_size", num(cell), "swath width / 20"});
  s.push_back({"evaluation.cell_size", num(clamp_round(g.swath_width / 80, 0.25, 4.0, 0.25)),
               "swath width / 80"});
  s.push_back({"output.dem_cell_size", num(clamp_round(g.swath_width / 80, 0.1, 4.0, 0.1)),
               "swath width / 80"});
  // Residual gate: the inlier pairs of a good registration sit within a few times the depth
  // noise; never tighter than the voxel size can resolve.
  const double rms = std::max(0.8, std::max(6 * g.depth_noise, voxel));
  s.push_back({"validation.max_rms_distance", num(rms),
               "max(0.8 m, 6 x the depth noise " + num(g.depth_noise) + " m, the voxel size)"});
  s.push_back({"validation.basin_covariance", "true",
               "the covariance shows the degenerate directions the basin test measures"});
  s.push_back({"validation.basin_offset", "2",
               "restarts 2 m away probe the flat directions of the registration's minimum"});
  s.push_back({"validation.loop_consistency_chi2", "40", "as the presets (docs/results.md)"});
  if (is_narrow_strip(g)) apply_strip_rules(g, voxel, s);
  return s;
}

std::vector<std::string> as_overrides(const std::vector<DerivedSetting>& settings) {
  std::vector<std::string> o;
  for (const DerivedSetting& d : settings) o.push_back(d.key + "=" + d.value);
  return o;
}

std::string as_comment(const SurveyGeometry& g, const std::vector<DerivedSetting>& settings) {
  std::ostringstream s;
  s << "# derived from the survey (no --config): " << g.pings << " pings, " << g.soundings
    << " soundings; swath " << num(g.swath_width) << " m, spacing across " << num(g.across_spacing)
    << " m / along " << num(g.along_spacing) << " m, range " << num(g.range) << " m, water depth "
    << num(g.water_depth) << " m, depth noise " << num(g.depth_noise) << " m, lines "
    << num(g.line_length) << " m, footprint along track " << num(g.footprint_along)
    << " m, vehicle depth " << num(g.vehicle_depth) << " m, time span " << num(g.time_span) << " s"
    << (is_narrow_strip(g) ? " (narrow strip)" : "") << "\n";
  for (const DerivedSetting& d : settings)
    s << "#   " << d.key << " = " << d.value << "  (" << d.reason << ")\n";
  return s.str();
}

}  // namespace slam
