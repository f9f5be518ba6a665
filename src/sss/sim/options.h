#pragma once
// Every parameter of the survey simulator, with its default and unit. Presets (presets.h) start
// from these defaults and change what differs; a config file can override any field.

#include <cstdint>
#include <string>

#include "sss/core/sonar.h"

namespace sss::sim {

struct SeabedOptions {
  double cell_size_m = 0.25;       // bathymetry and reflectivity grid cell, m
  double margin_m = 20.0;          // extra seabed beyond the farthest swath edge, m
  double base_depth_m = 60.0;      // seabed depth at the world origin, m
  double slope_north = 0.004;      // regional slope d depth / d north, m/m
  double slope_east = -0.002;      // regional slope d depth / d east, m/m
  double hill_amplitude_m = 1.0;   // amplitude of the low hills, m
  double hill_wavelength_m = 250.0;  // size of the low hills, m
  double rough_amplitude_m = 0.15;   // amplitude of the rough patches, m
  double rough_wavelength_m = 4.0;   // size of the roughness bumps, m
  double rough_fraction = 0.25;      // share of the area that is rough, 0..1
  double ripple_amplitude_m = 0.04;  // half height of the sand ripples, m
  double ripple_wavelength_m = 1.2;  // ripple crest spacing, m
  double ripple_fraction = 0.3;      // share of the area with ripples, 0..1
  double sediment_patch_m = 120.0;   // size of the sediment patches, m
  double sediment_contrast = 0.6;    // reflectivity ratio spread between sediments, 0..1
  double texture_contrast = 0.35;    // std of the fine log-reflectivity texture
  double texture_scale_m = 0.6;      // correlation length of the fine texture, m
  double texture_relief_m = 0.0;     // std of a fine relief with the texture's correlation length, m (0 = none)
  int trawl_marks = 14;              // number of trawl marks (pairs of grooves)
  double trawl_width_m = 1.2;        // groove width (Gaussian 1/e half width x 2), m
  double trawl_depth_m = 0.15;       // groove depth, m
  double trawl_spacing_m = 3.0;      // distance between the two grooves of a mark, m
  double trawl_darkening = 0.45;     // reflectivity factor in the groove centre, 0..1
  double trawl_direction_rad = 0.6;  // mean direction of the marks from north, rad
  double trawl_direction_spread_rad = 0.5;  // spread of directions around the mean, rad
  double boulders_per_hectare = 3.0;  // boulder density outside boulder fields, 1/ha
  // Boulder fields: patches (of size ~boulder_field_size_m) covering boulder_field_fraction of
  // the area, where the boulder density is boulders_per_hectare x boulder_field_factor.
  double boulder_field_fraction = 0.0;  // share of the area in boulder fields, 0..1 (0 = none)
  double boulder_field_factor = 4.0;    // density multiplier inside the fields, >= 1
  double boulder_field_size_m = 60.0;   // size of the field patches, m
  double boulder_radius_min_m = 0.4;  // boulder radius range, m
  double boulder_radius_max_m = 1.4;
  double boulder_reflectivity = 2.5;  // reflectivity factor of boulder surfaces
  double debris_per_hectare = 0.15;   // rectangular debris (boxes) density, 1/ha
  double debris_height_max_m = 1.5;   // tallest debris, m

  std::string Check() const;
};

enum class AltitudeMode { kHoldAltitude, kConstantDepth };

struct SurveyPlanOptions {
  int lines = 5;                 // number of parallel survey lines
  double line_length_m = 800.0;  // straight part of each line, m
  double line_spacing_m = 50.0;  // distance between neighbouring lines, m
  double line_heading_rad = 0.0;  // heading of line 0 (lines alternate direction), rad
  double run_in_m = 50.0;         // straight run-in before and run-out after each line, m
  // Turns are semicircles of radius line_spacing / 2 between the run-out and the next run-in.
  // Each turn is split at its midpoint between the two lines it joins.

