#pragma once
// The geometry of one ping and side: the sensor position and the axes of its across-track plane,
// and where a horizontal ground range in that plane meets the seabed (flat model or bathymetry).

#include <cmath>
#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sss/core/bathymetry.h"
#include "sss/core/sonar.h"
#include "sss/core/survey.h"

namespace sss::image {

enum class SeabedModel {
  kFlat,        // a horizontal seabed at the ping's depth + altitude (DVL/altimeter)
  kBathymetry,  // the bathymetry grid (ray casting)
};

struct PingFrame {
  Eigen::Vector3d sensor_world_m;  // sensor position (world NED), m
  Eigen::Vector3d across;          // horizontal unit vector in the across-track plane, to the side
  Eigen::Vector3d down;            // unit vector in the plane, perpendicular to `across`, downwards
  Eigen::Vector3d forward;         // the plane's normal: the sensor's x axis
  double seabed_depth_m = 0.0;     // flat model: seabed depth below this ping, m
  Side side = Side::kStarboard;
};

// The frame of `side` at a fractional ping of `nav` (poses interpolated as WorldFromSensorAtPing).
PingFrame MakePingFrame(const Trajectory& nav, double ping, const SonarDescription& sonar, Side side);

struct GroundSample {
  Eigen::Vector3d point_world_m;  // seabed point
  double slant_range_m = 0.0;     // from the sensor, m
  double cos_incidence = 1.0;     // between the ray and the seabed normal
};

// The flat seabed seen from one frame: the sensor's height above it and the distance along
// `down` from the sensor's horizontal to it. Slant range and incidence at a ground range follow
// without the seabed point (SampleAtGroundRange's flat model, the same arithmetic): for loops
// over the bins of a ping.
struct FlatSeabed {
  double height_m = 0.0;      // seabed depth - sensor depth, m
  double along_down_m = 0.0;  // height / down.z, m
  explicit FlatSeabed(const PingFrame& f)
      : height_m(f.seabed_depth_m - f.sensor_world_m.z()), along_down_m(height_m / f.down.z()) {}
  // sqrt, not std::hypot (which guards against overflow at ~15 ns a call; ranges here are metres).
  double SlantRange(double ground_range_m) const {
    return std::sqrt(ground_range_m * ground_range_m + along_down_m * along_down_m);
  }
  double CosIncidence(double slant_range_m) const { return slant_range_m > 0.0 ? height_m / slant_range_m : 1.0; }
};

// The seabed point at horizontal distance `ground_range_m` from the sensor in the plane.
// `bathymetry` is used with SeabedModel::kBathymetry (and must then be non-null).
GroundSample SampleAtGroundRange(const PingFrame& frame, double ground_range_m, SeabedModel model,
                                 const BathymetryGrid* bathymetry);

// The seabed point returning slant range `slant_range_m`; empty inside the water column.
std::optional<Eigen::Vector3d> PointAtSlantRange(const PingFrame& frame, double slant_range_m,
                                                 SeabedModel model, const BathymetryGrid* bathymetry);

}  // namespace sss::image
