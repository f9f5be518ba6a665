// sss-slam run INPUT --out DIR: every stage from the raw survey to a corrected trajectory —
// canonical images, keypoints and matches, two-ping relative poses (loop closures), the pose
// graph — and the DR and SLAM mosaics.

#include <algorithm>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "commands.h"
#include "front_end_args.h"
#include "geotiff_args.h"
#include "progress.h"
#include "survey_input.h"
#include "sss/core/error.h"
#include "sss/pipeline/run.h"
#include "sss/pipeline/run_config.h"

namespace sss::app {
namespace {

struct RunArgs {
  SurveyInputArgs input;
  pipeline::RunOptions options;  // the flags bind to it directly
  bool no_depth_prior = false;
  bool batch = false;
  std::vector<std::string> fixes;  // fixes files; none = the survey folder's fixes.csv if any
  bool no_fixes = false;
  bool no_loop_closures = false;
  std::string config;
  bool print_config = false;
  // Flags that override the config file when given: the option and how to copy its value.
  std::vector<std::pair<CLI::Option*, std::function<void(const RunArgs&, RunArgs&)>>> given_flags;
  std::string out;
};

constexpr double kDegPerRad = 180.0 / std::numbers::pi;

void PrintSummary(const pipeline::RunResult& r) {
  const Survey& survey = *r.survey;
  const slam::ClosureReport& cr = r.closures.report;
  const slam::PoseGraphReport& g = r.graph.report;
  if (!r.options.loop_closures)
    std::printf("run: %zu swaths, %d pings; matching and loop closures skipped (--no-loop-closures)\n",
                survey.swaths.size(), survey.NumPings());
  else
    std::printf("run: %zu swaths, %d pings, %zu overlapping pairs, %zu %s, %d of %d relative poses accepted as loop "
                "closures\n",
                survey.swaths.size(), survey.NumPings(), r.match.matched.overlapping_pairs.size(), r.match.matches.size(),
                r.options.oracle ? "oracle correspondences" : "matches", cr.accepted, cr.problems);
  if (!r.fixes.files.empty()) {
    std::map<slam::FixOutcome, int> count;
    for (const slam::FixOutcome o : g.fix_outcomes) ++count[o];
    std::printf("  position fixes: %d used, %d rejected as outliers, %d outside the time span, %d in gaps%s\n",
                count[slam::FixOutcome::kUsed], count[slam::FixOutcome::kRejected],
                count[slam::FixOutcome::kOutsideSpan], count[slam::FixOutcome::kInGap],
                g.heading_bias_estimated ? fmt::format("; INS heading bias {:+.3f} deg +- {:.3f} deg",
                                                       g.heading_bias_rad * kDegPerRad, g.heading_bias_sigma_rad * kDegPerRad)
                                               .c_str()
                                         : "");
  }
  if (const std::string speed_scale = slam::DescribeSpeedScale(g); !speed_scale.empty())
    std::printf("  %s\n", speed_scale.c_str());
  std::printf("  wrote %s/: trajectory_dr.csv, trajectory_slam.csv, trajectory_slam_all.csv, matches.csv, loop_closures.csv, %s%s%srun.json\n",
              r.out.c_str(), r.fixes.files.empty() ? "" : "fix_residuals.csv, ",
              survey.origin ? "trajectories.geojson, loop_closures.geojson, run.gpkg (WGS 84), " : "",
              r.options.mosaics ? "mosaic_{dr,slam}.{png,tif}, " : "");
  if (r.every_ping)
    std::printf("  trajectory_slam_all.csv: %zu pings, %d in the graph, %d turn or gap pings corrected between them, %d "
                "held at the ends; largest step between pings %.2f m (recorded %.2f m)\n",
                r.every_ping->nav.size(), r.every_ping->in_graph, r.every_ping->interpolated, r.every_ping->held,
                slam::MaxHorizontalStep(r.every_ping->nav), slam::MaxHorizontalStep(r.recorded_every_ping));
  if (!r.graph.why_unchanged.empty()) std::printf("  trajectory unchanged (= DR): %s\n", r.graph.why_unchanged.c_str());
  if (r.ate_dr)
    std::printf("  ATE against truth: DR %.2f m -> SLAM %.2f m (%+.0f %%)\n", r.ate_dr->rmse_m, r.ate_slam->rmse_m,
                100.0 * (r.ate_slam->rmse_m - r.ate_dr->rmse_m) / std::max(r.ate_dr->rmse_m, 1e-12));
  if (r.options.mosaics && r.mosaic_slam->pairs > 0)
    std::printf("  mosaic consistency: DR %.3f -> SLAM %.3f (%d pairs)\n", r.mosaic_dr->mean_ncc, r.mosaic_slam->mean_ncc,
                r.mosaic_slam->pairs);
  else if (r.options.mosaics)
    std::printf("  mosaic consistency: not scored (no overlapping swaths)\n");
  PrintNotes(r.notes);
  std::printf("  time: %.1f s, peak memory %.0f MiB%s\n", r.seconds, pipeline::PeakRssMib(),
              r.canonical_on_disk_mib > 0.0
                  ? fmt::format(" (canonical images held on disk: {:.0f} MiB)", r.canonical_on_disk_mib).c_str()
                  : "");
}

int RunRun(RunArgs args) {
  // The config file applies on top of the defaults; flags given on the command line override it.
  const pipeline::RunConfigTargets targets{&args.options.matching, &args.options.relative, &args.options.graph};
  if (!args.config.empty()) {
    RunArgs merged = args;
    merged.options.matching.features = {};
    merged.options.matching.matching = {};
    merged.options.relative = {};
    merged.options.graph = {};
    pipeline::ApplyRunConfig(args.config, {&merged.options.matching, &merged.options.relative, &merged.options.graph});
    for (const auto& [given, copy] : args.given_flags)
      if (given->count() > 0) copy(args, merged);
    args = merged;
  }
  if (args.print_config) {
    std::printf("%s", pipeline::RunConfigYaml(targets).c_str());
    return 0;
  }
  if (args.no_depth_prior) args.options.relative.depth_prior = false;
  if (args.batch) args.options.graph.incremental = false;
  pipeline::RunRequest request;
  request.source = args.input;
  request.fix_files = args.no_fixes ? std::vector<std::string>{} : args.fixes;
  request.folder_fixes = !args.no_fixes;
  request.out = args.out;
  request.options = args.options;
  request.options.loop_closures = !args.no_loop_closures;

  Progress progress;
  pipeline::RunCallbacks callbacks;
  callbacks.progress = [&progress](const std::string& stage, double fraction) { progress.Update(stage, fraction); };
  callbacks.stage_done = [](const pipeline::StageTiming& t) {
    std::string parts;
    for (const auto& [part, seconds] : t.parts) parts += fmt::format("{}{} {:.1f} s", parts.empty() ? "" : ", ", part, seconds);
    spdlog::info("{}: {} ({:.1f} s{}, peak memory {:.0f} MiB)", t.name, t.summary, t.seconds,
                 parts.empty() ? "" : ": " + parts, t.peak_rss_mib);
  };
  const pipeline::RunResult result = pipeline::Run(request, callbacks);
  progress.Done();
  PrintSummary(result);
  return 0;
}

}  // namespace

CommandRunner RegisterRun(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  // Required unless --print-config (checked below).
  AddSurveyInputOptions(app, args->input)->required(false);
  AddFrontEndOptions(app, args->options.front_end);
  slam::RelativePoseOptions& r = args->options.relative;
  slam::PoseGraphOptions& g = args->options.graph;
  app.add_flag("--oracle", args->options.oracle,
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
        [](const RunArgs& f, RunArgs& m) { m.options.relative.group_window_m = f.options.relative.group_window_m; });
  track(app.add_option("--max-matches", r.max_matches_per_problem, "matches per relative-pose problem, at most; default 40")
            ->check(PositiveNumber()),
        [](const RunArgs& f, RunArgs& m) { m.options.relative.max_matches_per_problem = f.options.relative.max_matches_per_problem; });
  track(app.add_option("--acceptance", r.acceptance,
                       "how relative poses become loop closures: consistency (tests against the DR and the pair's "
                       "other closures) or disagreement_reduction (the reference's 2x rule); default consistency")
            ->transform(CLI::CheckedTransformer(std::map<std::string, slam::ClosureAcceptance>{
                {"consistency", slam::ClosureAcceptance::kConsistency},
                {"disagreement_reduction", slam::ClosureAcceptance::kDisagreementReduction}})),
        [](const RunArgs& f, RunArgs& m) { m.options.relative.acceptance = f.options.relative.acceptance; });
  track(app.add_option("--min-reduction", r.min_disagreement_reduction,
                       "with --acceptance disagreement_reduction: a loop closure must shrink the landmark disagreement by more "
                       "than this factor; default 2")
            ->check(CLI::Range(1.0, 1e9)),
        [](const RunArgs& f, RunArgs& m) { m.options.relative.min_disagreement_reduction = f.options.relative.min_disagreement_reduction; });
  track(app.add_option("--accept-disagreement", r.accept_disagreement_m,
                       "... or leave it below this, m (0 = the reduction rule alone, as the reference); default 0.25")
            ->check(NonNegativeNumber()),
        [](const RunArgs& f, RunArgs& m) { m.options.relative.accept_disagreement_m = f.options.relative.accept_disagreement_m; });
  track(app.add_option("--sigma-range", r.sigma_range_m, "keypoint slant range sigma, m; default 0.1")->check(PositiveNumber()),
        [](const RunArgs& f, RunArgs& m) { m.options.relative.sigma_range_m = f.options.relative.sigma_range_m; });
  track(app.add_option("--odometry-fraction", g.odometry_translation_fraction,
                       "pose graph odometry translation sigma per step, fraction of the step; default 0.02")
            ->check(PositiveNumber()),
        [](const RunArgs& f, RunArgs& m) { m.options.graph.odometry_translation_fraction = f.options.graph.odometry_translation_fraction; });
  track(app.add_option("--closure-loss", g.closure_loss_scale,
                       "Cauchy loss scale on loop closures, sigmas (0 = no robust loss); default 2")
            ->check(NonNegativeNumber()),
        [](const RunArgs& f, RunArgs& m) { m.options.graph.closure_loss_scale = f.options.graph.closure_loss_scale; });
  app.add_option("--fixes", args->fixes,
                 "absolute position fixes (CSV time,latitude,longitude,sigma_m or time,easting,northing,sigma_m with "
                 "--crs; docs/formats.md), repeatable; default: the survey folder's fixes.csv if there is one")
      ->check(CLI::ExistingFile);
  app.add_flag("--no-fixes", args->no_fixes, "ignore the survey folder's fixes.csv");
  app.add_flag("--no-loop-closures", args->no_loop_closures,
               "no matching and no loop closures: the graph holds the odometry and the fixes only");
  app.add_flag("--batch", args->batch, "solve the pose graph once with everything, not swath by swath");
  app.add_option("--resolution", args->options.mosaic.resolution_m, "mosaic cell, m; default 0.25")->check(PositiveNumber());
  app.add_flag("!--no-mosaics", args->options.mosaics, "do not write the DR and SLAM mosaics");
  AddGeoTiffOptions(app, args->options.geotiff);
  app.add_option("--threads", args->options.threads, "worker threads, 0 = all cores; default 0")->check(NonNegativeNumber());
  app.add_option("--canonical-memory", args->options.canonical_memory_mib,
                 "when the canonical images of all swaths would take more, they are held on disk (in $TMPDIR) "
                 "between matching and mosaics, MiB; 0 = always; default 1024")
      ->check(NonNegativeNumber());
  app.add_option("--mosaic-memory", args->options.mosaic.band_memory_mib,
                 "with the canonical images on disk the mosaics are drawn band by band and written as they go: "
                 "the memory of a band's accumulators, MiB; 0 = the smallest bands (1 m high); default 64")
      ->check(NonNegativeNumber());
  app.add_option("--config", args->config, "YAML file of back-end options (sections matching, relative_pose, pose_graph; see --print-config)")
      ->check(CLI::ExistingFile);
  app.add_flag("--print-config", args->print_config, "print every config key with its value, unit and meaning, and exit");
  app.add_option("--out", args->out, "output folder (required unless --print-config)");
  return [args] {
    if (args->input.input.empty() && !args->print_config)
      throw InputError("", "input", "a survey folder, or an XTF or JSF recording, is required");
    if (args->out.empty() && !args->print_config) throw InputError("", "--out", "an output folder is required");
    BoundLibraryThreads(args->options.threads);
    return RunRun(*args);
  };
}

}  // namespace sss::app
