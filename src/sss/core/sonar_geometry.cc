#include "sss/core/sonar_geometry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sss/core/pose.h"

namespace sss {
namespace {

Eigen::Vector3d PointInPlane(const Eigen::Isometry3d& world_from_sensor, double side_sign,
                             double range, double depression) {
  const Eigen::Vector3d in_sensor(0.0, side_sign * range * std::cos(depression),
                                  range * std::sin(depression));
  return world_from_sensor * in_sensor;
}

// Positive while the point is in the water above the seabed.
double HeightAboveSeabed(const Eigen::Vector3d& p, const BathymetryGrid& seabed) {
  return seabed.DepthAt(p.x(), p.y()) - p.z();
}

Eigen::Isometry3d SensorPose(const Eigen::Isometry3d& world_from_body,
                             const Eigen::Vector3d& lever_arm) {
  Eigen::Isometry3d pose = world_from_body;
  pose.translation() += world_from_body.linear() * lever_arm;
  return pose;
}

}  // namespace

std::optional<Eigen::Vector3d> CastSlantRangeOntoSeabed(const Eigen::Isometry3d& world_from_sensor,
                                                        Side side, double slant_range_m,
                                                        const BathymetryGrid& seabed,
                                                        const RayCastOptions& options) {
  if (seabed.Empty() || !(slant_range_m > 0.0)) return std::nullopt;
  const double side_sign = side == Side::kStarboard ? 1.0 : -1.0;
  // March down the range circle with arc steps of half a cell, then bisect the first crossing.
  const double step =
      std::min(0.5 * seabed.cell_size_m / slant_range_m, 0.01);
  const double end = std::numbers::pi / 2;
  double previous = options.min_depression_rad;
  if (HeightAboveSeabed(PointInPlane(world_from_sensor, side_sign, slant_range_m, previous),
                        seabed) <= 0.0)
    return std::nullopt;  // the circle starts inside the seabed: no valid first crossing
  for (double angle = previous + step;; angle += step) {
    angle = std::min(angle, end);
    const Eigen::Vector3d p = PointInPlane(world_from_sensor, side_sign, slant_range_m, angle);
    if (HeightAboveSeabed(p, seabed) <= 0.0) {
      double lo = previous, hi = angle;
      while ((hi - lo) * slant_range_m > options.tolerance_m) {
        const double mid = 0.5 * (lo + hi);
        const Eigen::Vector3d q = PointInPlane(world_from_sensor, side_sign, slant_range_m, mid);
        (HeightAboveSeabed(q, seabed) > 0.0 ? lo : hi) = mid;
      }
      return PointInPlane(world_from_sensor, side_sign, slant_range_m, 0.5 * (lo + hi));
    }
    if (angle >= end) return std::nullopt;
    previous = angle;
  }
}

bool IsVisibleFrom(const Eigen::Vector3d& sensor_world_m, const Eigen::Vector3d& point_world_m,
                   const BathymetryGrid& seabed, double clearance_m) {
  const Eigen::Vector3d delta = point_world_m - sensor_world_m;
  const double horizontal = delta.head<2>().norm();
  const int steps = std::max(2, static_cast<int>(horizontal / (0.5 * seabed.cell_size_m)));
  // Skip the last half metre: the point itself lies on the seabed.
  const double last = std::max(0.0, 1.0 - 0.5 / std::max(delta.norm(), 1e-9));
  for (int i = 1; i < steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    if (t > last) break;
    const Eigen::Vector3d p = sensor_world_m + t * delta;
    if (HeightAboveSeabed(p, seabed) < clearance_m) return false;
  }
  return true;
}

std::vector<Eigen::Isometry3d> BodyPoses(const Trajectory& nav) {
  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(nav.size());
  for (const PingNav& ping : nav) poses.push_back(ping.WorldFromBody());
  return poses;
}

std::vector<PixelObservation> ObservePoint(const std::vector<Eigen::Isometry3d>& world_from_body,
                                           const SonarDescription& sonar,
                                           const Eigen::Vector3d& point_world_m) {
  std::vector<PixelObservation> observations;
  const int n = static_cast<int>(world_from_body.size());
  const double max_range = sonar.max_range_m;
  // Signed along-track coordinate of the point in the body frame of ping i, and its side.
  auto along = [&](const Eigen::Isometry3d& body, Side side) {
    const Eigen::Isometry3d sensor = SensorPose(body, sonar.LeverArm(side));
    return (sensor.inverse() * point_world_m).x();
  };
  for (int i = 0; i + 1 < n; ++i) {
    const Eigen::Vector3d d0 = point_world_m - world_from_body[i].translation();
    if (d0.head<2>().norm() > max_range + 10.0) continue;
    const Eigen::Vector3d in_body = world_from_body[i].inverse() * point_world_m;
    const Side side = in_body.y() >= 0.0 ? Side::kStarboard : Side::kPort;
    const double f0 = along(world_from_body[i], side);
    const double f1 = along(world_from_body[i + 1], side);
    if (!(f0 <= 0.0 && f1 > 0.0) && !(f0 >= 0.0 && f1 < 0.0)) continue;
    if (std::abs(f0) > 50.0 || std::abs(f1) > 50.0) continue;  // far-away wrap-around
    // Bisection on the interpolated pose: robust for any attitude change between pings. A point
    // exactly in ping i's plane (f0 == 0) is seen at ping i.
    double lo = 0.0, hi = f0 == 0.0 ? 0.0 : 1.0, f_lo = f0;
    for (int it = 0; it < 48 && hi > lo; ++it) {
      const double mid = 0.5 * (lo + hi);
      const double f_mid =
          along(InterpolatePose(world_from_body[i], world_from_body[i + 1], mid), side);
      if ((f_mid <= 0.0) == (f_lo <= 0.0)) {
        lo = mid;
        f_lo = f_mid;
      } else {
        hi = mid;
      }
    }
    const double t = 0.5 * (lo + hi);
    const Eigen::Isometry3d sensor = SensorPose(
        InterpolatePose(world_from_body[i], world_from_body[i + 1], t), sonar.LeverArm(side));
    const Eigen::Vector3d in_sensor = sensor.inverse() * point_world_m;
    const double range = in_sensor.norm();
    if (range >= max_range || (in_sensor.y() >= 0.0) != (side == Side::kStarboard)) continue;
    observations.push_back({i + t, sonar.ColumnOfSlantRange(range, side), side, range});
  }
  return observations;
}

}  // namespace sss
