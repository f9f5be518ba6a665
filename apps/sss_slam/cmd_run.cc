// sss-slam run INPUT --out DIR: every stage from the raw survey to a corrected trajectory —
// canonical images, keypoints and matches, two-ping relative poses (loop closures), the pose
// graph — and the DR and SLAM mosaics.

#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "closures_csv.h"
#include "commands.h"
#include "front_end_args.h"
#include "mosaic_output.h"
#include "progress.h"
#include "run_config.h"
#include "survey_input.h"
#include "sss/core/error.h"
#include "sss/core/pose.h"
#include "sss/geo/local_frame.h"
#include "sss/geo/projected_crs.h"
#include "sss/image/canonical.h"
#include "sss/io/atomic_file.h"
#include "sss/io/csv.h"
#include "sss/io/fixes_csv.h"
#include "sss/io/matches_csv.h"
#include "sss/io/trajectory_csv.h"
#include "sss/match/evaluate.h"
#include "sss/match/survey_matcher.h"
#include "sss/mosaic/mosaic.h"
#include "sss/slam/pose_graph.h"
#include "sss/slam/relative_pose.h"
#include "sss/slam/trajectory_error.h"

namespace sss::app {
namespace {

namespace fs = std::filesystem;

struct RunArgs {
  SurveyInputArgs input;
  FrontEndArgs front_end;
  match::SurveyMatchOptions matching;
  slam::RelativePoseOptions relative;
  slam::PoseGraphOptions graph;
  mosaic::MosaicOptions mosaic;
  bool oracle = false;
  bool no_depth_prior = false;
  bool batch = false;
  bool mosaics = true;
  std::vector<std::string> fixes;  // fixes files; none = the survey folder's fixes.csv if any
  bool no_fixes = false;
  bool no_loop_closures = false;
  std::string config;
  bool print_config = false;
  // Flags that override the config file when given: the option and how to copy its value.
  std::vector<std::pair<CLI::Option*, std::function<void(const RunArgs&, RunArgs&)>>> given_flags;
  std::string out;
};

double PeakRssMib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
}

// Stage timing and memory, logged one line per stage.
class Stages {
 public:
  void Done(const std::string& name, const std::string& summary) {
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    const double rss = PeakRssMib();
    spdlog::info("{}: {} ({:.1f} s, peak memory {:.0f} MiB)", name, summary, seconds, rss);
    json_.push_back({{"stage", name}, {"seconds", seconds}, {"peak_rss_mib", rss}, {"summary", summary}});
  }
  const nlohmann::json& json() const { return json_; }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  nlohmann::json json_ = nlohmann::json::array();
};

std::vector<PixelMatch> OracleMatches(const Survey& survey) {
  std::vector<PixelMatch> out;
  for (const Correspondence& c : survey.truth->correspondences)
    out.push_back({c.swath_a, c.ping_a, c.bin_a, c.swath_b, c.ping_b, c.bin_b, 0.0});
  return out;
}

struct MosaicResult {
  double mean_ncc = 0.0;
  int pairs = 0;
  std::vector<mosaic::PairConsistency> per_pair;
};

struct LoadedFixes {
  std::vector<std::string> files;
  std::vector<PositionFix> fixes;
};

// The fixes of --fixes, or the survey folder's fixes.csv when there is no --fixes, in the
// survey's world frame (time order).
LoadedFixes LoadFixes(const RunArgs& args, const Survey& survey) {
  LoadedFixes out;
  if (args.no_fixes) return out;
  out.files = args.fixes;
  if (out.files.empty() && fs::is_directory(args.input.input) && fs::exists(fs::path(args.input.input) / "fixes.csv"))
    out.files.push_back((fs::path(args.input.input) / "fixes.csv").string());
  if (out.files.empty()) return out;
  std::optional<geo::LocalFrame> frame;
  if (survey.origin) frame.emplace(*survey.origin);
  std::unique_ptr<geo::ProjectedToGeodetic> projected;
  if (!args.input.xtf.crs.empty()) {
    try {
      projected = std::make_unique<geo::ProjectedToGeodetic>(args.input.xtf.crs);
    } catch (const std::invalid_argument& e) {
      throw InputError("", "--crs", e.what());
    }
  }
  for (const std::string& file : out.files) {
    std::vector<PositionFix> f = io::ReadFixesCsv(file, frame ? &*frame : nullptr, projected.get());
    out.fixes.insert(out.fixes.end(), f.begin(), f.end());
  }
  std::stable_sort(out.fixes.begin(), out.fixes.end(),
                   [](const PositionFix& a, const PositionFix& b) { return a.time_s < b.time_s; });
  return out;
}

// fix_residuals.csv: every fix with its outcome and its residual (trajectory - fix) along DR
// and along SLAM (empty cells for fixes not in the graph).
void WriteFixResidualsCsv(const fs::path& path, const std::vector<PositionFix>& fixes,
                          const slam::PoseGraphReport& report) {
  io::CsvWriter w({"time", "north", "east", "sigma_m", "source", "status", "dr_residual_north_m",
                   "dr_residual_east_m", "slam_residual_north_m", "slam_residual_east_m"});
  for (size_t k = 0; k < fixes.size(); ++k) {
    const PositionFix& f = fixes[k];
    w.Add(f.time_s).Add(f.position_m.x()).Add(f.position_m.y()).Add(f.sigma_m).AddText(f.source);
    w.AddText(slam::FixOutcomeName(report.fix_outcomes[k]));
    const Eigen::Vector2d dr = report.fix_residual_dr_m[k], slam = report.fix_residual_m[k];
    for (const double v : {dr.x(), dr.y(), slam.x(), slam.y()}) {
      if (std::isfinite(v)) w.Add(v);
      else w.AddText("");
    }
    w.EndRow();
  }
  io::WriteFileAtomically(path, w.text());
}

// The canonical images are the match stage's (along DR): their ground-range pixels are relative
// to the sensor, so only the geo-referencing follows the trajectory.
MosaicResult WriteMosaic(const std::string& base, const Survey& survey, const std::vector<Trajectory>& trajectories,
                         const std::vector<image::CanonicalSwath>& canonical,
                         const image::CanonicalOptions& canonical_options, const mosaic::MosaicOptions& options) {
  const BathymetryGrid* bathymetry = survey.bathymetry ? &*survey.bathymetry : nullptr;
  std::vector<image::SwathGeoreference> geos;
  for (size_t s = 0; s < survey.swaths.size(); ++s)
    geos.push_back(image::MakeCanonicalGeoreference(trajectories[s], survey.sonar, canonical_options, bathymetry));
  const mosaic::Mosaic m = mosaic::BuildMosaic(canonical, geos, options);
  const mosaic::ConsistencyReport consistency = mosaic::MeasureConsistency(m, {});
  WriteMosaicFiles(base, m, survey);
  return {consistency.mean_ncc, consistency.scored_pairs, consistency.pairs};
}

int RunRun(RunArgs args) {
  const auto start = std::chrono::steady_clock::now();
  // The config file applies on top of the defaults; flags given on the command line override it.
  const RunConfigTargets targets{&args.matching, &args.relative, &args.graph};
  if (!args.config.empty()) {
    RunArgs merged = args;
    merged.matching.features = {};
    merged.matching.matching = {};
    merged.relative = {};
    merged.graph = {};
    ApplyRunConfig(args.config, {&merged.matching, &merged.relative, &merged.graph});
    for (const auto& [given, copy] : args.given_flags)
      if (given->count() > 0) copy(args, merged);
    args = merged;
  }
  if (args.print_config) {
    std::printf("%s", RunConfigYaml(targets).c_str());
    return 0;
  }
  if (args.no_depth_prior) args.relative.depth_prior = false;
  if (args.batch) args.graph.incremental = false;
  args.relative.threads = args.graph.threads = args.matching.threads;
  if (const std::string e = args.relative.Check(); !e.empty()) throw InputError("", "", e);
  if (const std::string e = args.graph.Check(); !e.empty()) throw InputError("", "", e);
  if (const std::string e = args.mosaic.Check(); !e.empty()) throw InputError("", "", e);
  Progress progress;
  Stages stages;
  progress.Update("reading", 0.0);
  std::vector<std::string> notes;
  const Survey survey = LoadSurveyInput(args.input, &notes);
  std::string label;
  const std::vector<Trajectory> dr = ChooseTrajectories(survey, args.input, &label);
  args.matching.canonical = ResolveCanonicalOptions(args.front_end, survey);
  if (const std::string e = args.matching.Check(); !e.empty()) throw InputError("", "", e);
  if (args.oracle && !survey.truth) throw InputError(args.input.input, "--oracle", "the survey has no truth/correspondences.csv");
  const LoadedFixes fixes = LoadFixes(args, survey);
  stages.Done("read", fmt::format("{} swaths, {} pings{}", survey.swaths.size(), survey.NumPings(),
                                  fixes.files.empty() ? "" : fmt::format(", {} position fixes", fixes.fixes.size())));

  progress.Update("canonical images, keypoints, matching", 0.1);
  match::SurveyMatches matched;
  if (!args.no_loop_closures) {
    matched = match::MatchSurvey(survey, dr, args.matching);
  } else if (args.mosaics) {  // the canonical images only, for the mosaics
    const BathymetryGrid* bathymetry = survey.bathymetry ? &*survey.bathymetry : nullptr;
    for (size_t s = 0; s < survey.swaths.size(); ++s)
      matched.canonical.push_back(image::MakeCanonical(
          survey.swaths[s], survey.sonar,
          image::MakeCanonicalGeoreference(dr[s], survey.sonar, args.matching.canonical, bathymetry),
          args.matching.canonical));
  }
  std::vector<PixelMatch> matches = args.no_loop_closures ? std::vector<PixelMatch>{}
                                    : args.oracle         ? OracleMatches(survey)
                                                          : matched.pixel_matches;
  stages.Done("match", args.no_loop_closures
                           ? std::string("skipped (--no-loop-closures)")
                           : fmt::format("{} overlapping pairs, {} {}", matched.overlapping_pairs.size(), matches.size(),
                                         args.oracle ? "oracle correspondences" : "matches"));

  progress.Update("relative poses", 0.4);
  slam::ClosureReport closure_report;
  std::vector<slam::LoopClosure> problems;  // every problem with its outcome
  const std::vector<slam::LoopClosure> closures =
      slam::EstimateLoopClosures(matches, dr, survey.sonar, args.relative, &closure_report, nullptr, &problems);
  stages.Done("relative poses", fmt::format("{} problems, {} loop closures accepted ({} not converged, {} without "
                                            "covariance, {} too uncertain, {} inconsistent with the DR, {} with their "
                                            "pair, {} not reducing the disagreement)",
                                            closure_report.problems, closure_report.accepted,
                                            closure_report.not_converged, closure_report.no_covariance,
                                            closure_report.too_uncertain, closure_report.inconsistent_with_dr, closure_report.inconsistent_with_pair,
                                            closure_report.disagreement_not_reduced));

  progress.Update("pose graph", 0.6);
  slam::PoseGraphReport graph_report;
  std::string why_unchanged;
  std::vector<Trajectory> corrected = dr;
  if (!closures.empty() || !fixes.fixes.empty()) {
    // The graph places the fixes itself and reports each one's outcome.
    corrected = slam::OptimizePoseGraph(dr, closures, fixes.fixes, args.graph, &graph_report);
    // The graph's rejections, marked on the problems (accepted closures keep their order there).
    std::vector<size_t> accepted_index;
    for (size_t k = 0; k < problems.size(); ++k)
      if (problems[k].outcome == slam::ProblemOutcome::kAccepted) accepted_index.push_back(k);
    for (const int k : graph_report.rejected_closures) problems[accepted_index[k]].outcome = slam::ProblemOutcome::kRejectedByGraph;
    closure_report = slam::ClosureReport::Of(problems);
  }
  const bool fixes_in_graph = graph_report.fixes_used + graph_report.fixes_rejected > 0;
  if (graph_report.solves == 0) {  // nothing in the graph: the trajectory is the DR's
    why_unchanged = args.no_loop_closures               ? "--no-loop-closures"
                    : matched.overlapping_pairs.empty() ? "no overlapping swath pairs, so no loop closures"
                    : matches.empty()                   ? "no matches between the overlapping swaths"
                                                        : "no relative pose passed the acceptance tests";
    if (!fixes.fixes.empty()) why_unchanged += ", and no position fix inside the survey's time span";
  }
  stages.Done("pose graph", why_unchanged.empty()
                                ? fmt::format("{} poses, {} odometry and {} loop-closure factors ({} removed by the "
                                              "graph's test), {} position fixes ({} rejected), {} solves, cost {:.4g} "
                                              "-> {:.4g}, DR speed-scale error {:+.3f} % +- {:.3f} %",
                                              graph_report.poses, graph_report.odometry_factors,
                                              graph_report.closure_factors, graph_report.rejected_closures.size(),
                                              graph_report.fixes_used, graph_report.fixes_rejected,
                                              graph_report.solves, graph_report.initial_cost, graph_report.final_cost,
                                              100.0 * graph_report.speed_scale_error,
                                              100.0 * graph_report.speed_scale_sigma)
                                : "skipped: " + why_unchanged);
  // Fixes the graph could not use.
  {
    std::map<slam::FixOutcome, int> count;
    for (const slam::FixOutcome o : graph_report.fix_outcomes) ++count[o];
    if (count[slam::FixOutcome::kOutsideSpan] > 0)
      notes.push_back(fmt::format("{} of {} position fixes are outside the survey's time span ({} .. {} s) and were "
                                  "ignored",
                                  count[slam::FixOutcome::kOutsideSpan], fixes.fixes.size(),
                                  io::FormatCsvNumber(survey.swaths.front().nav.front().time_s),
                                  io::FormatCsvNumber(survey.swaths.back().nav.back().time_s)));
    if (count[slam::FixOutcome::kInGap] > 0)
      notes.push_back(fmt::format("{} position fixes fall between pings more than {} s apart (turns cut out of the "
                                  "survey) and were ignored",
                                  count[slam::FixOutcome::kInGap], io::FormatCsvNumber(args.graph.max_fix_gap_s)));
  }

  progress.Update("writing", 0.75);
  fs::create_directories(args.out);
  const fs::path out(args.out);
  io::WriteTrajectoryCsv(out / "trajectory_dr.csv", dr);
  io::WriteTrajectoryCsv(out / "trajectory_slam.csv", corrected);
  io::WriteMatchesCsv(out / "matches.csv", matches);
  WriteLoopClosuresCsv(out / "loop_closures.csv", problems);
  if (!fixes.files.empty()) WriteFixResidualsCsv(out / "fix_residuals.csv", fixes.fixes, graph_report);
  MosaicResult mosaic_dr, mosaic_slam;
  if (args.mosaics) {
    progress.Update("mosaics", 0.8);
    mosaic_dr = WriteMosaic((out / "mosaic_dr").string(), survey, dr, matched.canonical, args.matching.canonical,
                            args.mosaic);
    mosaic_slam = WriteMosaic((out / "mosaic_slam").string(), survey, corrected, matched.canonical,
                              args.matching.canonical, args.mosaic);
    stages.Done("mosaics", fmt::format("consistency DR {:.3f} -> SLAM {:.3f}", mosaic_dr.mean_ncc, mosaic_slam.mean_ncc));
  }

  std::optional<slam::TrajectoryError> ate_dr, ate_slam;
  if (survey.truth) {
    ate_dr = slam::AbsoluteTrajectoryError(dr, survey.truth->trajectory);
    ate_slam = slam::AbsoluteTrajectoryError(corrected, survey.truth->trajectory);
  }
  nlohmann::json j;
  j["input"] = args.input.input;
  j["input_absolute"] = fs::absolute(args.input.input).string();
  j["bins_per_side"] = survey.sonar.bins_per_side;  // after --bins: the pixels of matches.csv
  j["trajectory"] = label;
  j["correspondences"] = args.oracle ? "oracle (truth/correspondences.csv)" : "detected";
  j["config"] = {{"depth_prior", args.relative.depth_prior},
                 {"group_window_m", args.relative.group_window_m},
                 {"max_matches_per_problem", args.relative.max_matches_per_problem},
                 {"acceptance", args.relative.acceptance == slam::ClosureAcceptance::kConsistency
                                    ? "consistency" : "disagreement_reduction"},
                 {"min_disagreement_reduction", args.relative.min_disagreement_reduction},
                 {"accept_disagreement_m", args.relative.accept_disagreement_m},
                 {"sigma_range_m", args.relative.sigma_range_m},
                 {"beam_width_rad", args.relative.beam_width_rad},
                 {"incremental", args.graph.incremental},
                 {"closure_loss_scale", args.graph.closure_loss_scale},
                 {"odometry_translation_fraction", args.graph.odometry_translation_fraction},
                 {"mosaic_resolution_m", args.mosaic.resolution_m}};
  j["counts"] = {{"swaths", survey.swaths.size()},
                 {"pings", survey.NumPings()},
                 {"overlapping_pairs", matched.overlapping_pairs.size()},
                 {"matches", matches.size()},
                 {"relative_pose_problems", closure_report.problems},
                 {"loop_closures", closure_report.accepted},
                 {"pose_graph_solves", graph_report.solves}};
  j["closure_outcomes"] = {{"accepted", closure_report.accepted},
                           {"not_converged", closure_report.not_converged},
                           {"no_covariance", closure_report.no_covariance},
                           {"no_geometry", closure_report.no_geometry},
                           {"inconsistent_with_dr", closure_report.inconsistent_with_dr},
                           {"inconsistent_with_pair", closure_report.inconsistent_with_pair},
                           {"rejected_by_graph", closure_report.rejected_by_graph},
                           {"too_uncertain", closure_report.too_uncertain},
                           {"disagreement_not_reduced", closure_report.disagreement_not_reduced}};
  if (!fixes.files.empty()) {
    nlohmann::json f;
    f["files"] = fixes.files;
    std::map<std::string, int> count;
    for (const slam::FixOutcome o : graph_report.fix_outcomes) ++count[slam::FixOutcomeName(o)];
    f["total"] = fixes.fixes.size();
    for (const slam::FixOutcome o : {slam::FixOutcome::kUsed, slam::FixOutcome::kRejected,
                                     slam::FixOutcome::kOutsideSpan, slam::FixOutcome::kInGap})
      f[slam::FixOutcomeName(o)] = count[slam::FixOutcomeName(o)];
    nlohmann::json rejected = nlohmann::json::array();
    for (size_t k = 0; k < fixes.fixes.size(); ++k)
      if (graph_report.fix_outcomes[k] == slam::FixOutcome::kRejected)
        rejected.push_back({{"file", fixes.fixes[k].file},
                            {"line", fixes.fixes[k].line},
                            {"time", fixes.fixes[k].time_s},
                            {"source", fixes.fixes[k].source},
                            {"residual_m", graph_report.fix_residual_m[k].norm()}});
    f["rejected_fixes"] = rejected;
    if (graph_report.heading_bias_estimated)
      f["heading_bias"] = {{"deg", graph_report.heading_bias_rad * 180.0 / std::numbers::pi},
                           {"sigma_deg", graph_report.heading_bias_sigma_rad * 180.0 / std::numbers::pi}};
    f["initial_alignment"] = {{"yaw_deg", graph_report.initial_alignment.yaw_rad * 180.0 / std::numbers::pi},
                              {"translation_m",
                               {graph_report.initial_alignment.translation_m.x(),
                                graph_report.initial_alignment.translation_m.y()}}};
    j["fixes"] = f;
  }
  if ((args.graph.estimate_speed_scale && !closures.empty()) ||
      (fixes_in_graph && args.graph.calibrate_speed_scale_with_fixes))
    j["dr_calibration"] = {{"speed_scale_error", graph_report.speed_scale_error},
                           {"speed_scale_sigma", graph_report.speed_scale_sigma},
                           {"speed_scale_used", graph_report.speed_scale_used},
                           {"world_velocity_error_mps",
                            {graph_report.world_velocity_error_mps.x(), graph_report.world_velocity_error_mps.y()}}};
  if (!why_unchanged.empty()) j["trajectory_unchanged_because"] = why_unchanged;
  j["stages"] = stages.json();
  if (args.mosaics) {
    j["mosaic_consistency"] = {{"dr", mosaic_dr.mean_ncc}, {"slam", mosaic_slam.mean_ncc}, {"pairs", mosaic_slam.pairs}};
    // The seams per overlapping pair, along DR and along SLAM (pairs scored in both).
    nlohmann::json per_pair = nlohmann::json::array();
    for (const mosaic::PairConsistency& d : mosaic_dr.per_pair)
      for (const mosaic::PairConsistency& c : mosaic_slam.per_pair)
        if (c.swath_a == d.swath_a && c.swath_b == d.swath_b)
          per_pair.push_back({{"swath_a", c.swath_a}, {"swath_b", c.swath_b}, {"dr", d.ncc}, {"slam", c.ncc},
                              {"shared_area_m2", c.shared_area_m2}});
    j["mosaic_consistency"]["per_pair"] = per_pair;
  }
  if (ate_dr)
    j["ate_m"] = {{"dr", ate_dr->rmse_m}, {"slam", ate_slam->rmse_m}, {"dr_horizontal", ate_dr->horizontal_rmse_m},
                  {"slam_horizontal", ate_slam->horizontal_rmse_m}};
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  j["seconds"] = seconds;
  j["peak_rss_mib"] = PeakRssMib();
  io::WriteFileAtomically(out / "run.json", j.dump(2) + "\n");
  progress.Done();

  if (args.no_loop_closures)
    std::printf("run: %zu swaths, %d pings; matching and loop closures skipped (--no-loop-closures)\n",
                survey.swaths.size(), survey.NumPings());
  else
    std::printf("run: %zu swaths, %d pings, %zu overlapping pairs, %zu %s, %d of %d relative poses accepted as loop "
                "closures\n",
                survey.swaths.size(), survey.NumPings(), matched.overlapping_pairs.size(), matches.size(),
                args.oracle ? "oracle correspondences" : "matches", closure_report.accepted, closure_report.problems);
  if (j.contains("fixes"))
    std::printf("  position fixes: %d used, %d rejected as outliers, %d outside the time span, %d in gaps%s\n",
                j["fixes"]["used"].get<int>(), j["fixes"]["rejected"].get<int>(), j["fixes"]["outside_span"].get<int>(),
                j["fixes"]["in_gap"].get<int>(),
                graph_report.heading_bias_estimated
                    ? fmt::format("; INS heading bias {:+.3f} deg +- {:.3f} deg",
                                  graph_report.heading_bias_rad * 180.0 / std::numbers::pi,
                                  graph_report.heading_bias_sigma_rad * 180.0 / std::numbers::pi)
                          .c_str()
                    : "");
  if (j.contains("dr_calibration"))
    std::printf("  DR speed-scale error estimated: %+.3f %% +- %.3f %%%s\n", 100.0 * graph_report.speed_scale_error,
                100.0 * graph_report.speed_scale_sigma,
                graph_report.speed_scale_used ? "" : " (not significant: the trajectory keeps the DR's scale)");
  std::printf("  wrote %s/: trajectory_dr.csv, trajectory_slam.csv, matches.csv, loop_closures.csv, %s%srun.json\n",
              args.out.c_str(), fixes.files.empty() ? "" : "fix_residuals.csv, ",
              args.mosaics ? "mosaic_{dr,slam}.{png,tif}, " : "");
  if (!why_unchanged.empty()) std::printf("  trajectory unchanged (= DR): %s\n", why_unchanged.c_str());
  if (ate_dr)
    std::printf("  ATE against truth: DR %.2f m -> SLAM %.2f m (%+.0f %%)\n", ate_dr->rmse_m, ate_slam->rmse_m,
                100.0 * (ate_slam->rmse_m - ate_dr->rmse_m) / std::max(ate_dr->rmse_m, 1e-12));
  if (args.mosaics && mosaic_slam.pairs > 0)
    std::printf("  mosaic consistency: DR %.3f -> SLAM %.3f (%d pairs)\n", mosaic_dr.mean_ncc, mosaic_slam.mean_ncc,
                mosaic_slam.pairs);
  else if (args.mosaics)
    std::printf("  mosaic consistency: not scored (no overlapping swaths)\n");
  PrintNotes(notes);
  std::printf("  time: %.1f s, peak memory %.0f MiB\n", seconds, PeakRssMib());
  return 0;
}

}  // namespace

