#include "sss/pipeline/run_config.h"

#include <fstream>
#include <sstream>
#include <variant>
#include <vector>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "sss/core/error.h"

namespace sss::pipeline {
namespace {

using Ref = std::variant<double*, int*, bool*, slam::ClosureAcceptance*>;

const char* AcceptanceName(slam::ClosureAcceptance a) {
  return a == slam::ClosureAcceptance::kConsistency ? "consistency" : "disagreement_reduction";
}

struct Field {
  std::string section, key;
  Ref ref;
  std::string doc;
};

std::vector<Field> Fields(const RunConfigTargets& t) {
  match::FeatureOptions& f = t.matching->features;
  match::MatchOptions& m = t.matching->matching;
  slam::RelativePoseOptions& r = *t.relative;
  slam::PoseGraphOptions& g = *t.graph;
  return {
      {"matching", "grid_cell_px", &f.grid_cell_px, "FAST grid cell, matching-image px"},
      {"matching", "per_cell", &f.per_cell, "corners kept per cell"},
      {"matching", "keypoint_size_px", &f.keypoint_size_px, "SIFT keypoint size, px"},
      {"matching", "min_corner_ratio", &f.min_corner_ratio, "keypoints whose structure tensor's eigenvalue ratio is below this are dropped (edges), 1; 0 = keep all"},
      {"matching", "corner_block_px", &f.corner_block_px, "window of that structure tensor, matching-image px (odd)"},
      {"matching", "radius_m", &m.radius_m, "search radius (floor of the DR-uncertainty radius), m"},
      {"matching", "drift_fraction", &m.drift_fraction, "radius growth per metre travelled, 1"},
      {"matching", "ratio", &m.ratio, "coarse-stage ratio test, 1"},
      {"matching", "geo_threshold_m", &m.geo_threshold_m, "sliding check inlier threshold, m"},
      {"matching", "guided", &m.guided, "guided second stage, true/false"},
      {"matching", "guided_radius_m", &m.guided_radius_m, "guided stage radius, m"},
      {"relative_pose", "sigma_range_m", &r.sigma_range_m, "keypoint slant-range sigma, m"},
      {"relative_pose", "beam_width_rad", &r.beam_width_rad, "across-track beam width (plane sigma / range), rad"},
      {"relative_pose", "sigma_x_per_dx", &r.sigma_x_per_dx, "odometry sigma x per |dx|, 1"},
      {"relative_pose", "sigma_y_per_dy", &r.sigma_y_per_dy, "odometry sigma y per |dy|, 1"},
      {"relative_pose", "min_sigma_xy_m", &r.min_sigma_xy_m, "floor of the odometry x, y sigmas, m"},
      {"relative_pose", "sigma_z_m", &r.sigma_z_m, "odometry sigma z, m"},
      {"relative_pose", "sigma_roll_pitch_rad", &r.sigma_roll_pitch_rad, "odometry sigma roll, pitch, rad"},
      {"relative_pose", "sigma_yaw_rad", &r.sigma_yaw_rad, "odometry sigma yaw, rad"},
      {"relative_pose", "depth_prior", &r.depth_prior, "landmark depth prior, true/false"},
      {"relative_pose", "depth_prior_sigma_per_m", &r.depth_prior_sigma_per_m, "depth prior sigma per m of horizontal distance, 1"},
      {"relative_pose", "depth_prior_interpolate", &r.depth_prior_interpolate, "landmarks between the two nadirs: depth interpolated between them, true/false"},
      {"relative_pose", "depth_prior_between_sigma_per_m", &r.depth_prior_between_sigma_per_m, "its sigma per m from the nearer nadir, 1"},
      {"relative_pose", "min_depth_prior_sigma_m", &r.min_depth_prior_sigma_m, "depth prior sigma floor, m"},
      {"relative_pose", "depth_prior_any_swath", &r.depth_prior_any_swath, "depth prior from the nearest nadir of any swath when nearer, true/false"},
      {"relative_pose", "depth_map_cell_m", &r.depth_map_cell_m, "grid cell of those nadir depths, m"},
      {"relative_pose", "depth_map_min_sigma_m", &r.depth_map_min_sigma_m, "floor of their prior's sigma, m"},
      {"relative_pose", "group_window_m", &r.group_window_m, "window along swath a per problem, m (0 = one match per problem)"},
      {"relative_pose", "max_matches_per_problem", &r.max_matches_per_problem, "matches per problem, at most"},
      {"relative_pose", "acceptance", &r.acceptance, "consistency (tests against DR and the pair) or disagreement_reduction (the reference's rule)"},
      {"relative_pose", "max_sigma_m", &r.consistency.max_sigma_m, "consistency: closures with a larger horizontal sigma are excluded, m (0 = no limit)"},
      {"relative_pose", "min_sigma_m", &r.consistency.min_sigma_m, "consistency: floor of a closure's horizontal sigma in the tests, m"},
      {"relative_pose", "min_sigma_yaw_rad", &r.consistency.min_sigma_yaw_rad, "consistency: floor of its yaw sigma, rad"},
      {"relative_pose", "dr_sigma_fraction", &r.consistency.dr_sigma_fraction, "consistency: DR error sigma per m travelled between the two pings, 1"},
      {"relative_pose", "dr_min_sigma_m", &r.consistency.dr_min_sigma_m, "consistency: DR error sigma floor, m"},
      {"relative_pose", "dr_sigma_yaw_rad_per_sqrt_m", &r.consistency.dr_sigma_yaw_rad_per_sqrt_m, "consistency: DR yaw error sigma, rad per sqrt(m)"},
      {"relative_pose", "dr_min_sigma_yaw_rad", &r.consistency.dr_min_sigma_yaw_rad, "consistency: DR yaw error sigma floor, rad"},
      {"relative_pose", "dr_gate_chi2", &r.consistency.dr_gate_chi2, "consistency: chi-square gate against the DR (3 dof)"},
      {"relative_pose", "pair_drift_fraction", &r.consistency.pair_drift_fraction, "consistency: drift sigma between two closures of a pair, per m apart, 1"},
      {"relative_pose", "pair_drift_yaw_rad_per_sqrt_m", &r.consistency.pair_drift_yaw_rad_per_sqrt_m, "consistency: yaw drift between them, rad per sqrt(m)"},
      {"relative_pose", "pair_gate_chi2", &r.consistency.pair_gate_chi2, "consistency: chi-square gate between closures of a pair (3 dof)"},
      {"relative_pose", "min_disagreement_reduction", &r.min_disagreement_reduction, "disagreement_reduction: required reduction, factor"},
      {"relative_pose", "accept_disagreement_m", &r.accept_disagreement_m, "disagreement_reduction: or a final disagreement below this, m"},
      {"relative_pose", "max_iterations", &r.max_iterations, "Levenberg-Marquardt iterations, at most"},
      {"pose_graph", "odometry_translation_fraction", &g.odometry_translation_fraction, "odometry translation sigma per step, fraction of the step"},
      {"pose_graph", "min_odometry_translation_sigma_m", &g.min_odometry_translation_sigma_m, "its floor, m"},
      {"pose_graph", "odometry_roll_pitch_rad_per_sqrt_m", &g.odometry_roll_pitch_rad_per_sqrt_m, "odometry roll/pitch sigma, rad per sqrt(m)"},
      {"pose_graph", "odometry_yaw_rad_per_sqrt_m", &g.odometry_yaw_rad_per_sqrt_m, "odometry yaw sigma, rad per sqrt(m)"},
      {"pose_graph", "closure_covariance_scale", &g.closure_covariance_scale, "loop-closure covariance scale, 1"},
      {"pose_graph", "closure_loss_scale", &g.closure_loss_scale, "Cauchy loss scale, sigmas (0 = none)"},
      {"pose_graph", "estimate_speed_scale", &g.estimate_speed_scale, "DR speed-scale error: estimated (without fixes: when the consecutive swath pairs find it), true/false"},
      {"pose_graph", "speed_scale_prior_sigma", &g.speed_scale_prior_sigma, "its zero-mean prior sigma, 1 (fraction)"},
      {"pose_graph", "estimate_world_velocity_error", &g.estimate_world_velocity_error, "with the speed scale: a constant world-frame DR velocity error as a graph variable, true/false"},
      {"pose_graph", "world_velocity_prior_sigma_mps", &g.world_velocity_prior_sigma_mps, "its zero-mean prior sigma per axis, m/s"},
      {"pose_graph", "speed_scale_min_significance", &g.speed_scale_min_significance, "an estimate below this many sigmas is dropped (0 = always kept)"},
      {"pose_graph", "speed_scale_from_pairs", &g.speed_scale_from_pairs, "the scale is estimated only when the consecutive swath pairs find it, true/false"},
      {"pose_graph", "speed_scale_pairs_min_t", &g.speed_scale_pairs.min_t, "their mean over its standard error must reach this, 1"},
      {"pose_graph", "speed_scale_pairs_min_pairs", &g.speed_scale_pairs.min_pairs, "consecutive pairs needed at least"},
      {"pose_graph", "speed_scale_pairs_min_closures_per_pair", &g.speed_scale_pairs.min_closures_per_pair, "closures a pair needs to count"},
      {"pose_graph", "speed_scale_pairs_min_across_m", &g.speed_scale_pairs.min_across_m, "a pair counts when its closures reach this far across track, m"},
      {"pose_graph", "speed_scale_pairs_outlier_mads", &g.speed_scale_pairs.outlier_mads, "a closure whose residual in its pair's fit exceeds this many robust sigmas is dropped from it, 1"},
      {"pose_graph", "speed_scale_pairs_min_outlier_m", &g.speed_scale_pairs.min_outlier_m, "... and this much at least, m"},
      {"pose_graph", "speed_scale_held_at_pairs", &g.speed_scale_held_at_pairs, "with them: k held at their mean, true; false = the graph estimates it as a free variable"},
      {"pose_graph", "closure_gate_chi2", &g.closure_gate_chi2, "closures with a larger squared whitened residual after the solve are removed (6 dof; 0 = no test)"},
      {"pose_graph", "closure_gate_rounds", &g.closure_gate_rounds, "rounds of that test, at most"},
      {"pose_graph", "pair_gate_max_median_m", &g.pair_gate_max_median_m, "a swath pair whose closures disagree with the graph by more than this across track (median) loses them, m; 0 = no test"},
      {"pose_graph", "pair_gate_rounds", &g.pair_gate_rounds, "swath pairs the pair test removes at most"},
      {"pose_graph", "closure_gate_min_sigma_m", &g.closure_gate_min_sigma_m, "floor added to each closure's translation sigmas in that test, m"},
      {"pose_graph", "closure_gate_min_sigma_rad", &g.closure_gate_min_sigma_rad, "floor added to its rotation sigmas, rad"},
      {"pose_graph", "max_fix_gap_s", &g.max_fix_gap_s, "a fix between two pings further apart than this is not used (a turn), s"},
      {"pose_graph", "fix_loss_scale", &g.fix_loss_scale, "Cauchy loss scale on position fixes, sigmas (0 = none)"},
      {"pose_graph", "fix_gate_chi2", &g.fix_gate_chi2, "fixes with a larger squared whitened residual after the solve are rejected as outliers (2 dof; 0 = no test)"},
      {"pose_graph", "fix_gate_rounds", &g.fix_gate_rounds, "rounds of that test, at most"},
      {"pose_graph", "estimate_heading_bias", &g.estimate_heading_bias, "with fixes: the INS heading as an absolute measurement with a bias variable, true/false"},
      {"pose_graph", "heading_sigma_rad", &g.heading_sigma_rad, "INS heading error about its bias, rad per heading_correlation_m of track"},
      {"pose_graph", "heading_correlation_m", &g.heading_correlation_m, "track length over which the heading errors are one measurement, m"},
      {"pose_graph", "heading_bias_prior_sigma_rad", &g.heading_bias_prior_sigma_rad, "zero-mean prior sigma of the heading bias, rad"},
      {"pose_graph", "calibrate_speed_scale_with_fixes", &g.calibrate_speed_scale_with_fixes, "with fixes: estimate the speed scale and world velocity error, true/false"},
      {"pose_graph", "fixes_world_velocity_prior_sigma_mps", &g.fixes_world_velocity_prior_sigma_mps, "with fixes: the world-velocity error's prior sigma per axis, m/s"},
      {"pose_graph", "prior_sigma_m", &g.prior_sigma_m, "first-pose prior sigma, m (with fixes: depth only)"},
      {"pose_graph", "prior_sigma_rad", &g.prior_sigma_rad, "first-pose prior sigma, rad (with fixes: roll and pitch only)"},
      {"pose_graph", "key_poses_at_constraints", &g.key_poses_at_constraints, "graph poses only at the pings closures and fixes hold (and swath ends), the DR between marginalised exactly; false = one per ping, true/false"},
      {"pose_graph", "key_pose_spacing_m", &g.key_pose_spacing_m, "also one graph pose per this much DR track (the pings between follow their corrections), m; 0 = none"},
      {"pose_graph", "incremental", &g.incremental, "solve swath by swath, true/false"},
      {"pose_graph", "incremental_iterations", &g.incremental_iterations, "iterations per incremental solve"},
      {"pose_graph", "final_iterations", &g.final_iterations, "iterations of the final solve"},
  };
}

std::string Where(const YAML::Node& node) {
  return node.Mark().line >= 0 ? fmt::format("line {}", node.Mark().line + 1) : "";
}

void Assign(const Field& field, const YAML::Node& node, const std::string& source) {
  const std::string name = field.section + "." + field.key;
  std::visit(
      [&](auto* target) {
        using T = std::remove_pointer_t<decltype(target)>;
        if constexpr (std::is_same_v<T, slam::ClosureAcceptance>) {
          const std::string text = node.IsScalar() ? node.as<std::string>() : "";
          if (text == "consistency") *target = slam::ClosureAcceptance::kConsistency;
          else if (text == "disagreement_reduction") *target = slam::ClosureAcceptance::kDisagreementReduction;
          else throw InputError(source, Where(node), name + ": expected consistency or disagreement_reduction");
        } else {
          const char* expected = std::is_same_v<T, double> ? "a number" : std::is_same_v<T, int> ? "an integer" : "true or false";
          if (!node.IsScalar()) throw InputError(source, Where(node), name + ": expected " + expected);
          try {
            *target = node.as<T>();
          } catch (const YAML::BadConversion&) {
            throw InputError(source, Where(node), name + ": expected " + expected);
          }
        }
      },
      field.ref);
}

}  // namespace

void ApplyRunConfigText(const std::string& yaml, const std::string& source, const RunConfigTargets& targets) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw InputError(source, fmt::format("line {}", e.mark.line + 1), "not valid YAML: " + e.msg);
  }
  if (root.IsNull()) return;
  if (!root.IsMap()) throw InputError(source, Where(root), "expected sections matching, relative_pose, pose_graph");
  const std::vector<Field> fields = Fields(targets);
  for (const auto& section : root) {
    const std::string name = section.first.as<std::string>();
    if (name != "matching" && name != "relative_pose" && name != "pose_graph")
      throw InputError(source, Where(section.first),
                       "unknown section '" + name + "' (expected matching, relative_pose, pose_graph)");
    if (!section.second.IsMap()) throw InputError(source, Where(section.second), name + ": expected a mapping");
    for (const auto& entry : section.second) {
      const std::string key = entry.first.as<std::string>();
      const Field* field = nullptr;
      for (const Field& f : fields)
        if (f.section == name && f.key == key) field = &f;
      if (!field) throw InputError(source, Where(entry.first), "unknown key '" + name + "." + key + "'");
      Assign(*field, entry.second, source);
    }
  }
  for (const std::string& e : {targets.matching->matching.Check(), targets.matching->features.Check(),
                               targets.relative->Check(), targets.graph->Check()})
    if (!e.empty()) throw InputError(source, "", e);
}

