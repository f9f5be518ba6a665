#include "sss/sim/sim_config.h"

#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "sss/core/error.h"

namespace sss::sim {
namespace {

using FieldRef = std::variant<double*, int*, uint64_t*, bool*, std::string*, Eigen::Vector3d*,
                              AltitudeMode*, SpeckleModel*>;

struct Field {
  std::string section;  // "" for top-level keys
  std::string key;
  FieldRef ref;
  std::string doc;  // unit and meaning
};

// The one table of config keys. Units and meanings match the comments in sss/sim/options.h.
std::vector<Field> Fields(SimulatorOptions& o) {
  auto& s = o.sonar;
  auto& b = o.seabed;
  auto& p = o.plan;
  auto& v = o.vehicle;
  auto& d = o.dead_reckoning;
  auto& f = o.fixes;
  auto& i = o.imaging;
  auto& q = o.oracle;
  return {
      {"", "name", &o.name, "survey name"},
      {"", "seed", &o.seed, "random seed; same config + seed = identical files"},
      {"", "origin_latitude_deg", &o.origin_latitude_deg, "deg, WGS84 latitude of the world origin"},
      {"", "origin_longitude_deg", &o.origin_longitude_deg, "deg, WGS84 longitude of the world origin"},
      {"sonar", "model", &s.model, "free text"},
      {"sonar", "frequency_hz", &s.frequency_hz, "Hz, centre frequency"},
      {"sonar", "horizontal_beam_width_rad", &s.horizontal_beam_width_rad, "rad, along-track -3 dB width"},
      {"sonar", "vertical_beam_width_rad", &s.vertical_beam_width_rad, "rad, across-track -3 dB width"},
      {"sonar", "depression_angle_rad", &s.depression_angle_rad, "rad, beam axis below horizontal"},
      {"sonar", "max_range_m", &s.max_range_m, "m, slant range of the last bin"},
      {"sonar", "bins_per_side", &s.bins_per_side, "raw bins per side"},
      {"sonar", "sound_speed_mps", &s.sound_speed_mps, "m/s"},
      {"sonar", "ping_rate_hz", &s.ping_rate_hz, "pings per second"},
      {"sonar", "port_lever_arm_m", &s.port_lever_arm_m, "m, [x fwd, y stbd, z down] in the body frame"},
      {"sonar", "starboard_lever_arm_m", &s.starboard_lever_arm_m, "m, [x, y, z] in the body frame"},
      {"seabed", "cell_size_m", &b.cell_size_m, "m, bathymetry/reflectivity grid cell"},
      {"seabed", "margin_m", &b.margin_m, "m, seabed beyond the farthest swath edge"},
      {"seabed", "base_depth_m", &b.base_depth_m, "m, seabed depth at the origin"},
      {"seabed", "slope_north", &b.slope_north, "m/m, regional slope d depth / d north"},
      {"seabed", "slope_east", &b.slope_east, "m/m, regional slope d depth / d east"},
      {"seabed", "hill_amplitude_m", &b.hill_amplitude_m, "m, low hills"},
      {"seabed", "hill_wavelength_m", &b.hill_wavelength_m, "m, size of the hills"},
      {"seabed", "rough_amplitude_m", &b.rough_amplitude_m, "m, rough patches"},
      {"seabed", "rough_wavelength_m", &b.rough_wavelength_m, "m, size of roughness bumps"},
      {"seabed", "rough_fraction", &b.rough_fraction, "0..1, share of rough area"},
      {"seabed", "ripple_amplitude_m", &b.ripple_amplitude_m, "m, half height of sand ripples"},
      {"seabed", "ripple_wavelength_m", &b.ripple_wavelength_m, "m, ripple crest spacing"},
      {"seabed", "ripple_fraction", &b.ripple_fraction, "0..1, share of rippled area"},
      {"seabed", "sediment_patch_m", &b.sediment_patch_m, "m, size of sediment patches"},
      {"seabed", "sediment_contrast", &b.sediment_contrast, "log-reflectivity spread between sediments"},
      {"seabed", "texture_contrast", &b.texture_contrast, "std of fine log-reflectivity texture"},
      {"seabed", "texture_scale_m", &b.texture_scale_m, "m, correlation length of the texture"},
      {"seabed", "texture_relief_m", &b.texture_relief_m, "m, std of a fine relief with the texture's correlation length (0 = none); shades differently from each side"},
      {"seabed", "trawl_marks", &b.trawl_marks, "number of trawl marks (pairs of grooves)"},
      {"seabed", "trawl_width_m", &b.trawl_width_m, "m, groove width"},
      {"seabed", "trawl_depth_m", &b.trawl_depth_m, "m, groove depth"},
      {"seabed", "trawl_spacing_m", &b.trawl_spacing_m, "m, distance between the two grooves"},
      {"seabed", "trawl_darkening", &b.trawl_darkening, "0..1, reflectivity factor in a groove"},
      {"seabed", "trawl_direction_rad", &b.trawl_direction_rad, "rad from north, mean mark direction"},
      {"seabed", "trawl_direction_spread_rad", &b.trawl_direction_spread_rad, "rad, spread of directions"},
      {"seabed", "boulders_per_hectare", &b.boulders_per_hectare, "1/ha, outside boulder fields"},
      {"seabed", "boulder_field_fraction", &b.boulder_field_fraction, "0..1, share of the area in boulder fields"},
      {"seabed", "boulder_field_factor", &b.boulder_field_factor, ">= 1, boulder density multiplier in the fields"},
      {"seabed", "boulder_field_size_m", &b.boulder_field_size_m, "m, size of the field patches"},
      {"seabed", "boulder_radius_min_m", &b.boulder_radius_min_m, "m"},
      {"seabed", "boulder_radius_max_m", &b.boulder_radius_max_m, "m"},
      {"seabed", "boulder_reflectivity", &b.boulder_reflectivity, "reflectivity factor of boulders"},
      {"seabed", "debris_per_hectare", &b.debris_per_hectare, "1/ha, rectangular debris"},
      {"seabed", "debris_height_max_m", &b.debris_height_max_m, "m"},
      {"plan", "lines", &p.lines, "number of parallel lines"},
      {"plan", "line_length_m", &p.line_length_m, "m, straight part of a line"},
      {"plan", "line_spacing_m", &p.line_spacing_m, "m, between neighbouring lines (turn radius = half)"},
      {"plan", "line_heading_rad", &p.line_heading_rad, "rad, heading of line 0; lines alternate"},
      {"plan", "run_in_m", &p.run_in_m, "m, straight run-in/run-out at each line end"},
      {"plan", "blocks", &p.blocks, "number of lawnmower blocks of `lines` lines, flown in turn"},
      {"plan", "block_offset_along_m", &p.block_offset_along_m, "m, each block's shift along line 0's heading"},
      {"plan", "block_offset_across_m", &p.block_offset_across_m, "m, each block's shift to starboard of line 0"},
      {"plan", "cross_line", &p.cross_line, "true | false, one line across all blocks, flown last"},
      {"plan", "cross_line_along_m", &p.cross_line_along_m, "m, its position along line 0's heading from line 0's start"},
      {"vehicle", "speed_mps", &v.speed_mps, "m/s, commanded speed through water"},
      {"vehicle", "speed_variation", &v.speed_variation, "relative std of speed through water"},
      {"vehicle", "speed_correlation_s", &v.speed_correlation_s, "s"},
      {"vehicle", "current_north_mps", &v.current_north_mps, "m/s, mean current"},
      {"vehicle", "current_east_mps", &v.current_east_mps, "m/s, mean current"},
      {"vehicle", "current_variation_mps", &v.current_variation_mps, "m/s, std of the varying current"},
      {"vehicle", "current_correlation_s", &v.current_correlation_s, "s"},
      {"vehicle", "cross_track_error_m", &v.cross_track_error_m, "m, std of guidance error"},
      {"vehicle", "cross_track_correlation_s", &v.cross_track_correlation_s, "s"},
      {"vehicle", "altitude_mode", &v.altitude_mode, "hold_altitude | constant_depth"},
      {"vehicle", "altitude_m", &v.altitude_m, "m, commanded altitude"},
      {"vehicle", "depth_m", &v.depth_m, "m, commanded depth (constant_depth)"},
      {"vehicle", "depth_response_s", &v.depth_response_s, "s, depth controller time constant"},
      {"vehicle", "roll_amplitude_rad", &v.roll_amplitude_rad, "rad"},
      {"vehicle", "pitch_amplitude_rad", &v.pitch_amplitude_rad, "rad"},
      {"vehicle", "yaw_amplitude_rad", &v.yaw_amplitude_rad, "rad"},
      {"vehicle", "attitude_period_s", &v.attitude_period_s, "s"},
      {"dead_reckoning", "drift_percent", &d.drift_percent, "%, RMS horizontal error / distance travelled"},
      {"dead_reckoning", "world_error_share", &d.world_error_share, "0..1, variance share of the world-frame velocity error"},
      {"dead_reckoning", "world_error_correlation_s", &d.world_error_correlation_s, "s"},
      {"dead_reckoning", "heading_random_walk_rad_per_sqrt_s", &d.heading_random_walk_rad_per_sqrt_s, "rad/sqrt(s)"},
      {"dead_reckoning", "heading_bias_rad", &d.heading_bias_rad, "rad, constant INS heading error (+ = clockwise), added to the random one"},
      {"dead_reckoning", "speed_scale_error", &d.speed_scale_error, "fraction, constant DVL speed scale error (0.005 = 0.5 %), added to the random one"},
      {"dead_reckoning", "heading_noise_rad", &d.heading_noise_rad, "rad, white noise on logged heading"},
      {"dead_reckoning", "roll_pitch_noise_rad", &d.roll_pitch_noise_rad, "rad"},
      {"dead_reckoning", "velocity_noise_mps", &d.velocity_noise_mps, "m/s per axis, DVL noise"},
      {"dead_reckoning", "depth_noise_m", &d.depth_noise_m, "m, pressure depth noise"},
      {"dead_reckoning", "altitude_noise_m", &d.altitude_noise_m, "m, logged altitude noise"},
      {"fixes", "surface_gnss", &f.surface_gnss, "true | false, a GNSS fix (source gnss) at the first and the last ping"},
      {"fixes", "gnss_sigma_m", &f.gnss_sigma_m, "m, 1-sigma GNSS error per horizontal axis"},
      {"fixes", "usbl_interval_s", &f.usbl_interval_s, "s, one USBL fix (source usbl) every this often after the first ping; 0 = none"},
      {"fixes", "usbl_sigma_m", &f.usbl_sigma_m, "m, 1-sigma USBL error per horizontal axis (the sigma_m written, outliers too)"},
      {"fixes", "usbl_outlier_fraction", &f.usbl_outlier_fraction, "0..1, chance that a USBL fix is a multipath outlier"},
      {"fixes", "usbl_outlier_min_m", &f.usbl_outlier_min_m, "m, smallest outlier error (random direction, uniform magnitude)"},
      {"fixes", "usbl_outlier_max_m", &f.usbl_outlier_max_m, "m, largest outlier error"},
      {"fixes", "ins_initialised_from_gnss", &f.ins_initialised_from_gnss, "true | false, the DR starts at the first GNSS fix (shifted by its error); needs surface_gnss"},
      {"imaging", "along_track_rays", &i.along_track_rays, "rays across the along-track beam"},
      {"imaging", "ground_samples_per_bin", &i.ground_samples_per_bin, "seabed samples per slant bin (min)"},
      {"imaging", "max_ground_step_m", &i.max_ground_step_m, "m, largest seabed sampling step"},
      {"imaging", "sidelobe_level", &i.sidelobe_level, "0..1, floor of the vertical beam pattern"},
      {"imaging", "spreading_exponent", &i.spreading_exponent, "physical loss r^-n (area-normalised)"},
      {"imaging", "absorption_db_per_m", &i.absorption_db_per_m, "dB/m, one way"},
      {"imaging", "tvg_spreading_exponent", &i.tvg_spreading_exponent, "TVG r^n"},
      {"imaging", "tvg_absorption_share", &i.tvg_absorption_share, "0..1, absorption compensated by TVG"},
      {"imaging", "tvg_floor", &i.tvg_floor, "0..1, smallest TVG relative to max range (noise floor)"},
      {"imaging", "reference_range_m", &i.reference_range_m, "m, gain normalised to 1 here"},
      {"imaging", "speckle", &i.speckle, "gamma | none"},
      {"imaging", "speckle_looks", &i.speckle_looks, "looks per bin; 1 = Rayleigh amplitude"},
      {"imaging", "noise_level", &i.noise_level, "additive noise at max range / unit flat-seabed signal"},
      {"imaging", "transmit_pulse_bins", &i.transmit_pulse_bins, "bins of transmit pulse at range 0"},
      {"imaging", "transmit_pulse_level", &i.transmit_pulse_level, "its intensity (1 = unit seabed at reference range)"},
      {"imaging", "glitch_probability", &i.glitch_probability, "0..1, chance of a saturated ping"},
      {"imaging", "glitch_gain", &i.glitch_gain, "intensity factor of a glitch ping"},
      {"oracle", "points_per_hectare", &q.points_per_hectare, "1/ha, candidate seabed points"},
      {"oracle", "min_ground_range_m", &q.min_ground_range_m, "m, ignore points nearer nadir"},
  };
}

std::string Where(const YAML::Node& node) {
  return node.Mark().line >= 0 ? fmt::format("line {}", node.Mark().line + 1) : "";
}

std::string Dotted(const Field& f) { return f.section.empty() ? f.key : f.section + "." + f.key; }

void Assign(const Field& field, const YAML::Node& node, const std::string& source) {
  auto fail = [&](const std::string& expected) {
    throw sss::InputError(source, Where(node), Dotted(field) + ": expected " + expected);
  };
  try {
    std::visit(
        [&](auto* target) {
          using T = std::remove_pointer_t<decltype(target)>;
          if constexpr (std::is_same_v<T, Eigen::Vector3d>) {
            if (!node.IsSequence() || node.size() != 3) fail("a list of 3 numbers [x, y, z]");
            for (int k = 0; k < 3; ++k) (*target)[k] = node[k].as<double>();
          } else if constexpr (std::is_same_v<T, AltitudeMode>) {
            const std::string value = node.as<std::string>();
            if (value == "hold_altitude") *target = AltitudeMode::kHoldAltitude;
            else if (value == "constant_depth") *target = AltitudeMode::kConstantDepth;
            else fail("hold_altitude or constant_depth, got '" + value + "'");
          } else if constexpr (std::is_same_v<T, SpeckleModel>) {
            const std::string value = node.as<std::string>();
            if (value == "gamma") *target = SpeckleModel::kGamma;
            else if (value == "none") *target = SpeckleModel::kNone;
            else fail("gamma or none, got '" + value + "'");
          } else {
            if (!node.IsScalar()) fail("a single value");
            *target = node.as<T>();
          }
        },
        field.ref);
  } catch (const YAML::BadConversion&) {
    std::visit(
        [&](auto* target) {
          using T = std::remove_pointer_t<decltype(target)>;
          if constexpr (std::is_same_v<T, double>) fail("a number");
          else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, uint64_t>) fail("an integer");
          else if constexpr (std::is_same_v<T, bool>) fail("true or false");
          else fail("a value of the documented kind");
        },
        field.ref);
  }
}

std::string Format(const FieldRef& ref) {
  return std::visit(
      [](auto* target) -> std::string {
        using T = std::remove_pointer_t<decltype(target)>;
        if constexpr (std::is_same_v<T, Eigen::Vector3d>)
          return fmt::format("[{}, {}, {}]", (*target)[0], (*target)[1], (*target)[2]);
        else if constexpr (std::is_same_v<T, AltitudeMode>)
          return *target == AltitudeMode::kHoldAltitude ? "hold_altitude" : "constant_depth";
        else if constexpr (std::is_same_v<T, SpeckleModel>)
          return *target == SpeckleModel::kGamma ? "gamma" : "none";
        else if constexpr (std::is_same_v<T, std::string>)
          return "\"" + *target + "\"";
        else
          return fmt::format("{}", *target);
      },
      ref);
}

}  // namespace

