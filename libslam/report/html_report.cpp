#include "report/html_report.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <sstream>

#include "core/atomic_file.hpp"
#include "report/map_images.hpp"
#include "report/run_plots.hpp"
#include "report/run_record.hpp"
#include "report/svg_plot.hpp"

namespace slam {
namespace fs = std::filesystem;
namespace {

constexpr int kMapPixels = 1000;     // longer side of the map images [px]
constexpr double kFillPixels = 3;    // holes between pings filled in the pictures [px]
constexpr double kDetailSide = 80;   // [m] side of the zoomed detail
constexpr double kHillshadeZ = 3.0;  // hillshade vertical exaggeration: 10 cm texture on 60 m
                                     // depth shows

std::string fmt(double v, int prec = 3) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

std::string utc(double t) {
  const std::time_t s = static_cast<std::time_t>(std::floor(t));
  std::tm tm{};
  gmtime_r(&s, &tm);
  char b[64];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return b;
}

std::string map_label(const std::string& name) {
  if (name == "dead_reckoning") return "dead reckoning";
  if (name == "optimized") return "optimised";
  if (name == "ground_truth") return "ground truth";
  return name;
}

// Legend bar for a colour ramp over [lo, hi] with its unit.
std::string ramp_legend(const std::vector<ColourStop>& ramp, double lo, double hi,
                        const std::string& label, const std::string& id) {
  std::ostringstream o;
  const int w = 460, h = 46, m = 30;  // [px] size, side margin
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"legend\" width=\"" << w << "\" height=\""
    << h << "\"><defs><linearGradient id=\"" << id << "\">";
  for (const ColourStop& s : ramp)
    o << "<stop offset=\"" << fmt(s.t * 100, 1) << "%\" stop-color=\"" << hex_colour(s) << "\"/>";
  o << "</linearGradient></defs><rect x=\"" << m << "\" y=\"4\" width=\"" << w - 2 * m
    << "\" height=\"14\" fill=\"url(#" << id << ")\" stroke=\"#888\"/>";
  for (int k = 0; k <= 4; ++k) {
    const double x = m + k * (w - 2 * m) / 4.0;
    o << "<text x=\"" << fmt(x, 1) << "\" y=\"32\" text-anchor=\"middle\">"
      << fmt(lo + k * (hi - lo) / 4, 2) << "</text>";
  }
  o << "<text x=\"" << w / 2 << "\" y=\"44\" text-anchor=\"middle\">" << escape_xml(label)
    << "</text></svg>";
  return o.str();
}

// The box of a map picture, at most 720 px tall (a narrow survey stays on the screen).
std::string map_div(const MapView& v) {
  const double max_width = 720.0 * v.width / std::max(1, v.height);
  return "<div class=\"map\" style=\"max-width:" + fmt(max_width, 0) + "px\">";
}

// The run's GeoTIFFs the report draws: depth and consistency error, dead reckoning and
// optimised.
struct MapFiles {
  explicit MapFiles(const fs::path& dir)
      : dem_dr(dir / "dem_dr.tif"),
        dem(dir / "dem.tif"),
        c_dr(dir / "consistency_dr.tif"),
        c_opt(dir / "consistency.tif") {}
  fs::path dem_dr, dem, c_dr, c_opt;
  using Named = std::pair<const char*, fs::path>;  // the map's label, its file
  std::array<Named, 2> depths() const { return {{{"dead reckoning", dem_dr}, {"optimised", dem}}}; }
  std::array<Named, 2> errors() const { return {{{"dead reckoning", c_dr}, {"optimised", c_opt}}}; }
};

class Page {
 public:
  explicit Page(const RunRecord& r) : r_(r) {}
  std::string html();
  int images = 0;

