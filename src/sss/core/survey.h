#pragma once
// The survey data model: sonar, swaths (waterfall + per-ping navigation), geodetic origin,
// optional bathymetry and optional ground truth. See docs/formats.md for the folder format.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "sss/core/bathymetry.h"
#include "sss/core/sonar.h"

namespace sss {

// One ping's navigation as logged (or true): the vehicle body pose in the world frame (NED).
struct PingNav {
  double time_s = 0.0;                                    // seconds (survey clock)
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();   // body origin in world NED, m
  Eigen::Vector3d rpy_rad = Eigen::Vector3d::Zero();      // roll, pitch, yaw (ZYX), rad
  double altitude_m = 0.0;                                // above the seabed, m
  double speed_mps = 0.0;                                 // speed over ground, m/s

  Eigen::Isometry3d WorldFromBody() const;
};

using Trajectory = std::vector<PingNav>;

// One survey line: the raw waterfall (rows = pings, 2 * bins_per_side slant-range columns,
// port half then starboard half, see sonar.h) and its per-ping navigation.
struct Swath {
  std::string name;
  cv::Mat_<float> waterfall;  // linear echo intensity, arbitrary units
  Trajectory nav;             // one entry per waterfall row

  int NumPings() const { return static_cast<int>(nav.size()); }
};

// Geodetic position of the world frame's origin (WGS84).
struct GeodeticOrigin {
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;  // ellipsoidal height, m
};

// A seabed point seen in two swaths: (fractional) pixel (ping = row, bin = column) in each raw
// waterfall, and its true position in the world frame.
struct Correspondence {
  int swath_a = 0;
  double ping_a = 0.0;
  double bin_a = 0.0;
  int swath_b = 0;
  double ping_b = 0.0;
  double bin_b = 0.0;
  Eigen::Vector3d point_world_m = Eigen::Vector3d::Zero();
};

// A detected match between two raw waterfall pixels (ping = row, bin = column, fractional), with
// a score (the descriptor distance: lower is better).
struct PixelMatch {
  int swath_a = 0;
  double ping_a = 0.0;
  double bin_a = 0.0;
  int swath_b = 0;
  double ping_b = 0.0;
  double bin_b = 0.0;
  double score = 0.0;
};

struct GroundTruth {
  std::vector<Trajectory> trajectory;  // per swath, one entry per ping
  std::vector<Correspondence> correspondences;
};

struct Survey {
  std::string name;
  SonarDescription sonar;
  std::optional<GeodeticOrigin> origin;
  std::vector<Swath> swaths;
  std::optional<BathymetryGrid> bathymetry;  // true seabed for simulated surveys
  std::optional<GroundTruth> truth;

  int NumPings() const;
};

// The logged (dead-reckoning) navigation of every swath.
std::vector<Trajectory> LoggedNavigation(const Survey& survey);

// The body pose at a fractional ping index (linear/slerp between neighbouring pings; clamped to
// the first and last ping).
Eigen::Isometry3d WorldFromBodyAtPing(const Trajectory& nav, double ping);
// The sensor pose of `side` at a fractional ping: body pose composed with the lever arm.
Eigen::Isometry3d WorldFromSensorAtPing(const Trajectory& nav, double ping,
                                        const SonarDescription& sonar, Side side);

}  // namespace sss
