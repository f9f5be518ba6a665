#include "sss/sim/vehicle.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "sss/core/pose.h"
#include "sss/sim/seabed.h"
#include "sss/sim/simulator.h"

namespace sss::sim {
namespace {

TEST(SurveyPathTest, LawnmowerGeometry) {
  SurveyPlanOptions plan;
  plan.lines = 3;
  plan.line_length_m = 100.0;
  plan.line_spacing_m = 20.0;
  plan.run_in_m = 10.0;
  const SurveyPath path(plan);
  // Straights of 120 m and two semicircles of radius 10 m.
  EXPECT_NEAR(path.LengthM(), 3 * 120.0 + 2 * M_PI * 10.0, 1e-9);
  EXPECT_TRUE(path.PositionAt(0.0).isApprox(Eigen::Vector2d(-10.0, 0.0)));
  // End of the first turn is the start of line 1, 20 m east, heading south.
  const double s1 = 120.0 + M_PI * 10.0;
  EXPECT_NEAR((path.PositionAt(s1) - Eigen::Vector2d(110.0, 20.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(std::abs(path.HeadingAt(s1 + 1.0)), M_PI, 1e-9);
  // Turns are split at their middle.
  EXPECT_EQ(path.SwathAt(120.0 + 0.49 * M_PI * 10.0), 0);
  EXPECT_EQ(path.SwathAt(120.0 + 0.51 * M_PI * 10.0), 1);
  EXPECT_EQ(path.SwathAt(path.LengthM()), 2);
}

// Two blocks and a cross line: every line where the plan puts it, the transits continuous in
// position and heading, each transit split at its middle, the cross line across all lines.
TEST(SurveyPathTest, TwoBlocksAndACrossLine) {
  SurveyPlanOptions plan;
  plan.lines = 4;
  plan.line_length_m = 300.0;
  plan.line_spacing_m = 40.0;
  plan.run_in_m = 20.0;
  plan.blocks = 2;
  plan.block_offset_along_m = 150.0;
  plan.block_offset_across_m = 160.0;
  plan.cross_line = true;
  plan.cross_line_along_m = 200.0;
  const SurveyPath path(plan);

  // Walk the path in 0.05 m steps: no jump in position (a step moves 0.05 m, a turn's chord a
  // hair less) nor in heading (at most step / radius), and the swaths follow in order 0..8.
  const double step = 0.05, radius = 20.0;
  std::vector<double> first_s(10, -1.0), last_s(10, -1.0);
  Eigen::Vector2d previous = path.PositionAt(0.0);
  double previous_heading = path.HeadingAt(0.0);
  int previous_swath = 0;
  for (double s = step; s <= path.LengthM(); s += step) {
    const Eigen::Vector2d p = path.PositionAt(s);
    EXPECT_NEAR((p - previous).norm(), step, 1e-4) << s;
    EXPECT_LE(std::abs(WrapAngle(path.HeadingAt(s) - previous_heading)), step / radius + 1e-9) << s;
    const int swath = path.SwathAt(s);
    ASSERT_TRUE(swath == previous_swath || swath == previous_swath + 1) << s;
    if (first_s[swath] < 0) first_s[swath] = s;
    last_s[swath] = s;
    previous = p;
    previous_heading = path.HeadingAt(s);
    previous_swath = swath;
  }
  EXPECT_EQ(previous_swath, 8);  // 2 x 4 lines and the cross line

  // Block 0's last line (swath 3) ends at (-20, 120) heading south; block 1's first line starts
  // 150 m along and 160 m across, at (130, 160) heading north. The shortest transit: a left
  // semicircle to (-20, 160), then 150 m north. Swath 4 owns its second half.
  const double line_end3 = 4 * 340.0 + 3 * M_PI * radius;
  const double transit = M_PI * radius + 150.0;
  EXPECT_TRUE(path.PositionAt(line_end3).isApprox(Eigen::Vector2d(-20.0, 120.0), 1e-12));
  EXPECT_TRUE(path.PositionAt(line_end3 + M_PI * radius).isApprox(Eigen::Vector2d(-20.0, 160.0), 1e-9));
  EXPECT_TRUE(path.PositionAt(line_end3 + transit).isApprox(Eigen::Vector2d(130.0, 160.0), 1e-9));
  EXPECT_NEAR(path.HeadingAt(line_end3 + transit + 1.0), 0.0, 1e-9);
  EXPECT_NEAR(first_s[4], line_end3 + 0.5 * transit, step);
  // Block 1's last line (swath 7) ends at (130, 280): the cross line, 200 m along line 0, heads
  // west (to port: the last line ends on the starboard side), over -20..300 m across.
  EXPECT_NEAR(path.HeadingAt(path.LengthM() - 1.0), -0.5 * M_PI, 1e-9);
  EXPECT_TRUE(path.PositionAt(path.LengthM()).isApprox(Eigen::Vector2d(200.0, -20.0), 1e-9));
  EXPECT_TRUE(path.PositionAt(path.LengthM() - 320.0).isApprox(Eigen::Vector2d(200.0, 300.0), 1e-9));
  const double line_end7 = 8 * 340.0 + 6 * M_PI * radius + transit;
  EXPECT_TRUE(path.PositionAt(line_end7).isApprox(Eigen::Vector2d(130.0, 280.0), 1e-9));
  const double transit2 = path.LengthM() - 320.0 - line_end7;
  EXPECT_NEAR(first_s[8], line_end7 + 0.5 * transit2, step);
  const Extent bounds = path.Bounds();
  EXPECT_NEAR(bounds.north_max_m, 150.0 + 320.0 + radius, 0.5);  // block 1's turns
  // The transit onto the cross line: a left semicircle from (130, 280) about (130, 300), 50 m of
  // straight north, a quarter circle onto the cross line; it reaches 320 m across.
  EXPECT_NEAR(bounds.east_max_m, 320.0, 0.5);
  EXPECT_NEAR(transit2, 2.0 * M_PI * radius - 0.5 * M_PI * radius + 50.0, 1e-6);
}

// One block without a cross line is the lawnmower, bit for bit (the presets stay as they were).
TEST(SurveyPathTest, OneBlockIsThePlainLawnmower) {
  SurveyPlanOptions plan;
  plan.lines = 5;
  SurveyPlanOptions shifted = plan;
  shifted.block_offset_along_m = 123.0;  // ignored with one block
  shifted.block_offset_across_m = -45.0;
  const SurveyPath a(plan), b(shifted);
  ASSERT_EQ(a.LengthM(), b.LengthM());
  EXPECT_NEAR(a.LengthM(), 5 * 900.0 + 4 * M_PI * 25.0, 1e-9);
  for (double s = 0.0; s < a.LengthM(); s += 7.3) {
    EXPECT_EQ(a.PositionAt(s), b.PositionAt(s));
    EXPECT_EQ(a.SwathAt(s), b.SwathAt(s));
  }
}

// Straight-line DR error statistics over many seeds: the RMS final error is the configured
// percentage of the distance travelled.
TEST(DeadReckoningTest, DriftMatchesConfiguredPercentOfDistance) {
  SurveyPlanOptions plan;
  plan.lines = 1;
  plan.line_length_m = 1000.0;
  plan.run_in_m = 0.0;
  VehicleOptions vehicle;
  vehicle.altitude_mode = AltitudeMode::kConstantDepth;
  vehicle.current_east_mps = 0.0;
  vehicle.current_variation_mps = 0.0;
  const Seabed flat = FlatSeabed({-10, 10, -10, 10}, 1.0, 50.0);
  const SurveyPath path(plan);
  for (double percent : {0.1, 1.0}) {
    DeadReckoningOptions dr;
    dr.drift_percent = percent;
    double sum_sq = 0.0, distance = 0.0, min_percent = 1e9, max_percent = 0.0;
    constexpr int kSeeds = 300;
    for (int seed = 0; seed < kSeeds; ++seed) {
      const VehicleTracks tracks = SimulateVehicle(path, vehicle, dr, 2.0, flat.bathymetry, seed);
      const DriftStatistics stats = MeasureDrift(tracks.truth, tracks.dead_reckoning);
      sum_sq += stats.final_error_m * stats.final_error_m;
      min_percent = std::min(min_percent, stats.final_error_percent);
      max_percent = std::max(max_percent, stats.final_error_percent);
      distance += stats.distance_m;
    }
    const double rms_percent = 100.0 * std::sqrt(sum_sq / kSeeds) / (distance / kSeeds);
    // 300 seeds: the estimate's own spread is ~3 %; allow 10 %.
    EXPECT_NEAR(rms_percent, percent, 0.10 * percent) << "configured " << percent << " %";
    // The magnitude is fixed, only directions are random: every seed drifts between about
    // (sqrt(0.7) - sqrt(0.3)) k d and (sqrt(0.7) + sqrt(0.3)) k d on a straight line (less as the
    // world error turns). At 0.1 % the white DVL noise (~0.16 m after 1 km) blurs these bounds.
    if (percent >= 1.0) {
      EXPECT_GT(min_percent, 0.15 * percent);
      EXPECT_LT(max_percent, 1.45 * percent);
    }
  }
}

// On lawnmower lines every seed reaches "a few metres" at navigation grade, as in the paper.
TEST(DeadReckoningTest, PaperPresetDriftsAFewMetresForEverySeed) {
  const SimulatorOptions o = PresetOptions("paper");
  const SurveyPath path(o.plan);
  const Seabed flat = FlatSeabed({-300, 1200, -300, 600}, 2.0, 80.0);
  for (int seed = 1; seed <= 20; ++seed) {
    const VehicleTracks tracks =
        SimulateVehicle(path, o.vehicle, o.dead_reckoning, o.sonar.ping_rate_hz, flat.bathymetry, seed);
    const DriftStatistics stats = MeasureDrift(tracks.truth, tracks.dead_reckoning);
    EXPECT_GT(stats.final_error_percent, 0.5 * o.dead_reckoning.drift_percent) << "seed " << seed;
    EXPECT_LT(stats.final_error_percent, 1.3 * o.dead_reckoning.drift_percent) << "seed " << seed;
    EXPECT_GT(stats.rms_error_m, 1.0) << "seed " << seed;
  }
}

TEST(DeadReckoningTest, StartsAtTruthAndGrowsWithDistance) {
  const SimulatorOptions o = PresetOptions("small");
  const SurveyPath path(o.plan);
  const Seabed flat = FlatSeabed({-100, 200, -100, 200}, 1.0, 25.0);
  const VehicleTracks tracks =
      SimulateVehicle(path, o.vehicle, o.dead_reckoning, o.sonar.ping_rate_hz, flat.bathymetry, 5);
  const PingNav& t0 = tracks.truth.front().front();
  const PingNav& d0 = tracks.dead_reckoning.front().front();
  EXPECT_NEAR((t0.position_m - d0.position_m).head<2>().norm(), 0.0, 1e-12);
  // Altitude holding: the true altitude stays near the commanded one.
  for (const Trajectory& swath : tracks.truth)
    for (const PingNav& ping : swath) EXPECT_NEAR(ping.altitude_m, o.vehicle.altitude_m, 0.5);
}

// DR error at every ping of a straight line flown with `dr`, in the line's frame (along, across
// to starboard), m, with the true displacement from the first ping in the same frame.
struct LineError {
  double distance_m, offset_m;  // true displacement along and across (guidance error), m
  double along_m, across_m;     // DR - truth, m
  double yaw_error_rad;         // logged - true yaw, rad
};
std::vector<LineError> StraightLineErrors(const DeadReckoningOptions& dr) {
  SurveyPlanOptions plan;
  plan.lines = 1;
  plan.line_length_m = 1000.0;
  plan.line_heading_rad = 0.7;  // not along an axis, so north and east mix
  plan.run_in_m = 0.0;
  VehicleOptions vehicle;
  vehicle.altitude_mode = AltitudeMode::kConstantDepth;
  const Seabed flat = FlatSeabed({-10, 10, -10, 10}, 1.0, 50.0);
  const VehicleTracks tracks =
      SimulateVehicle(SurveyPath(plan), vehicle, dr, 2.0, flat.bathymetry, 3);
  const Eigen::Vector2d along(std::cos(plan.line_heading_rad), std::sin(plan.line_heading_rad));
  const Eigen::Vector2d across(-along.y(), along.x());
  const Trajectory& truth = tracks.truth.at(0);
  const Trajectory& logged = tracks.dead_reckoning.at(0);
  std::vector<LineError> errors;
  for (size_t p = 0; p < truth.size(); ++p) {
    const Eigen::Vector2d error = (logged[p].position_m - truth[p].position_m).head<2>();
    const Eigen::Vector2d moved = (truth[p].position_m - truth[0].position_m).head<2>();
    errors.push_back({moved.dot(along), moved.dot(across), error.dot(along), error.dot(across),
                      WrapAngle(logged[p].rpy_rad.z() - truth[p].rpy_rad.z())});
  }
  return errors;
}

// Only the configured calibration errors: no random drift, no noise.
DeadReckoningOptions OnlyConfiguredErrors() {
  DeadReckoningOptions dr;
  dr.drift_percent = 0.0;
  dr.heading_noise_rad = 0.0;
  dr.velocity_noise_mps = 0.0;
  return dr;
}

// A heading bias b (clockwise) rotates the DR displacement by b: the DR ends sin(b) x distance to
// starboard of a straight track and (1 - cos b) x distance behind; the logged yaw carries b.
TEST(DeadReckoningTest, HeadingBiasDriftsToStarboardBySinBiasTimesDistance) {
  DeadReckoningOptions dr = OnlyConfiguredErrors();
  dr.heading_bias_rad = 0.002;  // 0.11 deg: 2 m after 1 km
  const std::vector<LineError> errors = StraightLineErrors(dr);
  ASSERT_GT(errors.back().distance_m, 990.0);
  const double c = std::cos(dr.heading_bias_rad), s = std::sin(dr.heading_bias_rad);
  for (const LineError& e : errors) {
    // (R(b) - I) x displacement; the offset is the guidance error across the line (~0.3 m).
    EXPECT_NEAR(e.across_m, s * e.distance_m + (c - 1.0) * e.offset_m, 1e-6);
    EXPECT_NEAR(e.along_m, (c - 1.0) * e.distance_m - s * e.offset_m, 1e-6);
    EXPECT_NEAR(e.yaw_error_rad, dr.heading_bias_rad, 1e-12);
  }
  EXPECT_NEAR(errors.back().across_m, 2.0, 0.02);
}

// A speed scale error s puts the DR s x distance ahead along the track, nothing across.
TEST(DeadReckoningTest, SpeedScaleErrorRunsAheadByScaleTimesDistance) {
  DeadReckoningOptions dr = OnlyConfiguredErrors();
  dr.speed_scale_error = 0.005;  // 5 m after 1 km
  const std::vector<LineError> errors = StraightLineErrors(dr);
  for (const LineError& e : errors) {
    EXPECT_NEAR(e.along_m, dr.speed_scale_error * e.distance_m, 1e-6);
    EXPECT_NEAR(e.across_m, dr.speed_scale_error * e.offset_m, 1e-6);
    EXPECT_NEAR(e.yaw_error_rad, 0.0, 1e-12);
  }
  EXPECT_NEAR(errors.back().along_m, 5.0, 0.05);
  // Negative values are taken as given: the DR falls behind.
  dr.speed_scale_error = -0.005;
  EXPECT_NEAR(StraightLineErrors(dr).back().along_m, -5.0, 0.05);
}

// The configured errors add to the random-sign ones without changing the random streams: the
// difference between the DR with and without them is the calibration error alone.
TEST(DeadReckoningTest, ConfiguredErrorsAddToTheRandomParts) {
  DeadReckoningOptions dr;  // default random drift and noise
  const std::vector<LineError> base = StraightLineErrors(dr);
  dr.speed_scale_error = 0.005;
  const std::vector<LineError> scaled = StraightLineErrors(dr);
  ASSERT_EQ(base.size(), scaled.size());
  const LineError& a = base.back();
  const LineError& b = scaled.back();
  // (1 + s0 + s) vs (1 + s0): the extra along error is s x distance (x cos of the small bias).
  EXPECT_NEAR(b.along_m - a.along_m, 0.005 * a.distance_m, 0.01);
  EXPECT_NEAR(b.yaw_error_rad, a.yaw_error_rad, 1e-12);
}

TEST(VehicleTest, CurrentMakesCrabAngleAndSpeedChange) {
  SimulatorOptions o = PresetOptions("small");
  o.vehicle.current_east_mps = 0.3;  // across the north-south lines
  o.vehicle.current_north_mps = 0.2;  // along them
  o.vehicle.current_variation_mps = 0.0;
  o.vehicle.speed_variation = 0.0;
  o.vehicle.yaw_amplitude_rad = 0.0;
  o.vehicle.cross_track_error_m = 0.0;
  const Seabed flat = FlatSeabed({-100, 200, -100, 200}, 1.0, 25.0);
  const VehicleTracks tracks = SimulateVehicle(SurveyPath(o.plan), o.vehicle, o.dead_reckoning,
                                               o.sonar.ping_rate_hz, flat.bathymetry, 1);
  // Mid-line pings: northbound line 0 is faster than southbound line 1; both crab into the current.
  const PingNav& north = tracks.truth[0][tracks.truth[0].size() / 2];
  const PingNav& south = tracks.truth[1][tracks.truth[1].size() / 2];
  const double crab = std::asin(0.3 / o.vehicle.speed_mps);
  EXPECT_NEAR(north.rpy_rad.z(), -crab, 1e-3);
  EXPECT_NEAR(std::abs(south.rpy_rad.z()), M_PI - crab, 1e-3);
  const double forward = std::sqrt(o.vehicle.speed_mps * o.vehicle.speed_mps - 0.09);
  EXPECT_NEAR(north.speed_mps, forward + 0.2, 2e-3);
  EXPECT_NEAR(south.speed_mps, forward - 0.2, 2e-3);
}

}  // namespace
}  // namespace sss::sim
