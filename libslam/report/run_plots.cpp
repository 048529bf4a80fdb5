#include "report/run_plots.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "report/svg_plot.hpp"

namespace slam {
namespace {

constexpr const char *kDrColour = "#d62728", *kOptColour = "#1f77b4", *kTruthColour = "#222222";

const std::vector<std::string>& rejection_colours() {
  static const std::vector<std::string> c = {"#d62728", "#ff7f0e", "#9467bd", "#8c564b",
                                             "#e377c2", "#bcbd22", "#17becf", "#7f7f7f"};
  return c;
}

}  // namespace

// What kind of verdict: "accepted", or the reason's head ("basin test", "residual", ...).
std::string verdict_kind(const PairRow& p) {
  if (p.accepted) return "accepted";
  std::string v = p.verdict;
  const std::size_t cut = v.find_first_of(":(0123456789<>=");
  if (cut != std::string::npos) v = v.substr(0, cut);
  while (!v.empty() && (v.back() == ' ' || v.back() == ';')) v.pop_back();
  if (v.size() > 48) v = v.substr(0, 48) + "...";
  return v.empty() ? "rejected" : v;
}

// Every k-th track sample, at most `max_points` of them.
std::vector<std::size_t> thin(std::size_t n, std::size_t max_points) {
  std::vector<std::size_t> idx;
  const std::size_t step = std::max<std::size_t>(1, n / std::max<std::size_t>(1, max_points));
  for (std::size_t i = 0; i < n; i += step) idx.push_back(i);
  if (n > 0 && idx.back() != n - 1) idx.push_back(n - 1);
  return idx;
}

TrackPlots trajectory_plots(const RunRecord& r) {
  TrackPlots out;
  if (r.track.empty()) return out;
  const bool truth = r.info.has_truth;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const TrackSample& s : r.track)
    for (const XY& q : {XY{s.x_dr, s.y_dr}, XY{s.x_opt, s.y_opt}}) {
      x0 = std::min(x0, q.first), x1 = std::max(x1, q.first);
      y0 = std::min(y0, q.second), y1 = std::max(y1, q.second);
    }
  const std::vector<std::size_t> idx = thin(r.track.size(), 4000);
  std::vector<XY> dr, opt, tr, corr, err_dr, err_opt;
  double along = 0, top = 0;
  for (std::size_t n = 0; n < idx.size(); ++n) {
    const TrackSample& s = r.track[idx[n]];
    if (n > 0) {
      const TrackSample& p = r.track[idx[n - 1]];
      along += std::hypot(s.x_opt - p.x_opt, s.y_opt - p.y_opt);
    }
    dr.push_back({s.x_dr, s.y_dr});
    opt.push_back({s.x_opt, s.y_opt});
    const double c = std::hypot(s.x_opt - s.x_dr, s.y_opt - s.y_dr);
    corr.push_back({along, c});
    top = std::max(top, c);
    if (truth) {
      tr.push_back({s.x_truth, s.y_truth});
      err_dr.push_back({along, std::hypot(s.x_dr - s.x_truth, s.y_dr - s.y_truth)});
      err_opt.push_back({along, std::hypot(s.x_opt - s.x_truth, s.y_opt - s.y_truth)});
      top = std::max({top, err_dr.back().second, err_opt.back().second});
    }
  }
  SvgPlot p(700, 560, x0, x1, y0, y1, true);
  p.polyline(dr, kDrColour, 1.2, "", "dead reckoning");
  if (truth) p.polyline(tr, kTruthColour, 1.0, "4 3", "ground truth");
  p.polyline(opt, kOptColour, 1.2, "", "optimised");
  p.axes("east [m]", "north [m]");
  std::vector<std::pair<std::string, std::string>> leg = {{kDrColour, "dead reckoning"},
                                                          {kOptColour, "optimised"}};
  if (truth) leg.push_back({kTruthColour, "ground truth (dashed)"});
  p.legend(leg);
  SvgPlot c(700, 300, 0, std::max(1.0, along), 0, std::max(0.1, top * 1.08), false);
  c.polyline(corr, "#2ca02c", 1.5, "", "correction |optimised - dead reckoning|");
  if (truth) {
    c.polyline(err_dr, kDrColour, 1.0, "", "dead-reckoning error vs truth");
    c.polyline(err_opt, kOptColour, 1.0, "", "optimised error vs truth");
  }
  c.axes("distance along the optimised track [m]", "horizontal [m]");
  std::vector<std::pair<std::string, std::string>> leg2 = {
      {"#2ca02c", "correction (optimised - DR)"}};
  if (truth)
    leg2.push_back({kDrColour, "DR error vs truth"}),
        leg2.push_back({kOptColour, "optimised error vs truth"});
  c.legend(leg2);
  out.track = p.str();
  out.correction = c.str();
  return out;
}

std::string pose_graph_plot(const RunRecord& r) {
  if (r.submaps.empty()) return "";
  std::map<int, const SubmapRow*> by_id;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const SubmapRow& s : r.submaps) {
    by_id[s.id] = &s;
    x0 = std::min(x0, s.x_opt), x1 = std::max(x1, s.x_opt), y0 = std::min(y0, s.y_opt),
    y1 = std::max(y1, s.y_opt);
  }
  const double pad = 0.05 * std::max(x1 - x0, y1 - y0) + 1;
  SvgPlot p(900, 620, x0 - pad, x1 + pad, y0 - pad, y1 + pad, true);
  for (std::size_t i = 0; i + 1 < r.submaps.size(); ++i)
    p.line(
        {r.submaps[i].x_opt, r.submaps[i].y_opt}, {r.submaps[i + 1].x_opt, r.submaps[i + 1].y_opt},
        "#aaaaaa", 3, "",
        "odometry " + std::to_string(r.submaps[i].id) + "-" + std::to_string(r.submaps[i + 1].id));
  std::map<std::string, std::string> colour;  // verdict kind -> colour
  std::map<std::string, int> count;
  colour["accepted"] = "#2ca02c";
  for (const PairRow& q : r.pairs) {
    const std::string k = verdict_kind(q);
    if (!colour.count(k))
      colour[k] = rejection_colours()[(colour.size() - 1) % rejection_colours().size()];
    ++count[k];
  }
  for (const PairRow& q : r.pairs) {
    const auto a = by_id.find(q.target), b = by_id.find(q.source);
    if (a == by_id.end() || b == by_id.end()) continue;
    // Bowed, so pairs along one line of submaps stay apart (longer pairs bow out further).
    p.arc({a->second->x_opt, a->second->y_opt}, {b->second->x_opt, b->second->y_opt}, 0.15,
          colour[verdict_kind(q)], q.accepted ? 2.0 : 1.6, q.accepted ? "" : "5 3",
          "pair " + std::to_string(q.target) + "-" + std::to_string(q.source) + ": " + q.verdict);
  }
  for (const SubmapRow& s : r.submaps) {
    p.circle({s.x_opt, s.y_opt}, 7, "#ffffff",
             "submap " + std::to_string(s.id) + ", " + std::to_string(s.points) + " points");
    p.text({s.x_opt, s.y_opt}, std::to_string(s.id), "middle", 4);
  }
  p.axes("east [m]", "north [m]");
  std::vector<std::pair<std::string, std::string>> leg = {{"#aaaaaa", "odometry"}};
  for (const auto& [k, c] : colour)
    if (count[k] > 0) leg.push_back({c, k + " (" + std::to_string(count[k]) + ")"});
  p.legend(leg);
  return p.str();
}

}  // namespace slam
