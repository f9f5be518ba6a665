#include "sss/sim/vehicle.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "sss/core/pose.h"
#include "sss/sim/random.h"

namespace sss::sim {
namespace {

enum Stream : int64_t { kSpeed = 101, kCurrentNorth, kCurrentEast, kCrossTrack, kPhases, kDr };
constexpr double kGravity = 9.81;

Eigen::Vector2d Direction(double heading_rad) {
  return {std::cos(heading_rad), std::sin(heading_rad)};
}
// Unit vector 90 degrees clockwise (to starboard) of heading.
Eigen::Vector2d RightOf(double heading_rad) {
  return {-std::sin(heading_rad), std::cos(heading_rad)};
}

}  // namespace

SurveyPath::SurveyPath(const SurveyPlanOptions& plan) {
  const double radius = 0.5 * plan.line_spacing_m;
  const Eigen::Vector2d along = Direction(plan.line_heading_rad);
  const Eigen::Vector2d across = RightOf(plan.line_heading_rad);
  const double straight = plan.line_length_m + 2.0 * plan.run_in_m;
  struct Line {
    Eigen::Vector2d start;
    double heading_rad, length_m, across_m;
    bool turn_from_previous;  // a semicircle from the previous line (same block), else a transit
    bool previous_reversed;   // the previous line runs against line 0 (so it turns left)
  };
  std::vector<Line> lines;
  for (int block = 0; block < plan.blocks; ++block) {
    const double block_along = block * plan.block_offset_along_m;
    const double block_across = block * plan.block_offset_across_m;
    for (int line = 0; line < plan.lines; ++line) {
      const bool reversed = line % 2 == 1;
      const double heading = plan.line_heading_rad + (reversed ? std::numbers::pi : 0.0);
      const double along_start = reversed ? plan.line_length_m + plan.run_in_m : -plan.run_in_m;
      Eigen::Vector2d start = along_start * along + line * plan.line_spacing_m * across;
      if (block > 0) start += block_along * along + block_across * across;
      lines.push_back({start, heading, straight, line * plan.line_spacing_m + block_across,
                       line > 0, line % 2 == 0});
    }
  }
  if (plan.cross_line) {
    double across_min = lines.front().across_m, across_max = across_min;
    for (const Line& line : lines) {
      across_min = std::min(across_min, line.across_m);
      across_max = std::max(across_max, line.across_m);
    }
    const double end_across = lines.back().across_m;
    const bool to_port = across_max - end_across <= end_across - across_min;
    const double first_across = to_port ? across_max + plan.run_in_m : across_min - plan.run_in_m;
    const double heading =
        plan.line_heading_rad + (to_port ? -0.5 : 0.5) * std::numbers::pi;
    lines.push_back({plan.cross_line_along_m * along + first_across * across, heading,
                     across_max - across_min + 2.0 * plan.run_in_m, 0.0, false, false});
  }

  double s = 0.0;
  for (size_t i = 0; i < lines.size(); ++i) {
    const Line& line = lines[i];
    const int swath = static_cast<int>(i);
    if (i > 0) {
      const Line& previous = lines[i - 1];
      const Eigen::Vector2d end =
          previous.start + previous.length_m * Direction(previous.heading_rad);
      if (line.turn_from_previous) {
        // Lines along line 0 turn right (towards the next line), lines against it turn left.
        const double curvature = (line.previous_reversed ? -1.0 : 1.0) / radius;
        const double length = std::numbers::pi * radius;
        pieces_.push_back(
            {s, length, end, previous.heading_rad, curvature, swath - 1, swath, 0.5 * length});
        s += length;
      } else {
        s = AddTransit(s, end, previous.heading_rad, line.start, line.heading_rad, radius,
                       swath - 1);
      }
    }
    pieces_.push_back({s, line.length_m, line.start, line.heading_rad, 0.0, swath, swath,
                       line.length_m});
    s += line.length_m;
  }
  length_m_ = s;
}

namespace {

// Angle in [0, 2 pi).
double PositiveAngle(double rad) {
  const double two_pi = 2.0 * std::numbers::pi;
  const double wrapped = std::fmod(rad, two_pi);
  return wrapped < 0.0 ? wrapped + two_pi : wrapped;
}

}  // namespace

double SurveyPath::AddTransit(double s_m, const Eigen::Vector2d& start, double heading_rad,
                              const Eigen::Vector2d& end, double end_heading_rad,
                              double radius_m, int swath) {
  // The shortest of the four turn-straight-turn paths (right or left, then right or left). A
  // circle turning with sign d (+1 = right) about centre c passes heading h at c - d r right(h).
  // The straight leaves the first circle and meets the second at one heading phi, so
  // c2 - c1 = L dir(phi) + (d2 - d1) r right(phi).
  struct Candidate {
    double length_m = 1e300, turn1_rad = 0, straight_m = 0, turn2_rad = 0, phi_rad = 0;
    double sign1 = 1, sign2 = 1;
  } best;
  for (const double d1 : {1.0, -1.0})
    for (const double d2 : {1.0, -1.0}) {
      const Eigen::Vector2d c1 = start + d1 * radius_m * RightOf(heading_rad);
      const Eigen::Vector2d c2 = end + d2 * radius_m * RightOf(end_heading_rad);
      const Eigen::Vector2d d = c2 - c1;
      double straight = 0.0, phi = heading_rad;
      if (d1 == d2) {
        straight = d.norm();
        if (straight > 1e-9) phi = std::atan2(d.y(), d.x());
      } else {
        const double offset = (d2 - d1) * radius_m;
        if (d.norm() < std::abs(offset)) continue;  // the circles overlap: no such tangent
        straight = std::sqrt(d.squaredNorm() - offset * offset);
        phi = std::atan2(d.y(), d.x()) - std::atan2(offset, straight);
      }
      Candidate c;
      c.turn1_rad = PositiveAngle(d1 * (phi - heading_rad));
      c.turn2_rad = PositiveAngle(d2 * (end_heading_rad - phi));
      c.straight_m = straight;
      c.length_m = radius_m * (c.turn1_rad + c.turn2_rad) + straight;
      c.phi_rad = phi;
      c.sign1 = d1;
      c.sign2 = d2;
      if (c.length_m < best.length_m) best = c;
    }
  const double half = 0.5 * best.length_m;
  double s = s_m, into = 0.0;
  auto add = [&](const Eigen::Vector2d& from, double heading, double length, double curvature) {
    if (length < 1e-9) return;
    const double split = std::clamp(half - into, 0.0, length);
    pieces_.push_back({s, length, from, heading, curvature, swath, swath + 1, split});
    s += length;
    into += length;
  };
  const Eigen::Vector2d c1 = start + best.sign1 * radius_m * RightOf(heading_rad);
  const Eigen::Vector2d c2 = end + best.sign2 * radius_m * RightOf(end_heading_rad);
  const Eigen::Vector2d tangent1 = c1 - best.sign1 * radius_m * RightOf(best.phi_rad);
  const Eigen::Vector2d tangent2 = c2 - best.sign2 * radius_m * RightOf(best.phi_rad);
  add(start, heading_rad, radius_m * best.turn1_rad, best.sign1 / radius_m);
  add(tangent1, best.phi_rad, best.straight_m, 0.0);
  add(tangent2, best.phi_rad, radius_m * best.turn2_rad, best.sign2 / radius_m);
  return s;
}

const SurveyPath::Piece& SurveyPath::PieceAt(double s_m) const {
  auto it = std::upper_bound(pieces_.begin(), pieces_.end(), s_m,
                             [](double s, const Piece& p) { return s < p.s0_m; });
  return it == pieces_.begin() ? pieces_.front() : *(it - 1);
}

Eigen::Vector2d SurveyPath::PositionAt(double s_m) const {
  const Piece& p = PieceAt(s_m);
  const double ds = s_m - p.s0_m;
  if (p.curvature_per_m == 0.0) return p.start + ds * Direction(p.heading_rad);
  const double inv = 1.0 / p.curvature_per_m;
  const Eigen::Vector2d centre = p.start + inv * RightOf(p.heading_rad);
  return centre - inv * RightOf(p.heading_rad + p.curvature_per_m * ds);
}

double SurveyPath::HeadingAt(double s_m) const {
  const Piece& p = PieceAt(s_m);
  return WrapAngle(p.heading_rad + p.curvature_per_m * (s_m - p.s0_m));
}

double SurveyPath::CurvatureAt(double s_m) const { return PieceAt(s_m).curvature_per_m; }

int SurveyPath::SwathAt(double s_m) const {
  const Piece& p = PieceAt(s_m);
  return s_m - p.s0_m < p.split_m ? p.swath : p.swath_second;
}

Extent SurveyPath::Bounds() const {
  Extent e{1e300, -1e300, 1e300, -1e300};
  for (double s = 0.0; s <= length_m_; s += 1.0) {
    const Eigen::Vector2d p = PositionAt(std::min(s, length_m_));
    e.north_min_m = std::min(e.north_min_m, p.x());
    e.north_max_m = std::max(e.north_max_m, p.x());
    e.east_min_m = std::min(e.east_min_m, p.y());
    e.east_max_m = std::max(e.east_max_m, p.y());
  }
  return e;
}

VehicleTracks SimulateVehicle(const SurveyPath& path, const VehicleOptions& v,
                              const DeadReckoningOptions& dr, double ping_rate_hz,
                              const BathymetryGrid& seabed, uint64_t seed) {
  const double dt = 1.0 / ping_rate_hz;
  Rng rng(HashSeed(seed, {kSpeed}));
  GaussMarkov speed(dt, v.speed_correlation_s, rng);
  GaussMarkov current_north(dt, v.current_correlation_s, rng);
  GaussMarkov current_east(dt, v.current_correlation_s, rng);
  GaussMarkov cross_track(dt, v.cross_track_correlation_s, rng);
  Rng phases(HashSeed(seed, {kPhases}));
  const double roll_phase = phases.Uniform(0.0, 2 * std::numbers::pi);
  const double pitch_phase = phases.Uniform(0.0, 2 * std::numbers::pi);
  const double yaw_phase = phases.Uniform(0.0, 2 * std::numbers::pi);
  const double omega = 2.0 * std::numbers::pi / v.attitude_period_s;

  VehicleTracks tracks;
  double s = 0.0;
  Eigen::Vector2d start = path.PositionAt(0.0);
  double depth = v.altitude_mode == AltitudeMode::kHoldAltitude
                     ? seabed.DepthAt(start.x(), start.y()) - v.altitude_m
                     : v.depth_m;
  const double depth_gain = 1.0 - std::exp(-dt / v.depth_response_s);
  for (int k = 0; s <= path.LengthM(); ++k) {
    const double t = k * dt;
    const double heading = path.HeadingAt(s);
    const Eigen::Vector2d tangent = Direction(heading), right = RightOf(heading);
    const Eigen::Vector2d current(v.current_north_mps + v.current_variation_mps * current_north.Value(),
                                  v.current_east_mps + v.current_variation_mps * current_east.Value());
    const double water_speed = v.speed_mps * (1.0 + v.speed_variation * speed.Value());
    // Crab into the current so that the ground track follows the line.
    const double cross = -current.dot(right);
    const double forward = std::sqrt(std::max(water_speed * water_speed - cross * cross,
                                              0.1 * water_speed * water_speed));
    const Eigen::Vector2d through_water = forward * tangent + cross * right;
    const double ground_speed = forward + current.dot(tangent);
    const double yaw = std::atan2(through_water.y(), through_water.x()) +
                       v.yaw_amplitude_rad * std::sin(omega * t + yaw_phase);

    const Eigen::Vector2d horizontal =
        path.PositionAt(s) + v.cross_track_error_m * cross_track.Value() * right;
    const double seabed_depth = seabed.DepthAt(horizontal.x(), horizontal.y());
    const double next_depth =
        v.altitude_mode == AltitudeMode::kHoldAltitude
            ? depth + (seabed_depth - v.altitude_m - depth) * depth_gain
            : v.depth_m;
    const double climb_pitch = std::atan2(-(next_depth - depth), std::max(ground_speed * dt, 1e-6));
    const double bank = std::atan(ground_speed * ground_speed * path.CurvatureAt(s) / kGravity);

    const int swath = path.SwathAt(s);
    if (swath >= static_cast<int>(tracks.truth.size())) tracks.truth.resize(swath + 1);
    PingNav ping;
    ping.time_s = t;
    ping.position_m = Eigen::Vector3d(horizontal.x(), horizontal.y(), depth);
    ping.rpy_rad = Eigen::Vector3d(bank + v.roll_amplitude_rad * std::sin(0.7 * omega * t + roll_phase),
                                   climb_pitch + v.pitch_amplitude_rad * std::sin(omega * t + pitch_phase),
                                   WrapAngle(yaw));
    ping.altitude_m = seabed_depth - depth;
    ping.speed_mps = ground_speed;
    tracks.truth[swath].push_back(ping);

    s += ground_speed * dt;
    depth = next_depth;
    speed.Step(rng);
    current_north.Step(rng);
    current_east.Step(rng);
    cross_track.Step(rng);
  }
  // Speed over ground from the actual motion (guidance error included).
  const PingNav* previous = nullptr;
  for (Trajectory& swath : tracks.truth)
    for (PingNav& ping : swath) {
      if (previous) {
        const double moved = (ping.position_m - previous->position_m).head<2>().norm();
        ping.speed_mps = moved / (ping.time_s - previous->time_s);
      }
      previous = &ping;
    }
  tracks.dead_reckoning = IntegrateDeadReckoning(tracks.truth, dr, seed);
  tracks.distance_m = MeasureDrift(tracks.truth, tracks.dead_reckoning).distance_m;
  return tracks;
}

std::vector<Trajectory> IntegrateDeadReckoning(const std::vector<Trajectory>& truth,
                                               const DeadReckoningOptions& dr, uint64_t seed) {
  std::vector<Trajectory> out(truth.size());
  Rng rng(HashSeed(seed, {kDr}));
  const double k = dr.drift_percent / 100.0;
  auto random_sign = [&rng]() { return rng.Uniform() < 0.5 ? -1.0 : 1.0; };
  const double bias_magnitude = k * std::sqrt((1.0 - dr.world_error_share) / 2.0);
  // The configured errors are added after the draws, so the random streams do not change.
  const double heading_bias = bias_magnitude * random_sign() + dr.heading_bias_rad;
  const double speed_scale = bias_magnitude * random_sign() + dr.speed_scale_error;
  // World-frame velocity error: |error| = k * speed * sqrt(world share), direction turning as a
  // random walk of ~1 rad per correlation time.
  const double world_rate = k * std::sqrt(dr.world_error_share);
  double world_direction = rng.Uniform(0.0, 2.0 * std::numbers::pi);
  const double direction_walk = 1.0 / std::sqrt(dr.world_error_correlation_s);  // rad/sqrt(s)

  const PingNav* previous_truth = nullptr;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double heading_walk = 0.0;
  for (size_t w = 0; w < truth.size(); ++w) {
    for (const PingNav& ping : truth[w]) {
      PingNav logged = ping;
      if (!previous_truth) {
        position = ping.position_m.head<2>();  // DR starts at the true first pose
      } else {
        const double dt = ping.time_s - previous_truth->time_s;
        const Eigen::Vector2d moved = (ping.position_m - previous_truth->position_m).head<2>();
        const double speed = moved.norm() / dt;
        // The DVL measures the true velocity in the body frame; the INS rotates it with its
        // (biased) heading; both carry scale error and noise.
        const double true_yaw = previous_truth->rpy_rad.z();
        const Eigen::Rotation2Dd to_body(-true_yaw);
        const Eigen::Vector2d body_velocity = to_body * (moved / dt);
        const Eigen::Rotation2Dd to_world(true_yaw + heading_bias + heading_walk);
        Eigen::Vector2d velocity = to_world * (body_velocity * (1.0 + speed_scale));
        velocity += Eigen::Vector2d(rng.Normal(), rng.Normal()) * dr.velocity_noise_mps;
        velocity += speed * world_rate *
                    Eigen::Vector2d(std::cos(world_direction), std::sin(world_direction));
        position += velocity * dt;
        logged.speed_mps = velocity.norm();
        world_direction += direction_walk * std::sqrt(dt) * rng.Normal();
        heading_walk += dr.heading_random_walk_rad_per_sqrt_s * std::sqrt(dt) * rng.Normal();
      }
      logged.position_m.head<2>() = position;
      logged.position_m.z() += dr.depth_noise_m * rng.Normal();
      logged.rpy_rad.x() += dr.roll_pitch_noise_rad * rng.Normal();
      logged.rpy_rad.y() += dr.roll_pitch_noise_rad * rng.Normal();
      logged.rpy_rad.z() = WrapAngle(logged.rpy_rad.z() + heading_bias + heading_walk +
                                     dr.heading_noise_rad * rng.Normal());
      logged.altitude_m += dr.altitude_noise_m * rng.Normal();
      out[w].push_back(logged);
      previous_truth = &ping;
    }
  }
  return out;
}

DriftStatistics MeasureDrift(const std::vector<Trajectory>& truth,
                             const std::vector<Trajectory>& dead_reckoning) {
  DriftStatistics stats;
  double sum_sq = 0.0;
  int count = 0;
  const PingNav* previous = nullptr;
  for (size_t w = 0; w < truth.size(); ++w)
    for (size_t p = 0; p < truth[w].size(); ++p) {
      const PingNav& ping = truth[w][p];
      if (previous) stats.distance_m += (ping.position_m - previous->position_m).head<2>().norm();
      previous = &ping;
      const double error = (dead_reckoning[w][p].position_m - ping.position_m).head<2>().norm();
      sum_sq += error * error;
      ++count;
      stats.max_error_m = std::max(stats.max_error_m, error);
      stats.final_error_m = error;
    }
  stats.rms_error_m = count ? std::sqrt(sum_sq / count) : 0.0;
  stats.final_error_percent = stats.distance_m > 0 ? 100.0 * stats.final_error_m / stats.distance_m : 0;
  return stats;
}

}  // namespace sss::sim
