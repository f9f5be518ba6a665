#include <cmath>
#include <string>

#include "sss/sim/options.h"

namespace sss::sim {
namespace {

// Small helpers that return "field: what is wrong" or "".
std::string Positive(const char* name, double v) {
  return std::isfinite(v) && v > 0.0 ? "" : std::string(name) + ": expected a number > 0";
}
std::string NonNegative(const char* name, double v) {
  return std::isfinite(v) && v >= 0.0 ? "" : std::string(name) + ": expected a number >= 0";
}
std::string Finite(const char* name, double v) {
  return std::isfinite(v) ? "" : std::string(name) + ": expected a finite number";
}
std::string Fraction(const char* name, double v) {
  return std::isfinite(v) && v >= 0.0 && v <= 1.0 ? ""
                                                  : std::string(name) + ": expected a number in [0, 1]";
}
std::string First(std::initializer_list<std::string> checks) {
  for (const std::string& c : checks)
    if (!c.empty()) return c;
  return "";
}
std::string Prefixed(const char* section, const std::string& error) {
  return error.empty() ? "" : std::string(section) + "." + error;
}

}  // namespace

std::string SeabedOptions::Check() const {
  return First({
      Positive("cell_size_m", cell_size_m), NonNegative("margin_m", margin_m),
      Finite("base_depth_m", base_depth_m), Finite("slope_north", slope_north),
      Finite("slope_east", slope_east), NonNegative("hill_amplitude_m", hill_amplitude_m),
      Positive("hill_wavelength_m", hill_wavelength_m),
      NonNegative("rough_amplitude_m", rough_amplitude_m),
      Positive("rough_wavelength_m", rough_wavelength_m), Fraction("rough_fraction", rough_fraction),
      NonNegative("ripple_amplitude_m", ripple_amplitude_m),
      Positive("ripple_wavelength_m", ripple_wavelength_m),
      Fraction("ripple_fraction", ripple_fraction), Positive("sediment_patch_m", sediment_patch_m),
      NonNegative("sediment_contrast", sediment_contrast),
      NonNegative("texture_contrast", texture_contrast), NonNegative("texture_relief_m", texture_relief_m),
      Positive("texture_scale_m", texture_scale_m),
      trawl_marks >= 0 ? "" : "trawl_marks: expected an integer >= 0",
      Positive("trawl_width_m", trawl_width_m), NonNegative("trawl_depth_m", trawl_depth_m),
      NonNegative("trawl_spacing_m", trawl_spacing_m), Fraction("trawl_darkening", trawl_darkening),
      Finite("trawl_direction_rad", trawl_direction_rad),
      NonNegative("trawl_direction_spread_rad", trawl_direction_spread_rad),
      NonNegative("boulders_per_hectare", boulders_per_hectare),
      Fraction("boulder_field_fraction", boulder_field_fraction),
      std::isfinite(boulder_field_factor) && boulder_field_factor >= 1.0
          ? "" : "boulder_field_factor: expected a number >= 1",
      Positive("boulder_field_size_m", boulder_field_size_m),
      Positive("boulder_radius_min_m", boulder_radius_min_m),
      boulder_radius_max_m >= boulder_radius_min_m ? ""
                                                   : "boulder_radius_max_m: expected >= boulder_radius_min_m",
      Positive("boulder_reflectivity", boulder_reflectivity),
      NonNegative("debris_per_hectare", debris_per_hectare),
      Positive("debris_height_max_m", debris_height_max_m),
  });
}

std::string SurveyPlanOptions::Check() const {
  return First({lines >= 1 && lines <= 200 ? "" : "lines: expected an integer in [1, 200]",
                Positive("line_length_m", line_length_m), Positive("line_spacing_m", line_spacing_m),
                Finite("line_heading_rad", line_heading_rad), NonNegative("run_in_m", run_in_m),
                blocks >= 1 && blocks <= 20 ? "" : "blocks: expected an integer in [1, 20]",
                blocks * lines <= 400 ? "" : "blocks x lines: expected at most 400 lines in all",
                Finite("block_offset_along_m", block_offset_along_m),
                Finite("block_offset_across_m", block_offset_across_m),
                Finite("cross_line_along_m", cross_line_along_m)});
}

std::string VehicleOptions::Check() const {
  return First({
      Positive("speed_mps", speed_mps), Fraction("speed_variation", speed_variation),
      Positive("speed_correlation_s", speed_correlation_s),
      Finite("current_north_mps", current_north_mps), Finite("current_east_mps", current_east_mps),
      NonNegative("current_variation_mps", current_variation_mps),
      Positive("current_correlation_s", current_correlation_s),
      std::hypot(current_north_mps, current_east_mps) + 3.0 * current_variation_mps < 0.8 * speed_mps
          ? ""
          : "current_north_mps/current_east_mps: the current must stay well below speed_mps",
      NonNegative("cross_track_error_m", cross_track_error_m),
      Positive("cross_track_correlation_s", cross_track_correlation_s),
      Positive("altitude_m", altitude_m), Finite("depth_m", depth_m),
      Positive("depth_response_s", depth_response_s),
      NonNegative("roll_amplitude_rad", roll_amplitude_rad),
      NonNegative("pitch_amplitude_rad", pitch_amplitude_rad),
      NonNegative("yaw_amplitude_rad", yaw_amplitude_rad),
      Positive("attitude_period_s", attitude_period_s),
  });
}

std::string DeadReckoningOptions::Check() const {
  return First({
      NonNegative("drift_percent", drift_percent), Fraction("world_error_share", world_error_share),
      Positive("world_error_correlation_s", world_error_correlation_s),
      NonNegative("heading_random_walk_rad_per_sqrt_s", heading_random_walk_rad_per_sqrt_s),
      std::isfinite(heading_bias_rad) && std::abs(heading_bias_rad) <= 0.1
          ? "" : "heading_bias_rad: expected a number in [-0.1, 0.1] (rad)",
      std::isfinite(speed_scale_error) && std::abs(speed_scale_error) <= 0.1
          ? "" : "speed_scale_error: expected a fraction in [-0.1, 0.1]",
      NonNegative("heading_noise_rad", heading_noise_rad),
      NonNegative("roll_pitch_noise_rad", roll_pitch_noise_rad),
      NonNegative("velocity_noise_mps", velocity_noise_mps), NonNegative("depth_noise_m", depth_noise_m),
      NonNegative("altitude_noise_m", altitude_noise_m),
  });
}

std::string FixOptions::Check() const {
  // Sigmas must be > 0: fixes.csv carries them and a zero sigma is not a measurement.
  return First({
      Positive("gnss_sigma_m", gnss_sigma_m), NonNegative("usbl_interval_s", usbl_interval_s),
      Positive("usbl_sigma_m", usbl_sigma_m),
      Fraction("usbl_outlier_fraction", usbl_outlier_fraction),
      NonNegative("usbl_outlier_min_m", usbl_outlier_min_m),
      std::isfinite(usbl_outlier_max_m) && usbl_outlier_max_m >= usbl_outlier_min_m
          ? "" : "usbl_outlier_max_m: expected a number >= usbl_outlier_min_m",
  });
}

std::string ImagingOptions::Check() const {
  return First({
      along_track_rays >= 1 && along_track_rays <= 15 ? "" : "along_track_rays: expected an integer in [1, 15]",
      ground_samples_per_bin >= 1.0 && std::isfinite(ground_samples_per_bin)
          ? "" : "ground_samples_per_bin: expected a number >= 1",
      Positive("max_ground_step_m", max_ground_step_m), Fraction("sidelobe_level", sidelobe_level),
      NonNegative("spreading_exponent", spreading_exponent),
      NonNegative("absorption_db_per_m", absorption_db_per_m),
      NonNegative("tvg_spreading_exponent", tvg_spreading_exponent),
      Fraction("tvg_absorption_share", tvg_absorption_share),
      Fraction("tvg_floor", tvg_floor), Positive("reference_range_m", reference_range_m),
      transmit_pulse_bins >= 0 ? "" : "transmit_pulse_bins: expected an integer >= 0",
      NonNegative("transmit_pulse_level", transmit_pulse_level),
      speckle_looks >= 1 && speckle_looks <= 64 ? "" : "speckle_looks: expected an integer in [1, 64]",
      NonNegative("noise_level", noise_level), Fraction("glitch_probability", glitch_probability),
      Positive("glitch_gain", glitch_gain),
  });
}

std::string OracleOptions::Check() const {
  return First({NonNegative("points_per_hectare", points_per_hectare),
                NonNegative("min_ground_range_m", min_ground_range_m)});
}

std::string SimulatorOptions::Check() const {
  if (name.empty()) return "name: expected a non-empty name";
  if (!std::isfinite(origin_latitude_deg) || std::abs(origin_latitude_deg) > 90.0)
    return "origin_latitude_deg: expected a latitude in [-90, 90]";
  if (!std::isfinite(origin_longitude_deg) || std::abs(origin_longitude_deg) > 180.0)
    return "origin_longitude_deg: expected a longitude in [-180, 180]";
  if (threads < 0) return "threads: expected an integer >= 0";
  return First({Prefixed("sonar", sonar.Check()), Prefixed("seabed", seabed.Check()),
                Prefixed("plan", plan.Check()), Prefixed("vehicle", vehicle.Check()),
                Prefixed("dead_reckoning", dead_reckoning.Check()),
                Prefixed("fixes", fixes.Check()),
                Prefixed("imaging", imaging.Check()), Prefixed("oracle", oracle.Check())});
}

}  // namespace sss::sim
