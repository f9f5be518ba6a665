#pragma once
// The survey's world frame (local NED, see docs/formats.md) as a map projection of WGS84.
//
// Definition: the horizontal axes are the local transverse Mercator projection centred at the
// geodetic origin,
//   +proj=tmerc +lat_0=LAT +lon_0=LON +k=1 +x_0=0 +y_0=0 +ellps=WGS84
// with world x = tmerc northing, world y = tmerc easting (metres), and world z = origin height
// minus ellipsoidal height (positive down). The origin therefore maps to (0, 0, 0), and near it
// world distances are true ground distances (scale factor 1 on the central meridian, growing as
// 1 + (d / R)^2 / 2 with the east-west distance d: 1.2e-8 at 1 km, 1.2e-6 at 10 km).

#include <Eigen/Core>
#include <memory>
#include <string>

#include "sss/core/survey.h"

namespace sss::geo {

// Converts between WGS84 geodetic coordinates and the world frame of one survey.
// Owns PROJ objects (its own PROJ context): movable, not copyable, and not thread-safe — use one
// LocalFrame per thread. A moved-from LocalFrame may only be destroyed or assigned to.
class LocalFrame {
 public:
  // Throws std::invalid_argument when the latitude is outside [-90, 90], the longitude outside
  // [-180, 180], or any field is not finite; std::runtime_error when PROJ cannot build the
  // projection.
  explicit LocalFrame(const sss::GeodeticOrigin& origin);
  ~LocalFrame();
  LocalFrame(LocalFrame&& other) noexcept;
  LocalFrame& operator=(LocalFrame&& other) noexcept;
  LocalFrame(const LocalFrame&) = delete;
  LocalFrame& operator=(const LocalFrame&) = delete;

  const sss::GeodeticOrigin& origin() const;

  // World-frame position (NED, m) of a WGS84 point (degrees, ellipsoidal height in m). Throws
  // std::invalid_argument for a latitude/longitude out of range or non-finite input,
  // std::runtime_error when PROJ cannot project the point.
  Eigen::Vector3d ToWorld(double latitude_deg, double longitude_deg, double height_m) const;
  // The inverse of ToWorld: latitude, longitude (deg) and ellipsoidal height (m) of a world point.
  // Throws std::invalid_argument for non-finite input, std::runtime_error when PROJ fails.
  sss::GeodeticOrigin ToGeodetic(const Eigen::Vector3d& world_m) const;

  // WKT2 (2019) of the projected CRS: the tmerc above on the WGS 84 datum, axes easting then
  // northing, metres. This is the CRS of GeoTIFF rasters in the world frame (sss/io/geotiff.h).
  std::string CrsWkt() const;
  // The PROJ string of the projection (the definition above).
  std::string ProjString() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The EPSG code of the WGS 84 / UTM zone containing a point: 32600 + zone in the northern
// hemisphere (latitude >= 0), 32700 + zone in the southern, zone in 1..60 (6-degree bands from
// -180; longitude 180 is zone 60), with the standard exceptions of southern Norway (zone 32 for
// latitude [56, 64), longitude [3, 12)) and Svalbard (zones 31, 33, 35, 37 for latitude [72, 84)).
// Throws std::invalid_argument for a latitude outside [-90, 90], a longitude outside [-180, 180]
// or non-finite input.
int UtmEpsg(double latitude_deg, double longitude_deg);

}  // namespace sss::geo
