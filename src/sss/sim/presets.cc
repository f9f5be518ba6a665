// The built-in survey presets. Each starts from the option defaults and states what differs.
#include <numbers>
#include <stdexcept>

#include "sss/sim/simulator.h"

namespace sss::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The paper's dataset (Zhang et al. 2023, Table 1): 5 lawnmower lines over ~200 x 800 m,
// EdgeTech 2205 at 410 kHz, ~160 m range, ~18 m altitude, 2 m/s at 4 pings/s, locally flat
// seabed with trawl marks, navigation-grade DR (Hugin INS/DVL, ~0.08 % of distance).
SimulatorOptions Paper() {
  SimulatorOptions o;
  o.name = "paper";
  o.sonar.model = "simulated EdgeTech 2205 (410 kHz)";
  o.sonar.frequency_hz = 410e3;
  o.sonar.horizontal_beam_width_rad = 0.3 * kDeg;
  o.sonar.vertical_beam_width_rad = 50.0 * kDeg;
  o.sonar.depression_angle_rad = 20.0 * kDeg;
  o.sonar.max_range_m = 160.0;
  o.sonar.bins_per_side = 1301;
  o.sonar.ping_rate_hz = 4.0;
  o.sonar.port_lever_arm_m = {1.5, -0.25, 0.3};
  o.sonar.starboard_lever_arm_m = {1.5, 0.25, 0.3};
  o.plan.lines = 5;
  o.plan.line_length_m = 800.0;
  o.plan.line_spacing_m = 50.0;
  o.plan.run_in_m = 50.0;
  o.vehicle.speed_mps = 2.0;
  o.vehicle.altitude_m = 18.0;
  o.seabed.base_depth_m = 80.0;
  o.seabed.rough_fraction = 0.1;
  o.seabed.rough_amplitude_m = 0.08;
  o.seabed.trawl_marks = 16;
  o.dead_reckoning.drift_percent = 0.1;
  o.imaging.absorption_db_per_m = 0.1;
  o.imaging.reference_range_m = 50.0;
  return o;
}

// A small, fast survey for tests: 3 short lines, 256 bins per side.
SimulatorOptions Small() {
  SimulatorOptions o = Paper();
  o.name = "small";
  o.sonar.model = "simulated 900 kHz";
  o.sonar.frequency_hz = 900e3;
  o.sonar.max_range_m = 40.0;
  o.sonar.bins_per_side = 256;
  o.sonar.ping_rate_hz = 5.0;
  o.sonar.horizontal_beam_width_rad = 0.4 * kDeg;
  o.sonar.port_lever_arm_m = {0.4, -0.08, 0.1};
  o.sonar.starboard_lever_arm_m = {0.4, 0.08, 0.1};
  o.plan.lines = 3;
  o.plan.line_length_m = 70.0;
  o.plan.line_spacing_m = 25.0;
  o.plan.run_in_m = 10.0;
  o.vehicle.speed_mps = 1.5;
  o.vehicle.altitude_m = 6.0;
  o.vehicle.depth_response_s = 10.0;
  o.seabed.cell_size_m = 0.2;
  o.seabed.margin_m = 10.0;
  o.seabed.base_depth_m = 25.0;
  o.seabed.hill_amplitude_m = 0.4;
  o.seabed.hill_wavelength_m = 80.0;
  o.seabed.sediment_patch_m = 40.0;
  o.seabed.trawl_marks = 4;
  o.seabed.boulders_per_hectare = 12.0;
  o.seabed.debris_per_hectare = 1.0;
  o.dead_reckoning.drift_percent = 0.5;
  o.imaging.absorption_db_per_m = 0.25;
  o.imaging.reference_range_m = 15.0;
  o.oracle.points_per_hectare = 1500.0;
  return o;
}

