#pragma once
// A small inline-SVG plot: a data rectangle mapped onto a pixel box, axes with round
// ticks, and the marks the report needs (lines, points, bars, text). Output is text
// for the HTML page; nothing is rasterised here (the browser draws it).
#include <string>
#include <utility>
#include <vector>

namespace slam {

using XY = std::pair<double, double>;

class SvgPlot {
 public:
  /// `width` x `height` px; data range [x0, x1] x [y0, y1] (widened to keep x and y at
  /// one scale when `equal_aspect`).
  SvgPlot(int width, int height, double x0, double x1, double y0, double y1, bool equal_aspect);

  void axes(const std::string& x_label, const std::string& y_label);
  void polyline(const std::vector<XY>& points, const std::string& colour, double width,
                const std::string& dash = "", const std::string& title = "");
  void line(XY a, XY b, const std::string& colour, double width, const std::string& dash = "",
            const std::string& title = "");
  /// A quadratic curve from a to b bowed sideways by `bow` x its length (left of a->b).
  void arc(XY a, XY b, double bow, const std::string& colour, double width,
           const std::string& dash = "", const std::string& title = "");
  void circle(XY c, double radius_px, const std::string& fill, const std::string& title = "");
  void rect(XY lower_left, XY upper_right, const std::string& fill, const std::string& title = "");
  void text(XY at, const std::string& s, const std::string& anchor = "middle", int dy_px = 0);
  /// Legend entries (colour, label) in the upper right corner.
  void legend(const std::vector<std::pair<std::string, std::string>>& entries);

  std::string str() const;

 private:
  double px(double x) const;
  double py(double y) const;
  int w_, h_;
  double x0_, x1_, y0_, y1_;
  std::string body_;
};

/// Histogram of up to two series (stacked) over [lo, hi] in `bins` bins.
std::string svg_histogram(const std::vector<std::vector<double>>& series,
                          const std::vector<std::pair<std::string, std::string>>& legend, double lo,
                          double hi, int bins, const std::string& x_label, int width, int height);

/// HTML/SVG text escaping.
std::string escape_xml(const std::string& s);

}  // namespace slam
