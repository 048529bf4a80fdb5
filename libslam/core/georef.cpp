#include "core/georef.hpp"

#include <GeographicLib/UTMUPS.hpp>

#include "core/error.hpp"

namespace slam {

GeoReference make_georeference(double origin_lat, double origin_lon, int zone) {
  if (!(origin_lat >= -80.0 && origin_lat <= 84.0) ||
      !(origin_lon >= -180.0 && origin_lon <= 180.0))
    throw InputError("origin latitude/longitude outside the UTM domain: " +
                     std::to_string(origin_lat) + ", " + std::to_string(origin_lon));
  GeoReference g;
  g.valid = true;
  g.origin_lat = origin_lat;
  g.origin_lon = origin_lon;
  int z = 0;
  bool north = true;
  double e = 0, n = 0;
  GeographicLib::UTMUPS::Forward(origin_lat, origin_lon, z, north, e, n,
                                 zone > 0 ? zone : GeographicLib::UTMUPS::STANDARD);
  g.utm_zone = z;
  g.north = north;
  g.origin_easting = e;
  g.origin_northing = n;
  return g;
}

Eigen::Vector2d latlon_to_local(const GeoReference& geo, double lat, double lon) {
  int z = 0;
  bool north = true;
  double e = 0, n = 0;
  GeographicLib::UTMUPS::Forward(lat, lon, z, north, e, n, geo.utm_zone);
  // Keep one hemisphere convention: the origin's (northings are continuous across it).
  if (north != geo.north) n += geo.north ? -10000000.0 : 10000000.0;
  return {e - geo.origin_easting, n - geo.origin_northing};
}

Eigen::Vector2d local_to_latlon(const GeoReference& geo, double x, double y) {
  double lat = 0, lon = 0;
  GeographicLib::UTMUPS::Reverse(geo.utm_zone, geo.north, x + geo.origin_easting,
                                 y + geo.origin_northing, lat, lon);
  return {lat, lon};
}

}  // namespace slam
