#include "report/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace slam {
namespace {

constexpr int kLeft = 62, kRight = 14, kTop = 12, kBottom = 44;  // [px] margins

std::string n1(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

// Round tick step for a range: 1, 2 or 5 times a power of ten, about 6 ticks.
double tick_step(double range) {
  if (!(range > 0)) return 1;
  const double raw = range / 6;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * p) return m * p;
  return 10 * p;
}

std::string tick_label(double v, double step) {
  char b[32];
  const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(b, sizeof b, "%.*f", decimals, std::abs(v) < step * 1e-6 ? 0.0 : v);
  return b;
}

std::string title_tag(const std::string& t) {
  return t.empty() ? "" : "<title>" + escape_xml(t) + "</title>";
}

}  // namespace

std::string escape_xml(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

SvgPlot::SvgPlot(int width, int height, double x0, double x1, double y0, double y1, bool equal)
    : w_(width), h_(height), x0_(x0), x1_(x1), y0_(y0), y1_(y1) {
  if (!(x1_ > x0_)) x0_ -= 0.5, x1_ += 0.5;
  if (!(y1_ > y0_)) y0_ -= 0.5, y1_ += 0.5;
  if (equal) {  // the same metres per pixel on both axes: widen the tighter one
    const double sx = (x1_ - x0_) / (w_ - kLeft - kRight), sy = (y1_ - y0_) / (h_ - kTop - kBottom);
    const double s = std::max(sx, sy);
    const double cx = 0.5 * (x0_ + x1_), cy = 0.5 * (y0_ + y1_);
    x0_ = cx - 0.5 * s * (w_ - kLeft - kRight), x1_ = cx + 0.5 * s * (w_ - kLeft - kRight);
    y0_ = cy - 0.5 * s * (h_ - kTop - kBottom), y1_ = cy + 0.5 * s * (h_ - kTop - kBottom);
  }
}

double SvgPlot::px(double x) const {
  return kLeft + (x - x0_) / (x1_ - x0_) * (w_ - kLeft - kRight);
}
double SvgPlot::py(double y) const {
  return h_ - kBottom - (y - y0_) / (y1_ - y0_) * (h_ - kTop - kBottom);
}

void SvgPlot::axes(const std::string& xl, const std::string& yl) {
  std::string a;
  a += "<rect x=\"" + n1(kLeft) + "\" y=\"" + n1(kTop) + "\" width=\"" + n1(w_ - kLeft - kRight) +
       "\" height=\"" + n1(h_ - kTop - kBottom) + "\" fill=\"none\" stroke=\"#888\"/>";
  const double sx = tick_step(x1_ - x0_), sy = tick_step(y1_ - y0_);
  for (double v = std::ceil(x0_ / sx) * sx; v <= x1_ + 1e-9 * sx; v += sx)
    a += "<line x1=\"" + n1(px(v)) + "\" y1=\"" + n1(h_ - kBottom) + "\" x2=\"" + n1(px(v)) +
         "\" y2=\"" + n1(h_ - kBottom + 4) + "\" stroke=\"#888\"/><text x=\"" + n1(px(v)) +
         "\" y=\"" + n1(h_ - kBottom + 16) + "\" text-anchor=\"middle\">" + tick_label(v, sx) +
         "</text>";
  for (double v = std::ceil(y0_ / sy) * sy; v <= y1_ + 1e-9 * sy; v += sy)
    a += "<line x1=\"" + n1(kLeft - 4) + "\" y1=\"" + n1(py(v)) + "\" x2=\"" + n1(kLeft) +
         "\" y2=\"" + n1(py(v)) + "\" stroke=\"#888\"/><text x=\"" + n1(kLeft - 6) + "\" y=\"" +
         n1(py(v) + 4) + "\" text-anchor=\"end\">" + tick_label(v, sy) + "</text>";
  a += "<text x=\"" + n1(kLeft + 0.5 * (w_ - kLeft - kRight)) + "\" y=\"" + n1(h_ - 8) +
       "\" text-anchor=\"middle\">" + escape_xml(xl) + "</text>";
  a += "<text transform=\"translate(14," + n1(kTop + 0.5 * (h_ - kTop - kBottom)) +
       ") rotate(-90)\" text-anchor=\"middle\">" + escape_xml(yl) + "</text>";
  body_ = a + body_;
}

void SvgPlot::polyline(const std::vector<XY>& pts, const std::string& colour, double width,
                       const std::string& dash, const std::string& title) {
  if (pts.empty()) return;
  std::string p;
  p.reserve(pts.size() * 14);
  for (const XY& q : pts) p += n1(px(q.first)) + "," + n1(py(q.second)) + " ";
  body_ += "<polyline fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"" + n1(width) + "\"" +
           (dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"") + " points=\"" + p + "\">" +
           title_tag(title) + "</polyline>";
}

void SvgPlot::line(XY a, XY b, const std::string& colour, double width, const std::string& dash,
                   const std::string& title) {
  body_ += "<line x1=\"" + n1(px(a.first)) + "\" y1=\"" + n1(py(a.second)) + "\" x2=\"" +
           n1(px(b.first)) + "\" y2=\"" + n1(py(b.second)) + "\" stroke=\"" + colour +
           "\" stroke-width=\"" + n1(width) + "\"" +
           (dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"") + ">" + title_tag(title) +
           "</line>";
}

void SvgPlot::arc(XY a, XY b, double bow, const std::string& colour, double width,
                  const std::string& dash, const std::string& title) {
  const double x0 = px(a.first), y0 = py(a.second), x1 = px(b.first), y1 = py(b.second);
  // Control point: the midpoint moved along the normal (in pixels, so the bow looks alike).
  const double cx = 0.5 * (x0 + x1) - bow * (y1 - y0), cy = 0.5 * (y0 + y1) + bow * (x1 - x0);
  body_ += "<path fill=\"none\" d=\"M" + n1(x0) + "," + n1(y0) + " Q" + n1(cx) + "," + n1(cy) +
           " " + n1(x1) + "," + n1(y1) + "\" stroke=\"" + colour + "\" stroke-width=\"" +
           n1(width) + "\"" + (dash.empty() ? "" : " stroke-dasharray=\"" + dash + "\"") + ">" +
           title_tag(title) + "</path>";
}

void SvgPlot::circle(XY c, double r, const std::string& fill, const std::string& title) {
  body_ += "<circle cx=\"" + n1(px(c.first)) + "\" cy=\"" + n1(py(c.second)) + "\" r=\"" + n1(r) +
           "\" fill=\"" + fill + "\" stroke=\"#333\">" + title_tag(title) + "</circle>";
}

void SvgPlot::rect(XY ll, XY ur, const std::string& fill, const std::string& title) {
  const double x = px(ll.first), y = py(ur.second);
  body_ += "<rect x=\"" + n1(x) + "\" y=\"" + n1(y) + "\" width=\"" +
           n1(std::max(0.0, px(ur.first) - x)) + "\" height=\"" +
           n1(std::max(0.0, py(ll.second) - y)) + "\" fill=\"" + fill + "\">" + title_tag(title) +
           "</rect>";
}

void SvgPlot::text(XY at, const std::string& s, const std::string& anchor, int dy) {
  body_ += "<text x=\"" + n1(px(at.first)) + "\" y=\"" + n1(py(at.second) + dy) +
           "\" text-anchor=\"" + anchor + "\">" + escape_xml(s) + "</text>";
}

void SvgPlot::legend(const std::vector<std::pair<std::string, std::string>>& entries) {
  double y = kTop + 14;
  const double x = w_ - kRight - 8;
  for (const auto& [colour, label] : entries) {
    body_ += "<rect x=\"" + n1(x - 12) + "\" y=\"" + n1(y - 9) +
             "\" width=\"12\" height=\"10\" fill=\"" + colour + "\"/><text x=\"" + n1(x - 16) +
             "\" y=\"" + n1(y) + "\" text-anchor=\"end\">" + escape_xml(label) + "</text>";
    y += 15;
  }
}

std::string SvgPlot::str() const {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" width=\"" + std::to_string(w_) +
         "\" height=\"" + std::to_string(h_) + "\" viewBox=\"0 0 " + std::to_string(w_) + " " +
         std::to_string(h_) + "\">" + body_ + "</svg>";
}

std::string svg_histogram(const std::vector<std::vector<double>>& series,
                          const std::vector<std::pair<std::string, std::string>>& legend, double lo,
                          double hi, int bins, const std::string& x_label, int width, int height) {
  if (!(hi > lo)) hi = lo + 1;
  std::vector<std::vector<int>> count(series.size(), std::vector<int>(bins, 0));
  for (std::size_t s = 0; s < series.size(); ++s)
    for (double v : series[s]) {
      if (!std::isfinite(v)) continue;
      const int b = std::clamp(static_cast<int>((v - lo) / (hi - lo) * bins), 0, bins - 1);
      ++count[s][b];
    }
  int top = 1;
  for (int b = 0; b < bins; ++b) {
    int sum = 0;
    for (const auto& c : count) sum += c[b];
    top = std::max(top, sum);
  }
  SvgPlot p(width, height, lo, hi, 0, top * 1.35, false);  // head room for the legend
  const double bw = (hi - lo) / bins;
  for (int b = 0; b < bins; ++b) {
    double base = 0;
    for (std::size_t s = 0; s < series.size(); ++s) {
      if (count[s][b] == 0) continue;
      const std::string label = s < legend.size() ? legend[s].second : "";
      p.rect({lo + b * bw, base}, {lo + (b + 1) * bw, base + count[s][b]},
             s < legend.size() ? legend[s].first : "#888",
             label + ": " + std::to_string(count[s][b]) + " in [" +
                 tick_label(lo + b * bw, bw / 10) + ", " + tick_label(lo + (b + 1) * bw, bw / 10) +
                 ")");
      base += count[s][b];
    }
  }
  p.axes(x_label, "pairs");
  p.legend(legend);
  return p.str();
}

}  // namespace slam