// A small AUV with low-grade DR (~1 % of distance), lower altitude and range, rougher seabed,
// noticeable current (crab angle and speed-over-ground changes between lines).
SimulatorOptions MicroAuv() {
  SimulatorOptions o = Paper();
  o.name = "micro-auv";
  o.sonar.model = "simulated 600 kHz micro-AUV sonar";
  o.sonar.frequency_hz = 600e3;
  o.sonar.max_range_m = 60.0;
  o.sonar.bins_per_side = 600;
  o.sonar.ping_rate_hz = 6.0;
  o.sonar.horizontal_beam_width_rad = 0.5 * kDeg;
  o.sonar.port_lever_arm_m = {0.3, -0.06, 0.08};
  o.sonar.starboard_lever_arm_m = {0.3, 0.06, 0.08};
  o.plan.lines = 5;
  o.plan.line_length_m = 300.0;
  o.plan.line_spacing_m = 25.0;
  o.plan.run_in_m = 20.0;
  o.vehicle.speed_mps = 1.5;
  o.vehicle.speed_variation = 0.03;
  o.vehicle.current_east_mps = 0.06;
  o.vehicle.current_north_mps = 0.04;
  o.vehicle.current_variation_mps = 0.04;
  o.vehicle.cross_track_error_m = 0.5;
  o.vehicle.altitude_m = 8.0;
  o.vehicle.depth_response_s = 8.0;
  o.vehicle.roll_amplitude_rad = 0.03;
  o.vehicle.pitch_amplitude_rad = 0.02;
  o.vehicle.yaw_amplitude_rad = 0.015;
  o.seabed.cell_size_m = 0.2;
  o.seabed.base_depth_m = 30.0;
  o.seabed.hill_amplitude_m = 2.0;
  o.seabed.hill_wavelength_m = 120.0;
  o.seabed.rough_fraction = 0.45;
  o.seabed.rough_amplitude_m = 0.3;
  o.seabed.ripple_fraction = 0.4;
  o.seabed.ripple_amplitude_m = 0.06;
  o.seabed.sediment_patch_m = 60.0;
  o.seabed.trawl_marks = 6;
  o.seabed.boulders_per_hectare = 8.0;
  o.seabed.debris_per_hectare = 0.5;
  o.dead_reckoning.drift_percent = 1.0;
  o.dead_reckoning.heading_random_walk_rad_per_sqrt_s = 0.0002;
  o.imaging.absorption_db_per_m = 0.18;
  o.imaging.reference_range_m = 20.0;
  o.oracle.points_per_hectare = 100.0;
  return o;
}

// The conditions of independent test surveys on which our SLAM failed: INS/DVL dead reckoning
// with a constant heading bias and DVL speed-scale error (body-frame errors that flip sign between
// opposite lines, so neighbouring lines are displaced against each other), dense boulder fields
// on a hilly, sloping seabed with trawl marks, and a plan whose overlaps are all seen from
// opposite sides at different ranges. What differs from `paper`, and why:
// - 5 lines of 550 m, 57 m apart, 95 m range, 14 m altitude: lines two apart (same direction)
//   share the seabed midway at ~57 m ground range, looked at from opposite sides; adjacent lines
//   share it at ~28 m, also from opposite sides; lines three apart meet in a strip at 77-93 m.
// - 900 bins per side (0.106 m) at 5 pings/s: boulder shadows of a few metres are resolved, and
//   the survey stays smaller than `paper` in pings x bins.
// - DR: heading bias 0.1 deg and speed scale +0.5 % (given signs, the same for every seed), a
//   slow heading random walk, DVL noise, and 0.15 % of random-sign/world-frame drift as before.
// - Seabed: 0.2 m cells (the smallest boulders are 0.5 m across), 12 boulders/ha everywhere and
//   4.5 x that in fields over ~30 % of the area (mean ~22/ha on seed 1), radius 0.25-1.5 m;
//   hills of 1.75 m, a regional slope of ~1.3 %, 14 trawl marks, more debris.
SimulatorOptions Rocky() {
  SimulatorOptions o = Paper();
  o.name = "rocky";
  o.sonar.model = "simulated 410 kHz, 95 m range";
  o.sonar.max_range_m = 95.0;
  o.sonar.bins_per_side = 900;
  o.sonar.ping_rate_hz = 5.0;
  o.plan.lines = 5;
  o.plan.line_length_m = 550.0;
  o.plan.line_spacing_m = 57.0;
  o.plan.run_in_m = 40.0;
  o.vehicle.altitude_m = 14.0;
  o.seabed.cell_size_m = 0.2;
  o.seabed.base_depth_m = 55.0;
  o.seabed.slope_north = 0.006;
  o.seabed.slope_east = 0.012;
  o.seabed.hill_amplitude_m = 1.75;
  o.seabed.hill_wavelength_m = 180.0;
  o.seabed.rough_fraction = 0.2;
  o.seabed.rough_amplitude_m = 0.12;
  o.seabed.trawl_marks = 14;
  o.seabed.boulders_per_hectare = 12.0;
  o.seabed.boulder_field_fraction = 0.3;
  o.seabed.boulder_field_factor = 4.5;
  o.seabed.boulder_field_size_m = 70.0;
  o.seabed.boulder_radius_min_m = 0.25;
  o.seabed.boulder_radius_max_m = 1.5;
  o.seabed.debris_per_hectare = 0.4;
  o.dead_reckoning.drift_percent = 0.15;
  o.dead_reckoning.heading_bias_rad = 0.1 * kDeg;
  o.dead_reckoning.speed_scale_error = 0.005;
  o.dead_reckoning.heading_random_walk_rad_per_sqrt_s = 2e-5;
  o.dead_reckoning.velocity_noise_mps = 0.01;
  o.imaging.reference_range_m = 35.0;
  o.oracle.points_per_hectare = 60.0;
  return o;
}