  // Campaigns: `blocks` lawnmower blocks of `lines` lines each, flown one after the other, and
  // optionally a cross line over all of them at the end. Block b is block 0 shifted by
  // b x (block_offset_along_m along line 0's heading, block_offset_across_m to its starboard);
  // its first line runs along line_heading_rad like line 0. Lines are numbered (and become
  // swaths) in the order flown. Between blocks, and onto the cross line, the vehicle takes the
  // shortest turn-straight-turn path (turn radius line_spacing / 2), split at its middle between
  // the lines it joins. The defaults (1 block, no cross line) are the plain lawnmower.
  int blocks = 1;                      // number of blocks, 1..20
  double block_offset_along_m = 0.0;   // block-to-block shift along line 0's heading, m
  double block_offset_across_m = 0.0;  // block-to-block shift to starboard of line 0, m
  // A cross line perpendicular to the blocks' lines, cross_line_along_m along line 0's heading
  // from where line 0's straight part starts, spanning every block's lines plus run_in_m on
  // both sides; flown last, starting from the side nearer to where the last line ends.
  bool cross_line = false;
  double cross_line_along_m = 0.0;  // m

  std::string Check() const;
};

struct VehicleOptions {
  double speed_mps = 2.0;              // commanded speed through water, m/s
  double speed_variation = 0.01;       // relative std of the speed through water, 1
  double speed_correlation_s = 60.0;   // correlation time of speed changes, s
  double current_north_mps = 0.0;      // mean water current, m/s
  double current_east_mps = 0.03;
  double current_variation_mps = 0.02;  // std of the slowly varying current, m/s
  double current_correlation_s = 600.0;  // correlation time of the current, s
  double cross_track_error_m = 0.3;    // std of the guidance error across the line, m
  double cross_track_correlation_s = 40.0;
  AltitudeMode altitude_mode = AltitudeMode::kHoldAltitude;
  double altitude_m = 18.0;            // commanded altitude (kHoldAltitude), m
  double depth_m = 40.0;               // commanded depth (kConstantDepth), m
  double depth_response_s = 20.0;      // time constant of the depth controller, s
  double roll_amplitude_rad = 0.01;    // roll oscillation amplitude, rad
  double pitch_amplitude_rad = 0.008;  // pitch oscillation amplitude, rad
  double yaw_amplitude_rad = 0.006;    // yaw oscillation amplitude, rad
  double attitude_period_s = 9.0;      // period of the attitude oscillations, s

  std::string Check() const;
};

struct DeadReckoningOptions {
  // Horizontal DR error as a share of the distance travelled, in percent. Its magnitude is fixed
  // by this value; only directions and signs are random, so every seed drifts by about this much.
  // The error variance is split between a world-frame velocity error of fixed magnitude whose
  // direction turns slowly (share `world_error_share`) and, equally, a constant heading bias and
  // a constant speed-scale error (random signs). On a straight line the RMS over seeds of the
  // error after distance d is drift_percent / 100 * d; on lawnmower lines the body-frame parts
  // cancel between opposite lines and the world-frame part remains.
  double drift_percent = 0.1;             // %
  double world_error_share = 0.7;         // 0..1
  double world_error_correlation_s = 3600.0;  // time for the error direction to turn ~1 rad, s
  double heading_random_walk_rad_per_sqrt_s = 0.0;  // extra heading random walk, rad/sqrt(s)
  // INS/DVL calibration errors of known sign, added on top of the random-sign parts above (a
  // config can state the errors of a real system). Both default to 0 (no change).
  // Constant INS heading error, rad: the DVL velocity is rotated with the biased heading and the
  // logged yaw carries it; positive = clockwise seen from above (north towards east), so the DR
  // drifts to starboard of the true track by sin(bias) x distance.
  double heading_bias_rad = 0.0;
  // Constant DVL speed scale error, fraction (0.005 = DR speed 0.5 % too high), body frame: the
  // DR runs ahead of the truth by speed_scale_error x distance.
  double speed_scale_error = 0.0;
  double heading_noise_rad = 0.0005;      // white noise on logged heading, rad
  double roll_pitch_noise_rad = 0.0003;   // white noise on logged roll and pitch, rad
  double velocity_noise_mps = 0.01;       // white noise on the DVL velocity, m/s per axis
  double depth_noise_m = 0.02;            // white noise on the pressure depth, m
  double altitude_noise_m = 0.05;         // white noise on the logged altitude, m