 private:
  void head();
  void summary();
  void metrics();
  void maps();
  void depth_figures(const MapFiles& f, const MapView& v, double lo, double hi);
  void detail_figures(const MapFiles& f, const MapView& v, double lo, double hi, double top);
  void consistency_figures(const MapFiles& f, const MapView& v, double top);
  void trajectories();
  void pose_graph();
  void pairs();
  void configuration();
  std::string img(const std::string& png, const std::string& alt);
  std::string track_overlay(const MapView& v, bool optimised) const;
  const RunRecord& r_;
  std::ostringstream o_;
};

std::string Page::img(const std::string& png, const std::string& alt) {
  ++images;
  return "<img src=\"" + png_data_uri(png) + "\" alt=\"" + escape_xml(alt) + "\">";
}

void Page::head() {
  o_ << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>bathyslam "
        "report: "
     << escape_xml(r_.info.survey_name) << "</title>\n<style>\n"
     << "body{font-family:sans-serif;margin:18px;color:#222;max-width:1500px}\n"
     << "h1{font-size:22px}h2{font-size:18px;margin-top:28px;border-bottom:1px solid #ccc}\n"
     << "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:3px "
        "7px;text-align:right}\n"
     << "th{background:#eee}td.l,th.l{text-align:left}table.sortable th{cursor:pointer}\n"
     << ".row{display:flex;flex-wrap:wrap;gap:18px}.fig{flex:1 1 560px;max-width:720px}\n"
     << ".map{position:relative;background:#d0d0d0}.map img{display:block;width:100%;height:auto}\n"
     << ".map svg{position:absolute;left:0;top:0;width:100%;height:100%}\n"
     << "svg text{font-size:11px;fill:#222}.cap{font-size:13px;color:#444;margin:4px 0 10px}\n"
     << "code,pre{background:#f6f6f6;font-size:12px}pre{padding:8px;overflow:auto;max-height:420px}"
        "\n"
     << "tr.rej td{color:#a00}\n</style>\n</head><body>\n";
  o_ << "<h1>bathyslam QC report &mdash; " << escape_xml(r_.info.survey_name) << "</h1>\n";
}

void Page::summary() {
  const RunInfo& i = r_.info;
  o_ << "<h2 id=\"survey\">Survey</h2>\n<table id=\"survey-table\">\n";
  auto row = [&](const std::string& k, const std::string& v) {
    o_ << "<tr><th class=\"l\">" << k << "</th><td class=\"l\">" << v << "</td></tr>\n";
  };
  row("survey", escape_xml(i.survey_path.empty() ? i.survey_name : i.survey_path));
  row("source",
      escape_xml(i.source_format) + (i.source_format == "interchange directory"
                                         ? " (the interchange format does not name the sonar)"
                                         : " (sonar model: <code>bathyslam info FILE</code>)"));
  row("pings", std::to_string(i.pings));
  row("valid soundings", std::to_string(i.soundings));
  row("navigation samples", std::to_string(i.nav_samples) +
                                (i.has_truth ? " (with ground truth: simulated survey)" : ""));
  row("span", utc(i.first_time) + " &ndash; " + utc(i.last_time) + " (" +
                  fmt((i.last_time - i.first_time) / 60, 1) + " min)");
  row("CRS", i.epsg ? "EPSG:" + std::to_string(i.epsg) + " (UTM; local frame = UTM &minus; (" +
                          fmt(i.origin_easting, 1) + ", " + fmt(i.origin_northing, 1) + "))"
                    : "local frame only (no georeference)");
  row("submaps / pairs",
      std::to_string(r_.submaps.size()) + " / " + std::to_string(r_.pairs.size()));
  row("command", "<code>" + escape_xml(i.command_line) + "</code>");
  o_ << "</table>\n";
}

void Page::metrics() {
  bool truth = false, height = false;
  for (const MapRow& m : r_.maps) truth |= m.has_truth, height |= m.has_height;
  o_ << "<h2 id=\"metrics\">Metrics</h2>\n<table id=\"metrics-table\"><tr><th class=\"l\">map</th>"
     << "<th>consistency RMS [m]</th><th>mean [m]</th><th>max [m]</th><th>cells</th>";
  if (truth)
    o_ << "<th>submap ATE RMS [m]</th><th>max [m]</th><th>nav ATE RMS [m]</th><th>max [m]</th>";
  if (height) o_ << "<th>height RMS [m]</th><th>mean [m]</th>";
  o_ << "</tr>\n";
  for (const MapRow& m : r_.maps) {
    o_ << "<tr><td class=\"l\">" << map_label(m.name) << "</td><td>" << fmt(m.consistency_rms, 4)
       << "</td><td>" << fmt(m.consistency_mean, 4) << "</td><td>" << fmt(m.consistency_max, 3)
       << "</td><td>" << m.consistency_cells << "</td>";
    if (truth)
      o_ << "<td>" << fmt(m.submap_ate_rms, 4) << "</td><td>" << fmt(m.submap_ate_max, 4)
         << "</td><td>" << fmt(m.nav_ate_rms, 4) << "</td><td>" << fmt(m.nav_ate_max, 4) << "</td>";
    if (height)
      o_ << "<td>" << fmt(m.height_rms, 4) << "</td><td>" << fmt(m.height_mean, 4) << "</td>";
    o_ << "</tr>\n";
  }
  o_ << "</table>\n<p class=\"cap\">Consistency: per grid cell (evaluation.cell_size), the largest "
        "mean distance between "
        "overlapping submaps (lower is better; the ground-truth map's value is the floor set by "
        "sonar "
        "noise and sounding spacing). Pipeline time "
     << fmt(r_.time_total, 1) << " s (";
  for (std::size_t k = 0; k < r_.stage_times.size(); ++k)
    o_ << (k ? ", " : "") << r_.stage_times[k].first << " " << fmt(r_.stage_times[k].second, 1)
       << " s";
  o_ << ").</p>\n";
}

std::string Page::track_overlay(const MapView& v, bool opt) const {
  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 " << v.width << " " << v.height
    << "\" preserveAspectRatio=\"none\"><polyline fill=\"none\" stroke=\"#ffffff\" "
       "stroke-opacity=\"0.6\" stroke-width=\""
    << fmt(std::max(0.6, v.width / 1200.0), 2) << "\" points=\"";
  for (std::size_t k : thin(r_.track.size(), 3000)) {
    const TrackSample& s = r_.track[k];
    const double x = (opt ? s.x_opt : s.x_dr) + r_.info.origin_easting;
    const double y = (opt ? s.y_opt : s.y_dr) + r_.info.origin_northing;
    o << fmt((x - v.x_min) / v.pixel, 1) << "," << fmt((v.y_max - y) / v.pixel, 1) << " ";
  }
  o << "\"/></svg>";
  return o.str();
}

void Page::maps() {
  const MapFiles f(r_.dir);
  o_ << "<h2 id=\"depth\">Depth maps</h2>\n";
  if (!fs::exists(f.dem_dr) || !fs::exists(f.dem)) {
    o_ << "<p>No DEM in this run (no submaps).</p>\n";
    return;
  }
  const MapView v = union_view({f.dem_dr, f.dem}, kMapPixels);
  // One colour scale for both: the 1st..99th percentile of both maps' depths.
  const std::vector<double> qa = raster_quantiles(f.dem_dr, {0.01, 0.99}),
                            qb = raster_quantiles(f.dem, {0.01, 0.99});
  double lo = std::min(qa.empty() ? 1e300 : qa[0], qb.empty() ? 1e300 : qb[0]);
  double hi = std::max(qa.empty() ? -1e300 : qa[1], qb.empty() ? -1e300 : qb[1]);
  if (!(hi > lo)) lo = 0, hi = 1;
  depth_figures(f, v, lo, hi);
  // The consistency maps' one colour scale: 0 to the dead-reckoning map's 98th percentile.
  const bool consistency = fs::exists(f.c_dr) && fs::exists(f.c_opt);
  const std::vector<double> qc =
      consistency ? raster_quantiles(f.c_dr, {0.98}) : std::vector<double>{};
  const double top = qc.empty() || !(qc[0] > 0) ? 1.0 : qc[0];
  if (consistency) detail_figures(f, v, lo, hi, top);
  o_ << "<h2 id=\"consistency\">Consistency error</h2>\n";
  if (!consistency) {
    o_ << "<p>No cell is covered by two submaps: no consistency map.</p>\n";
    return;
  }
  consistency_figures(f, v, top);
}

// Both depth maps over the view v, one colour scale [lo, hi], with the vehicle track.
void Page::depth_figures(const MapFiles& f, const MapView& v, double lo, double hi) {
  o_ << "<div class=\"row\">\n";
  const auto figs = f.depths();
  for (int k = 0; k < 2; ++k) {
    o_ << "<div class=\"fig\">" << map_div(v)
       << img(hillshaded_depth_png(figs[k].second, v, lo, hi, kHillshadeZ, kFillPixels),
              std::string("depth, ") + figs[k].first)
       << track_overlay(v, k == 1) << "</div><div class=\"cap\"><b>" << figs[k].first << "</b> ("
       << figs[k].second.filename().string() << "), vehicle track in white</div></div>\n";
  }
  o_ << "</div>\n"
     << ramp_legend(depth_ramp(), lo, hi, "depth [m] (both maps), hillshade x3 vertical", "g-depth")
     << "\n<p class=\"cap\">Smeared navigation shows as doubled features where swaths overlap "
        "(pockmarks, pipelines, ridges drawn twice, offset); after optimisation they coincide. "
     << "Holes up to " << fmt(kFillPixels, 0)
     << " pixels wide are filled in the pictures (not in the GeoTIFFs). "
     << "Map extent " << fmt(v.width * v.pixel, 0) << " x " << fmt(v.height * v.pixel, 0) << " m, "
     << fmt(v.pixel, 2) << " m per pixel.</p>\n";
}

// Zoom on the square where the optimisation undid most inconsistency (doubled features
// there before, single after): most cells better by half the consistency scale's `top`.
// Nothing if no such square.
void Page::detail_figures(const MapFiles& f, const MapView& v, double lo, double hi, double top) {
  const double side = std::min(kDetailSide, 0.5 * std::min(v.width, v.height) * v.pixel);
  const MapView w = most_improved_window(f.c_dr, f.c_opt, v, side, 480, 0.5 * top);
  if (!(w.width > 0)) return;
  // Its own colour scale (both maps alike): the window's depth range, for contrast.
  const std::vector<double> wa = raster_quantiles(f.dem_dr, {0.01, 0.99}, &w),
                            wb = raster_quantiles(f.dem, {0.01, 0.99}, &w);
  double dlo = lo, dhi = hi;
  if (!wa.empty() && !wb.empty() && std::max(wa[1], wb[1]) > std::min(wa[0], wb[0]))
    dlo = std::min(wa[0], wb[0]), dhi = std::max(wa[1], wb[1]);
  o_ << "<h3 id=\"detail\">Detail: the " << fmt(side, 0) << " m square where the optimisation "
     << "resolved the most inconsistent cells</h3>\n"
     << "<div class=\"row\">\n";
  const auto figs = f.depths();
  for (int k = 0; k < 2; ++k)
    o_ << "<div class=\"fig\" style=\"max-width:500px\">" << map_div(w)
       << img(hillshaded_depth_png(figs[k].second, w, dlo, dhi, kHillshadeZ, kFillPixels),
              std::string("detail, ") + figs[k].first)
       << track_overlay(w, k == 1) << "</div><div class=\"cap\"><b>" << figs[k].first
       << "</b>, corner " << fmt(w.x_min - r_.info.origin_easting, 0) << ", "
       << fmt(w.y_max - r_.info.origin_northing, 0) << " m (local), " << fmt(w.pixel, 2)
       << " m per pixel</div></div>\n";
  o_ << "</div>\n"
     << ramp_legend(depth_ramp(), dlo, dhi, "depth [m] (both details), hillshade x3 vertical",
                    "g-detail")
     << "\n";
}

// Both consistency-error maps over the view v, colour scale [0, top].
void Page::consistency_figures(const MapFiles& f, const MapView& v, double top) {
  o_ << "<div class=\"row\">\n";
  for (const auto& [name, file] : f.errors())
    o_ << "<div class=\"fig\">" << map_div(v)
       << img(colour_relief_png(file, v, 0, top, error_ramp(), kFillPixels),
              std::string("consistency error, ") + name)
       << "</div><div class=\"cap\"><b>" << name << "</b> (" << file.filename().string()
       << ")</div></div>\n";
  o_ << "</div>\n"
     << ramp_legend(error_ramp(), 0, top, "consistency error per cell [m] (both maps)", "g-err")
     << "\n<p class=\"cap\">Only cells covered by two or more submaps have a value. "
        "The optimised map's errors are also in <code>consistency.tif</code> (GeoTIFF).</p>\n";
}

void Page::trajectories() {
  o_ << "<h2 id=\"trajectories\">Trajectories</h2>\n";
  const TrackPlots t = trajectory_plots(r_);
  if (t.track.empty()) {
    o_ << "<p>No navigation.</p>\n";
    return;
  }
  const bool truth = r_.info.has_truth;
  o_ << "<div class=\"row\"><div class=\"fig\">" << t.track
     << "<div class=\"cap\">Vehicle track (local frame)</div></div><div class=\"fig\">"
     << t.correction << "<div class=\"cap\">Size of the navigation correction along track"
     << (truth ? ", and the horizontal error of both tracks against the truth (not aligned: "
                 "the first submap keeps its dead-reckoning pose, so a constant offset remains; "
                 "the ATE in the metrics table is after alignment)"
               : "")
     << "</div></div></div>\n";
}

void Page::pose_graph() {
  o_ << "<h2 id=\"posegraph\">Pose graph</h2>\n";
  const std::string svg = pose_graph_plot(r_);
  if (svg.empty()) {
    o_ << "<p>No submaps.</p>\n";
    return;
  }
  o_ << "<div class=\"row\"><div class=\"fig\" style=\"max-width:920px\">" << svg
     << "<div class=\"cap\">Submaps at their optimised anchor poses, odometry between consecutive "
        "submaps (straight, grey), overlapping pairs as arcs coloured by verdict "
        "(rejected: dashed; hover an arc for its verdict)</div></div></div>\n";
}

void Page::pairs() {
  o_ << "<h2 id=\"pairs\">Pairs</h2>\n";
  std::vector<double> rms_acc, rms_rej, chi2_acc, truth_acc;
  double rms_lo = 1e300, rms_top = 0, chi2_top = 0, truth_top = 0;
  for (const PairRow& q : r_.pairs) {
    if (!std::isfinite(q.rms_distance) || q.iterations == 0) continue;
    (q.accepted ? rms_acc : rms_rej).push_back(q.rms_distance);
    rms_top = std::max(rms_top, q.rms_distance);
    rms_lo = std::min(rms_lo, q.rms_distance);
    if (q.accepted && std::isfinite(q.chi2_after))
      chi2_acc.push_back(q.chi2_after), chi2_top = std::max(chi2_top, q.chi2_after);
    if (q.accepted && q.truth_translation_error >= 0)
      truth_acc.push_back(q.truth_translation_error),
          truth_top = std::max(truth_top, q.truth_translation_error);
  }
  o_ << "<div class=\"row\"><div class=\"fig\">"
     << svg_histogram(
            {rms_acc, rms_rej}, {{"#2ca02c", "accepted"}, {"#d62728", "rejected"}},
            rms_lo < rms_top ? rms_lo - 0.05 * (rms_top - rms_lo) : 0,
            rms_lo < rms_top ? rms_top + 0.05 * (rms_top - rms_lo) : std::max(0.01, rms_top * 1.05),
            20, "registration RMS distance [m]", 560, 260)
     << "<div class=\"cap\">Residual of each registration (RMS point distance over "
        "inliers)</div></div>"
     << "<div class=\"fig\">"
     << svg_histogram({chi2_acc}, {{"#1f77b4", "accepted"}}, 0, std::max(1.0, chi2_top * 1.05), 20,
                      "factor chi2 after optimisation", 560, 260)
     << "<div class=\"cap\">Mahalanobis residual of each accepted loop factor in the solved "
        "graph</div></div>";
  if (!truth_acc.empty())
    o_ << "<div class=\"fig\">"
       << svg_histogram({truth_acc}, {{"#1f77b4", "accepted"}}, 0, std::max(0.01, truth_top * 1.05),
                        20, "relative pose error vs truth [m]", 560, 260)
       << "<div class=\"cap\">Translation error of each accepted registration against the true "
          "relative pose</div></div>";
  o_ << "</div>\n<p class=\"cap\">Click a column header to sort.</p>\n"
     << "<table id=\"pairs-table\" "
        "class=\"sortable\"><thead><tr><th>target</th><th>source</th><th>overlap [%]</th>"
        "<th class=\"l\">verdict</th><th>iterations</th><th>inliers [%]</th><th>RMS [m]</th><th>dx "
        "[m]</th>"
        "<th>dy [m]</th><th>dz [m]</th><th>dyaw [deg]</th><th>chi2 after</th><th>truth error "
        "[m]</th>"
        "<th>truth error [deg]</th><th>time [s]</th></tr></thead><tbody>\n";
  for (const PairRow& q : r_.pairs) {
    o_ << "<tr" << (q.accepted ? "" : " class=\"rej\"") << "><td>" << q.target << "</td><td>"
       << q.source << "</td><td>" << fmt(q.overlap * 100, 1) << "</td><td class=\"l\">"
       << escape_xml(q.verdict) << "</td><td>" << q.iterations << "</td><td>"
       << fmt(q.inlier_ratio * 100, 1) << "</td><td>" << fmt(q.rms_distance, 4) << "</td><td>"
       << fmt(q.dx) << "</td><td>" << fmt(q.dy) << "</td><td>" << fmt(q.dz) << "</td><td>"
       << fmt(q.dyaw_deg) << "</td><td>" << fmt(q.chi2_after, 2) << "</td><td>"
       << (q.truth_translation_error >= 0 ? fmt(q.truth_translation_error) : "") << "</td><td>"
       << (q.truth_rotation_error_deg >= 0 ? fmt(q.truth_rotation_error_deg) : "") << "</td><td>"
       << fmt(q.time_s, 2) << "</td></tr>\n";
  }
  o_ << "</tbody></table>\n";
}

void Page::configuration() {
  o_ << "<h2 id=\"configuration\">Configuration</h2>\n<details><summary>resolved configuration "
        "(config.yaml)</summary><pre>"
     << escape_xml(r_.config_yaml) << "</pre></details>\n";
}

// Sorting of table.sortable by a header click: numbers numerically, text alphabetically.
constexpr const char* kSortScript = R"(<script>
document.querySelectorAll('table.sortable').forEach(function (table) {
  table.querySelectorAll('th').forEach(function (th, col) {
    th.addEventListener('click', function () {
      var body = table.tBodies[0];
      var rows = Array.prototype.slice.call(body.rows);
      var up = th.getAttribute('data-dir') !== 'up';
      table.querySelectorAll('th').forEach(function (h) { h.removeAttribute('data-dir'); });
      th.setAttribute('data-dir', up ? 'up' : 'down');
      var key = function (r) { var t = r.cells[col].textContent; var n = parseFloat(t); return isNaN(n) ? t : n; };
      rows.sort(function (a, b) {
        var x = key(a), y = key(b);
        var c = (typeof x === 'number' && typeof y === 'number') ? x - y : String(x).localeCompare(String(y));
        return up ? c : -c;
      });
      rows.forEach(function (r) { body.appendChild(r); });
    });
  });
});
</script>
)";

std::string Page::html() {
  head();
  summary();
  metrics();
  maps();
  trajectories();
  pose_graph();
  pairs();
  configuration();
  o_ << kSortScript << "</body></html>\n";
  return o_.str();
}

}  // namespace

ReportSummary render_report(const fs::path& dir) {
  const auto t0 = std::chrono::steady_clock::now();
  const RunRecord rec = read_run_record(dir);
  Page page(rec);
  const std::string html = page.html();
  ReportSummary s;
  s.file = dir / "report.html";
  AtomicFile f(s.file, true);
  f.stream() << html;
  f.commit();
  s.bytes = html.size();
  s.images = page.images;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

}  // namespace slam
