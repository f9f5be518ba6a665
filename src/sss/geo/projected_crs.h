#pragma once
// Projected coordinates (easting, northing in metres, in a user-given CRS such as "EPSG:32632")
// to WGS84 latitude/longitude, for XTF files with NavUnits 0.

#include <memory>
#include <string>

#include <Eigen/Core>

namespace sss::geo {

// Owns its PROJ context: not thread-safe, not copyable.
class ProjectedToGeodetic {
 public:
  // `crs`: anything PROJ accepts as a projected CRS ("EPSG:32632", a PROJ string, WKT). Throws
  // std::invalid_argument when PROJ rejects it or it is not a projected CRS.
  explicit ProjectedToGeodetic(const std::string& crs);
  ~ProjectedToGeodetic();
  ProjectedToGeodetic(const ProjectedToGeodetic&) = delete;
  ProjectedToGeodetic& operator=(const ProjectedToGeodetic&) = delete;

  // (latitude, longitude) in degrees; std::invalid_argument for non-finite input or a point PROJ
  // cannot convert.
  Eigen::Vector2d LatLon(double easting_m, double northing_m) const;
  // The inverse, (easting, northing) in metres (for tests and writers).
  Eigen::Vector2d EastingNorthing(double latitude_deg, double longitude_deg) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sss::geo