  std::string Check() const;
};

// Absolute position fixes of the vehicle (fixes.csv, docs/formats.md), as a mission would log
// them: GNSS at the surface before the dive and after it, and USBL tracking from the ship. The
// errors are horizontal, independent between fixes and between the two axes.
struct FixOptions {
  // One GNSS fix at the first ping's time and one at the last's (the vehicle at the surface before
  // and after the survey), source "gnss". Default off.
  bool surface_gnss = false;
  double gnss_sigma_m = 1.5;  // 1-sigma GNSS error per horizontal axis (north, east), m
  // One USBL fix every this many seconds from the first ping's time + interval up to the last
  // ping's time, source "usbl", at the true position interpolated between the pings around it.
  double usbl_interval_s = 0.0;  // s; 0 = no USBL
  double usbl_sigma_m = 2.0;     // 1-sigma USBL error per horizontal axis, m (written as sigma_m)
  // Each USBL fix is independently an outlier (multipath) with this probability; an outlier's
  // error is a random direction with a magnitude uniform in [usbl_outlier_min_m,
  // usbl_outlier_max_m] instead of the Gaussian error. Its sigma_m is still usbl_sigma_m.
  double usbl_outlier_fraction = 0.03;  // 0..1
  double usbl_outlier_min_m = 10.0;     // m
  double usbl_outlier_max_m = 40.0;     // m
  // With surface_gnss: the INS is initialised from the first GNSS fix, so the whole logged
  // horizontal DR is shifted by that fix's error (it starts where the GNSS said, not at the true
  // first pose). Without surface_gnss it has no effect. Default on.
  bool ins_initialised_from_gnss = true;

  // True when any fix is simulated.
  bool Enabled() const { return surface_gnss || usbl_interval_s > 0.0; }
  std::string Check() const;
};

enum class SpeckleModel {
  kNone,   // no speckle (geometry tests)
  kGamma,  // intensity ~ Gamma(looks, 1/looks); looks = 1 is Rayleigh amplitude speckle
};

struct ImagingOptions {
  int along_track_rays = 3;            // rays across the along-track beam width per ping
  double ground_samples_per_bin = 2.2;  // seabed samples per slant-range bin (at least)
  double max_ground_step_m = 0.25;     // largest seabed sampling step, m
  double sidelobe_level = 0.03;        // floor of the vertical beam pattern, 1
  double spreading_exponent = 3.0;     // physical two-way loss r^-n (area-normalised), 1
  double absorption_db_per_m = 0.1;    // one-way absorption, dB/m
  double tvg_spreading_exponent = 2.7;  // time-varied gain r^n applied by the sonar, 1
  double tvg_absorption_share = 0.85;  // share of the absorption the TVG compensates, 0..1
  double tvg_floor = 0.5;              // smallest TVG relative to max range (noise floor), 0..1
  double reference_range_m = 40.0;     // range where gain is normalised to 1, m
  SpeckleModel speckle = SpeckleModel::kGamma;
  int speckle_looks = 2;               // independent looks averaged per bin, 1
  double noise_level = 0.03;           // additive noise at max range / unit flat-seabed signal
  int transmit_pulse_bins = 2;         // bins at range 0 that carry the transmit pulse
  double transmit_pulse_level = 5.0;   // its intensity (1 = unit seabed at the reference range)
  double glitch_probability = 0.0008;  // chance that a ping is a saturated glitch line, 1
  double glitch_gain = 12.0;           // intensity factor of a glitch ping, 1

  std::string Check() const;
};

struct OracleOptions {
  double points_per_hectare = 40.0;    // candidate seabed points per hectare, 1/ha
  double min_ground_range_m = 3.0;     // ignore points this close to nadir, m

  std::string Check() const;
};

struct SimulatorOptions {
  std::string name = "paper";
  uint64_t seed = 1;
  double origin_latitude_deg = 58.25;   // geodetic origin of the world frame (WGS84), deg
  double origin_longitude_deg = 11.45;
  SonarDescription sonar;
  SeabedOptions seabed;
  SurveyPlanOptions plan;
  VehicleOptions vehicle;
  DeadReckoningOptions dead_reckoning;
  FixOptions fixes;
  ImagingOptions imaging;
  OracleOptions oracle;
  int threads = 0;  // worker threads for image formation; 0 = all cores

  // Empty when valid, else "section.field: what is wrong".
  std::string Check() const;
};

}  // namespace sss::sim
