#include "sss/gis/layers.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sss/core/pose.h"

namespace sss::gis {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

bool IsLayerNamePart(const std::string& name) {
  if (name.empty()) return false;
  for (const char c : name) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  }
  return true;
}

LonLat LonLatOf(const geo::LocalFrame& frame, const Eigen::Vector3d& world_m) {
  const GeodeticOrigin geodetic = frame.ToGeodetic(world_m);
  return {geodetic.longitude_deg, geodetic.latitude_deg};
}

Layer SwathLines(const NamedTrajectory& trajectory, const geo::LocalFrame& frame) {
  Layer layer{"trajectory_" + trajectory.name,
              GeometryType::kLineString,
              {{"trajectory", FieldType::kString},
               {"swath", FieldType::kInteger},
               {"pings", FieldType::kInteger},
               {"first_time_s", FieldType::kReal},
               {"last_time_s", FieldType::kReal}},
              {}};
  for (std::size_t swath = 0; swath < trajectory.per_swath.size(); ++swath) {
    const Trajectory& nav = trajectory.per_swath[swath];
    if (nav.size() < 2) continue;  // RFC 7946: a LineString has >= 2 positions
    Feature feature;
    for (const PingNav& ping : nav) feature.positions.push_back(LonLatOf(frame, ping.position_m));
    feature.values = {trajectory.name, static_cast<int>(swath), static_cast<int>(nav.size()),
                      nav.front().time_s, nav.back().time_s};
    layer.features.push_back(std::move(feature));
  }
  return layer;
}

Layer PingPoints(const NamedTrajectory& trajectory, const geo::LocalFrame& frame) {
  Layer layer{"trajectory_" + trajectory.name + "_pings",
              GeometryType::kPoint,
              {{"trajectory", FieldType::kString},
               {"swath", FieldType::kInteger},
               {"ping", FieldType::kInteger},
               {"time_s", FieldType::kReal},
               {"depth_m", FieldType::kReal},
               {"altitude_m", FieldType::kReal},
               {"heading_deg", FieldType::kReal},
               {"roll_deg", FieldType::kReal},
               {"pitch_deg", FieldType::kReal},
               {"speed_mps", FieldType::kReal}},
              {}};
  const double origin_height_m = frame.origin().height_m;
  for (std::size_t swath = 0; swath < trajectory.per_swath.size(); ++swath) {
    const Trajectory& nav = trajectory.per_swath[swath];
    for (std::size_t ping = 0; ping < nav.size(); ++ping) {
      const PingNav& p = nav[ping];
      layer.features.push_back(
          {{LonLatOf(frame, p.position_m)},
           {trajectory.name, static_cast<int>(swath), static_cast<int>(ping), p.time_s,
            p.position_m.z() - origin_height_m, p.altitude_m, HeadingDeg(p.rpy_rad.z()),
            p.rpy_rad.x() * kRadToDeg, p.rpy_rad.y() * kRadToDeg, p.speed_mps}});
    }
  }
  return layer;
}

const PingNav& ClosurePing(std::span<const Trajectory> trajectory, int swath, int ping,
                           const slam::LoopClosure& closure) {
  if (swath < 0 || static_cast<std::size_t>(swath) >= trajectory.size() || ping < 0 ||
      static_cast<std::size_t>(ping) >= trajectory[swath].size()) {
    throw std::invalid_argument(fmt::format(
        "LoopClosureLayer: closure ({}, {}) - ({}, {}): ping {} of swath {} is not in the "
        "trajectory",
        closure.swath_a, closure.ping_a, closure.swath_b, closure.ping_b, ping, swath));
  }
  return trajectory[swath][ping];
}

}  // namespace

double HeadingDeg(double yaw_rad) {
  double deg = std::fmod(yaw_rad * kRadToDeg, 360.0);
  if (deg < 0.0) deg += 360.0;
  return deg >= 360.0 ? 0.0 : deg;  // -1e-18 rad: -tiny + 360 rounds to 360
}

std::vector<Layer> TrajectoryLayers(const std::vector<NamedTrajectory>& trajectories,
                                    const geo::LocalFrame& frame) {
  std::vector<Layer> layers;
  for (const NamedTrajectory& trajectory : trajectories) {
    if (!IsLayerNamePart(trajectory.name)) {
      throw std::invalid_argument("TrajectoryLayers: trajectory name '" + trajectory.name +
                                  "': expected lower case letters, digits and '_'");
    }
    layers.push_back(SwathLines(trajectory, frame));
    layers.push_back(PingPoints(trajectory, frame));
  }
  return layers;
}

Layer LoopClosureLayer(std::span<const slam::LoopClosure> closures,
                       std::span<const Trajectory> trajectory, const geo::LocalFrame& frame) {
  Layer layer{"loop_closures", GeometryType::kLineString, {}, {}};
  for (const char* name : {"swath_a", "ping_a", "swath_b", "ping_b"}) {
    layer.fields.push_back({name, FieldType::kInteger});
  }
  layer.fields.push_back({"outcome", FieldType::kString});
  layer.fields.push_back({"matches", FieldType::kInteger});
  for (const char* name : {"x_m", "y_m", "z_m", "roll_rad", "pitch_rad", "yaw_rad", "sigma_x_m",
                           "sigma_y_m", "sigma_z_m", "sigma_roll_rad", "sigma_pitch_rad",
                           "sigma_yaw_rad", "disagreement_before_m", "disagreement_after_m"}) {
    layer.fields.push_back({name, FieldType::kReal});
  }
  for (const slam::LoopClosure& c : closures) {
    const PingNav& a = ClosurePing(trajectory, c.swath_a, c.ping_a, c);
    const PingNav& b = ClosurePing(trajectory, c.swath_b, c.ping_b, c);
    Feature feature;
    feature.positions = {LonLatOf(frame, a.position_m), LonLatOf(frame, b.position_m)};
    feature.values = {c.swath_a, c.ping_a, c.swath_b, c.ping_b, slam::OutcomeName(c.outcome),
                      c.matches};
    const Eigen::Vector3d rpy = RollPitchYawFromRotation(c.a_from_b.linear());
    for (int k = 0; k < 3; ++k) feature.values.emplace_back(c.a_from_b.translation()[k]);
    for (int k = 0; k < 3; ++k) feature.values.emplace_back(rpy[k]);
    // A negative variance (no usable covariance) gives NaN, written as null.
    for (int k = 0; k < 6; ++k) feature.values.emplace_back(std::sqrt(c.covariance(k, k)));
    feature.values.emplace_back(c.disagreement_before_m);
    feature.values.emplace_back(c.disagreement_after_m);
    layer.features.push_back(std::move(feature));
  }
  return layer;
}

}  // namespace sss::gis
