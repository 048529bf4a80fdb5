#include "report/colour_ramp.hpp"

#include <cstdio>

namespace slam {

const std::vector<ColourStop>& depth_ramp() {
  // Sequential, light to dark with hue change (yellow - green - blue - violet): depth
  // differences read at a glance under the hillshade.
  static const std::vector<ColourStop> ramp = {{0.00, 253, 231, 37},
                                               {0.25, 94, 201, 98},
                                               {0.50, 33, 145, 140},
                                               {0.75, 59, 82, 139},
                                               {1.00, 68, 1, 84}};
  return ramp;
}

const std::vector<ColourStop>& error_ramp() {
  // White (consistent) through yellow and orange to dark red (metres apart).
  static const std::vector<ColourStop> ramp = {{0.00, 255, 255, 255},
                                               {0.25, 254, 217, 118},
                                               {0.50, 253, 141, 60},
                                               {0.75, 227, 26, 28},
                                               {1.00, 128, 0, 38}};
  return ramp;
}

std::string hex_colour(const ColourStop& s) {
  char b[8];
  std::snprintf(b, sizeof b, "#%02x%02x%02x", s.r, s.g, s.b);
  return b;
}

}  // namespace slam