CommandRunner RegisterRun(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  AddSurveyInputOptions(app, args->input);
  AddFrontEndOptions(app, args->front_end);
  slam::RelativePoseOptions& r = args->relative;
  slam::PoseGraphOptions& g = args->graph;
  app.add_flag("--oracle", args->oracle,
               "use the survey's oracle correspondences (truth/correspondences.csv) instead of detected matches");
  auto track = [args](CLI::Option* option, std::function<void(const RunArgs&, RunArgs&)> copy) {
    args->given_flags.emplace_back(option, std::move(copy));
  };
  track(app.add_flag("--no-depth-prior", args->no_depth_prior, "relative poses without the landmark depth prior"),
        [](const RunArgs& f, RunArgs& m) { m.no_depth_prior = f.no_depth_prior; });
  track(app.add_option("--window", r.group_window_m,
                       "matches grouped into one relative-pose problem per this much of swath a, m; 0 = one per match "
                       "(the paper); default 20")
            ->check(NonNegativeNumber()),
        [](const RunArgs& f, RunArgs& m) { m.relative.group_window_m = f.relative.group_window_m; });
  track(app.add_option("--max-matches", r.max_matches_per_problem, "matches per relative-pose problem, at most; default 40")
            ->check(PositiveNumber()),
        [](const RunArgs& f, RunArgs& m) { m.relative.max_matches_per_problem = f.relative.max_matches_per_problem; });
  track(app.add_option("--acceptance", r.acceptance,
                       "how relative poses become loop closures: consistency (tests against the DR and the pair's "
                       "other closures) or disagreement_reduction (the reference's 2x rule); default consistency")
            ->transform(CLI::CheckedTransformer(std::map<std::string, slam::ClosureAcceptance>{
                {"consistency", slam::ClosureAcceptance::kConsistency},
                {"disagreement_reduction", slam::ClosureAcceptance::kDisagreementReduction}})),
        [](const RunArgs& f, RunArgs& m) { m.relative.acceptance = f.relative.acceptance; });
  track(app.add_option("--min-reduction", r.min_disagreement_reduction,
                       "with --acceptance disagreement_reduction: a loop closure must shrink the landmark disagreement by more "
                       "than this factor; default 2")
            ->check(CLI::Range(1.0, 1e9)),
        [](const RunArgs& f, RunArgs& m) { m.relative.min_disagreement_reduction = f.relative.min_disagreement_reduction; });
  track(app.add_option("--accept-disagreement", r.accept_disagreement_m,
                       "... or leave it below this, m (0 = the reduction rule alone, as the reference); default 0.25")
            ->check(NonNegativeNumber()),
        [](const RunArgs& f, RunArgs& m) { m.relative.accept_disagreement_m = f.relative.accept_disagreement_m; });
  track(app.add_option("--sigma-range", r.sigma_range_m, "keypoint slant range sigma, m; default 0.1")->check(PositiveNumber()),
        [](const RunArgs& f, RunArgs& m) { m.relative.sigma_range_m = f.relative.sigma_range_m; });
  track(app.add_option("--odometry-fraction", g.odometry_translation_fraction,
                       "pose graph odometry translation sigma per step, fraction of the step; default 0.02")
            ->check(PositiveNumber()),
        [](const RunArgs& f, RunArgs& m) { m.graph.odometry_translation_fraction = f.graph.odometry_translation_fraction; });
  track(app.add_option("--closure-loss", g.closure_loss_scale,
                       "Cauchy loss scale on loop closures, sigmas (0 = no robust loss); default 2")
            ->check(NonNegativeNumber()),
        [](const RunArgs& f, RunArgs& m) { m.graph.closure_loss_scale = f.graph.closure_loss_scale; });
  app.add_option("--fixes", args->fixes,
                 "absolute position fixes (CSV time,latitude,longitude,sigma_m or time,easting,northing,sigma_m with "
                 "--crs; docs/formats.md), repeatable; default: the survey folder's fixes.csv if there is one")
      ->check(CLI::ExistingFile);
  app.add_flag("--no-fixes", args->no_fixes, "ignore the survey folder's fixes.csv");
  app.add_flag("--no-loop-closures", args->no_loop_closures,
               "no matching and no loop closures: the graph holds the odometry and the fixes only");
  app.add_flag("--batch", args->batch, "solve the pose graph once with everything, not swath by swath");
  app.add_option("--resolution", args->mosaic.resolution_m, "mosaic cell, m; default 0.25")->check(PositiveNumber());
  app.add_flag("!--no-mosaics", args->mosaics, "do not write the DR and SLAM mosaics");
  app.add_option("--threads", args->matching.threads, "worker threads, 0 = all cores; default 0")->check(NonNegativeNumber());
  app.add_option("--config", args->config, "YAML file of back-end options (sections matching, relative_pose, pose_graph; see --print-config)")
      ->check(CLI::ExistingFile);
  app.add_flag("--print-config", args->print_config, "print every config key with its value, unit and meaning, and exit");
  app.add_option("--out", args->out, "output folder (required unless --print-config)");
  return [args] {
    if (args->out.empty() && !args->print_config) throw InputError("", "--out", "an output folder is required");
    return RunRun(*args);
  };
}

}  // namespace sss::app
