#pragma once
// Side-scan geometry shared by the simulator and the front end: where a slant-range return lies
// on the seabed (ray casting in the across-track plane) and where a seabed point appears in a
// waterfall (which fractional ping's across-track plane contains it, at which slant range).

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sss/core/bathymetry.h"
#include "sss/core/sonar.h"
#include "sss/core/survey.h"

namespace sss {

struct RayCastOptions {
  double min_depression_rad = -0.5;  // start of the search, above the sensor's horizontal, rad
  double tolerance_m = 1e-4;         // bisection stops when the bracket is this short, m
};

// The seabed point that returns slant range `slant_range_m` on `side`: the first crossing of the
// seabed by the range circle in the sensor's across-track plane (x_sensor = 0), searched from
// the sensor's horizontal downwards. Empty when the circle does not reach the seabed (water
// column) or the grid is empty.
std::optional<Eigen::Vector3d> CastSlantRangeOntoSeabed(const Eigen::Isometry3d& world_from_sensor,
                                                        Side side, double slant_range_m,
                                                        const BathymetryGrid& seabed,
                                                        const RayCastOptions& options = {});

// True when the straight segment from the sensor to `point_world_m` stays above the seabed
// (no occluder closer than `clearance_m` below the line of sight): the point is not in shadow.
bool IsVisibleFrom(const Eigen::Vector3d& sensor_world_m, const Eigen::Vector3d& point_world_m,
                   const BathymetryGrid& seabed, double clearance_m = 0.02);

// A pixel in one waterfall that sees a world point.
struct PixelObservation {
  double ping = 0.0;    // fractional row
  double column = 0.0;  // fractional column (see sonar.h)
  Side side = Side::kStarboard;
  double slant_range_m = 0.0;
};

// Every fractional ping at which `point_world_m` crosses the sensor's across-track plane within
// the sonar's range, with its column. `world_from_body` holds one pose per ping of the swath.
std::vector<PixelObservation> ObservePoint(const std::vector<Eigen::Isometry3d>& world_from_body,
                                           const SonarDescription& sonar,
                                           const Eigen::Vector3d& point_world_m);

// world_from_body of every ping of a trajectory.
std::vector<Eigen::Isometry3d> BodyPoses(const Trajectory& nav);

}  // namespace sss
