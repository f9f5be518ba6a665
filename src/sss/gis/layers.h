#pragma once
// The GIS view of a run: trajectories and loop closures as layers of WGS 84 longitude/latitude
// features with typed attributes. One model feeds both writers (geojson.h, geopackage.h), so the
// GeoJSON files and the GeoPackage carry the same features and fields (docs/formats.md,
// "GIS outputs").

#include <span>
#include <string>
#include <variant>
#include <vector>

#include "sss/core/survey.h"
#include "sss/geo/local_frame.h"
#include "sss/slam/loop_closure.h"

namespace sss::gis {

enum class FieldType { kInteger, kReal, kString };

// An attribute column; its unit is in its name (`depth_m`, `heading_deg`).
struct Field {
  std::string name;
  FieldType type = FieldType::kReal;
};

// An attribute value; its alternative matches its Field's type (int: kInteger, double: kReal,
// string: kString). A non-finite double is written as null.
using FieldValue = std::variant<int, double, std::string>;

enum class GeometryType { kPoint, kLineString };

// A WGS 84 (EPSG:4326) position, degrees.
struct LonLat {
  double longitude_deg = 0.0;
  double latitude_deg = 0.0;
};

struct Feature {
  std::vector<LonLat> positions;   // one for a point, >= 2 for a line string
  std::vector<FieldValue> values;  // one per field of the layer, in the layer's field order
};

struct Layer {
  std::string name;  // GeoPackage table name: lower case letters, digits and '_'
  GeometryType geometry = GeometryType::kPoint;
  std::vector<Field> fields;
  std::vector<Feature> features;
};

// A trajectory of a run under its name.
struct NamedTrajectory {
  // "dr", "slam", ...: the `trajectory` attribute and the layer names trajectory_<name> and
  // trajectory_<name>_pings. Lower case letters, digits and '_'.
  std::string name;
  // Per swath (index = swath number), one PingNav per ping, world frame (NED).
  std::span<const Trajectory> per_swath;
};

// Compass heading of a world-frame yaw: degrees clockwise from north, in [0, 360). North is the
// world frame's x axis (grid north of its local transverse Mercator; true north differs by the
// meridian convergence, ~0.015 deg 1 km east or west of the origin at 59 deg latitude).
double HeadingDeg(double yaw_rad);

// For each trajectory in order, two layers:
// - `trajectory_<name>`: line strings, one per swath with >= 2 pings, through its ping positions;
//   fields trajectory, swath, pings, first_time_s, last_time_s.
// - `trajectory_<name>_pings`: points, one per ping; fields trajectory, swath, ping, time_s,
//   depth_m (z below the ellipsoidal height 0, i.e. z - origin height), altitude_m, heading_deg
//   (HeadingDeg), roll_deg (starboard down > 0), pitch_deg (bow up > 0), speed_mps.
// Throws std::invalid_argument for a name that is not a valid layer name part.
std::vector<Layer> TrajectoryLayers(const std::vector<NamedTrajectory>& trajectories,
                                    const geo::LocalFrame& frame);

// The layer `loop_closures`: one line string per closure (every relative-pose problem, whatever
// its outcome), from ping a's to ping b's position on `trajectory` (per swath). Fields swath_a,
// ping_a, swath_b, ping_b, outcome (slam::OutcomeName), matches, the relative pose as in
// loop_closures.csv (x_m, y_m, z_m: b's position in a's body frame; roll_rad, pitch_rad, yaw_rad:
// ZYX), its sigmas (sigma_x_m .. sigma_z_m, sigma_roll_rad .. sigma_yaw_rad: square roots of
// the covariance diagonal), disagreement_before_m, disagreement_after_m.
// Throws std::invalid_argument when a closure's ping is not in `trajectory`.
Layer LoopClosureLayer(std::span<const slam::LoopClosure> closures,
                       std::span<const Trajectory> trajectory, const geo::LocalFrame& frame);

}  // namespace sss::gis
