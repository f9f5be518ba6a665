#include "sss/image/ping_frame.h"

#include <cmath>

#include "sss/core/sonar_geometry.h"

namespace sss::image {

PingFrame MakePingFrame(const Trajectory& nav, double ping, const SonarDescription& sonar, Side side) {
  const Eigen::Isometry3d sensor = WorldFromSensorAtPing(nav, ping, sonar, side);
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  PingFrame frame;
  frame.side = side;
  frame.sensor_world_m = sensor.translation();
  frame.forward = sensor.linear().col(0);
  frame.across = (side == Side::kStarboard ? 1.0 : -1.0) * z.cross(frame.forward).normalized();
  frame.down = (z - z.dot(frame.forward) * frame.forward).normalized();
  // Flat model: the seabed lies `altitude` below the body origin (vertical DVL/altimeter range).
  const double clamped = std::clamp(ping, 0.0, static_cast<double>(nav.size() - 1));
  const size_t i0 = static_cast<size_t>(std::floor(clamped));
  const size_t i1 = std::min(i0 + 1, nav.size() - 1);
  const double t = clamped - static_cast<double>(i0);
  auto seabed = [&](size_t i) { return nav[i].position_m.z() + nav[i].altitude_m; };
  frame.seabed_depth_m = (1.0 - t) * seabed(i0) + t * seabed(i1);
  return frame;
}

GroundSample SampleAtGroundRange(const PingFrame& f, double ground_range_m, SeabedModel model,
                                 const BathymetryGrid* bathymetry) {
  GroundSample sample;
  const Eigen::Vector3d horizontal = f.sensor_world_m + ground_range_m * f.across;
  if (model == SeabedModel::kFlat) {
    const FlatSeabed seabed(f);
    sample.point_world_m = horizontal + seabed.along_down_m * f.down;
    sample.slant_range_m = seabed.SlantRange(ground_range_m);
    sample.cos_incidence = seabed.CosIncidence(sample.slant_range_m);
    return sample;
  }
  // Bathymetry: fixed-point iteration on the distance along `down` (the plane is nearly
  // vertical, so the seabed point moves little horizontally between iterations).
  double b = (bathymetry->DepthAt(horizontal.x(), horizontal.y()) - f.sensor_world_m.z()) / f.down.z();
  for (int it = 0; it < 3; ++it) {
    const Eigen::Vector3d p = horizontal + b * f.down;
    b = (bathymetry->DepthAt(p.x(), p.y()) - f.sensor_world_m.z()) / f.down.z();
  }
  sample.point_world_m = horizontal + b * f.down;
  const Eigen::Vector3d ray = sample.point_world_m - f.sensor_world_m;
  sample.slant_range_m = ray.norm();
  const Eigen::Vector2d g = bathymetry->GradientAt(sample.point_world_m.x(), sample.point_world_m.y());
  const Eigen::Vector3d up_normal = Eigen::Vector3d(g.x(), g.y(), -1.0).normalized();
  sample.cos_incidence = sample.slant_range_m > 0.0 ? -ray.dot(up_normal) / sample.slant_range_m : 1.0;
  return sample;
}

std::optional<Eigen::Vector3d> PointAtSlantRange(const PingFrame& f, double slant_range_m,
                                                 SeabedModel model, const BathymetryGrid* bathymetry) {
  if (model == SeabedModel::kFlat) {
    const double b = (f.seabed_depth_m - f.sensor_world_m.z()) / f.down.z();
    if (!(slant_range_m > b) || b <= 0.0) return std::nullopt;  // water column
    const double ground = std::sqrt(slant_range_m * slant_range_m - b * b);
    return Eigen::Vector3d(f.sensor_world_m + ground * f.across + b * f.down);
  }
  // The sensor pose whose y-z plane is this frame's plane.
  Eigen::Isometry3d sensor = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d y = (f.side == Side::kStarboard ? 1.0 : -1.0) * f.across;
  sensor.linear().col(0) = f.forward;
  sensor.linear().col(1) = y;
  sensor.linear().col(2) = f.forward.cross(y);
  sensor.translation() = f.sensor_world_m;
  return CastSlantRangeOntoSeabed(sensor, f.side, slant_range_m, *bathymetry);
}

}  // namespace sss::image