void ApplyRunConfig(const std::filesystem::path& file, const RunConfigTargets& targets) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "cannot open the config file");
  std::stringstream text;
  text << in.rdbuf();
  ApplyRunConfigText(text.str(), file.string(), targets);
}

std::vector<RunConfigKey> RunConfigKeys(const RunConfigTargets& targets) {
  std::vector<RunConfigKey> out;
  for (const Field& f : Fields(targets)) {
    RunConfigKey k{f.section, f.key, "", "", f.doc};
    std::visit(
        [&k](auto* v) {
          using T = std::remove_pointer_t<decltype(v)>;
          if constexpr (std::is_same_v<T, bool>) k.value = *v ? "true" : "false", k.type = "bool";
          else if constexpr (std::is_same_v<T, slam::ClosureAcceptance>) k.value = AcceptanceName(*v), k.type = "str";
          else if constexpr (std::is_same_v<T, int>) k.value = fmt::format("{}", *v), k.type = "int";
          else k.value = fmt::format("{}", *v), k.type = "float";
        },
        f.ref);
    out.push_back(std::move(k));
  }
  return out;
}

std::string RunConfigYaml(const RunConfigTargets& targets) {
  std::string out = "# sss-slam run config: every key, its value, unit and meaning.\n";
  std::string section;
  for (const RunConfigKey& k : RunConfigKeys(targets)) {
    if (k.section != section) out += "\n" + (section = k.section) + ":\n";
    out += fmt::format("  {}: {}  # {}\n", k.key, k.value, k.doc);
  }
  return out;
}

}  // namespace sss::pipeline