// `rocky` with a fine seabed relief (3 cm std at the texture's 0.6 m correlation length) under
// its reflectivity texture: pebbles, shell and small ripples that a sonar shades by their slope
// towards it, so that the texture looks different from each side, the more so at grazing angles.
// Seen from opposite sides at 38-76 m mean ground range, correct matches are displaced towards
// each sonar by ~0.27 m (0.53 m apart, seed 1), as on the independent test surveys of issue 11;
// at 19-38 m they sit 0.03 m apart. Same plan, sonar and DR as `rocky` (same seeds: the same DR errors).
SimulatorOptions Relief() {
  SimulatorOptions o = Rocky();
  o.name = "relief";
  o.seabed.texture_relief_m = 0.03;
  return o;
}

// The fixes benchmark: a survey with a DR heading bias of >= 0.3 deg, tracked from the ship by
// USBL. A constant heading bias (the logged yaw carries it too) rotates the whole DR survey about
// its start, which relative constraints such as loop closures cannot see; absolute fixes can.
// `rocky` (its seabed, plan, sonar and random DR drift) with:
// - DR heading bias 0.35 deg: alone, up to ~4 m of DR error (6 mm per metre from the start,
//   tests/sim/presets_test.cc); the random-sign/world-frame drift lowered from rocky's 0.15 % (as
//   much again, ~4.5 m at the end) to 0.05 %, so that the bias dominates; a DVL speed scale
//   error of +0.3 %;
// - a GNSS fix at the surface before and after the survey (1.5 m per axis), the INS initialised
//   from the first one (so the DR starts off by that fix's error);
// - a USBL fix every 10 s (2 m per axis, 3 % multipath outliers of 10-40 m).
SimulatorOptions Tracked() {
  SimulatorOptions o = Rocky();
  o.name = "tracked";
  o.dead_reckoning.heading_bias_rad = 0.35 * kDeg;
  o.dead_reckoning.speed_scale_error = 0.003;
  o.dead_reckoning.drift_percent = 0.05;
  o.fixes.surface_gnss = true;
  o.fixes.ins_initialised_from_gnss = true;
  o.fixes.usbl_interval_s = 10.0;
  return o;
}

// A campaign for the speed and scale benchmark (issue 13): `paper`'s sonar, vehicle, seabed and
// DR over ~10x its pings. Two blocks of 10 lines of 2 km, 100 m apart (adjacent lines share
// ~220 m of their 320 m swaths, lines two apart ~120 m), the second block 1 km further along
// and 1 km to starboard, so its first line is 100 m from the first block's last and the two
// blocks overlap over half their length; then a cross line over all 20 lines where both blocks
// are, which ties them together. Turns and transits have a 50 m radius.
SimulatorOptions Campaign() {
  SimulatorOptions o = Paper();
  o.name = "campaign";
  o.plan.lines = 10;
  o.plan.line_length_m = 2000.0;
  o.plan.line_spacing_m = 100.0;
  o.plan.run_in_m = 50.0;
  o.plan.blocks = 2;
  o.plan.block_offset_along_m = 1000.0;
  o.plan.block_offset_across_m = 1000.0;
  o.plan.cross_line = true;
  o.plan.cross_line_along_m = 1500.0;
  return o;
}

}  // namespace

std::vector<std::string> PresetNames() {
  return {"small", "paper", "micro-auv", "rocky", "relief", "tracked", "campaign"};
}

SimulatorOptions PresetOptions(const std::string& name) {
  if (name == "paper") return Paper();
  if (name == "small") return Small();
  if (name == "micro-auv") return MicroAuv();
  if (name == "rocky") return Rocky();
  if (name == "relief") return Relief();
  if (name == "tracked") return Tracked();
  if (name == "campaign") return Campaign();
  throw std::invalid_argument("unknown preset '" + name +
                              "' (expected small, paper, micro-auv, rocky, relief, tracked or campaign)");
}

}  // namespace sss::sim