void ApplySimulatorConfigText(const std::string& yaml, const std::string& source,
                              SimulatorOptions& options) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw sss::InputError(source, fmt::format("line {}", e.mark.line + 1),
                          "not valid YAML: " + e.msg);
  }
  if (root.IsNull()) return;
  if (!root.IsMap()) throw sss::InputError(source, Where(root), "expected a mapping of config keys");
  const std::vector<Field> fields = Fields(options);
  std::set<std::string> sections;
  for (const Field& f : fields)
    if (!f.section.empty()) sections.insert(f.section);
  auto find = [&](const std::string& section, const std::string& key) -> const Field* {
    for (const Field& f : fields)
      if (f.section == section && f.key == key) return &f;
    return nullptr;
  };
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>();
    if (key == "preset") continue;  // chosen by the command line before the file is applied
    if (sections.count(key)) {
      if (!entry.second.IsMap())
        throw sss::InputError(source, Where(entry.second), key + ": expected a mapping");
      for (const auto& inner : entry.second) {
        const std::string inner_key = inner.first.as<std::string>();
        const Field* field = find(key, inner_key);
        if (!field)
          throw sss::InputError(source, Where(inner.first),
                                "unknown key '" + key + "." + inner_key + "'");
        Assign(*field, inner.second, source);
      }
    } else if (const Field* field = find("", key)) {
      Assign(*field, entry.second, source);
    } else {
      throw sss::InputError(source, Where(entry.first), "unknown key '" + key + "'");
    }
  }
  if (const std::string error = options.Check(); !error.empty())
    throw sss::InputError(source, "", error);
}

void ApplySimulatorConfig(const std::filesystem::path& file, SimulatorOptions& options) {
  std::ifstream in(file);
  if (!in) throw sss::InputError(file.string(), "", "cannot open the config file");
  std::stringstream text;
  text << in.rdbuf();
  ApplySimulatorConfigText(text.str(), file.string(), options);
}

std::string SimulatorConfigYaml(const SimulatorOptions& options) {
  SimulatorOptions copy = options;
  std::string out = "# sss-slam simulator config: every key, its value, unit and meaning.\n";
  std::string section = "";
  for (const Field& f : Fields(copy)) {
    if (f.section != section) {
      section = f.section;
      out += "\n" + section + ":\n";
    }
    const std::string indent = section.empty() ? "" : "  ";
    out += fmt::format("{}{}: {}  # {}\n", indent, f.key, Format(f.ref), f.doc);
  }
  return out;
}

}  // namespace sss::sim
