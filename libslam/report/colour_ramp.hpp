#pragma once
// The colour scales of the report's maps, shared by the map images (GDAL colour relief)
// and their SVG legends, so a legend always shows the scale its map was drawn with.
#include <string>
#include <vector>

namespace slam {

struct ColourStop {
  double t = 0;  ///< position on the scale, 0 (low end) .. 1 (high end)
  int r = 0, g = 0, b = 0;
};

/// Depth [m]: shallow (t = 0) to deep (t = 1).
const std::vector<ColourStop>& depth_ramp();
/// Consistency error [m]: 0 (t = 0) to the scale's top (t = 1).
const std::vector<ColourStop>& error_ramp();

/// "#rrggbb" of a stop.
std::string hex_colour(const ColourStop& s);

}  // namespace slam
