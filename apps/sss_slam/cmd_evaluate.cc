// sss-slam evaluate RUN_DIR: the measurements of paper Sec. 5 for a run's DR and SLAM
// trajectories side by side — ATE and RPE against the truth or a reference trajectory, landmark
// consistency of the oracle or annotated correspondences, match quality, landmark depth error
// with and without the depth prior — plus what needs no
// truth (mosaic consistency, counts, timings from run.json). Writes RUN_DIR/metrics.json and
// RUN_DIR/report.html; says which metrics it skipped and why.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "sss/core/error.h"
#include "sss/eval/evaluate_run.h"
#include "sss/report/evaluation_report.h"
#include "sss/eval/closure_error.h"
#include "sss/eval/landmark_consistency.h"
#include "sss/eval/landmark_depth.h"
#include "sss/eval/run_checks.h"
#include "sss/eval/trajectory_metrics.h"
#include "sss/image/downsample.h"
#include "sss/io/atomic_file.h"
#include "sss/io/matches_csv.h"
#include "sss/io/reference_layout.h"
#include "sss/io/trajectory_csv.h"
#include "sss/match/evaluate.h"
#include "sss/slam/relative_pose.h"

namespace sss::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct EvaluateArgs {
  std::string run_dir;
  eval::EvaluateOptions options;
  std::string plotly;  // plotly.min.js; default: $SSS_PLOTLY_JS, then the one found at build time
  bool report = true;
};

int RunEvaluate(const EvaluateArgs& args) {
  const fs::path run_dir(args.run_dir);
  const eval::RunEvaluation e = eval::EvaluateRun(run_dir, args.options);
  const json& metrics = e.metrics;
  const json& skipped = metrics["skipped"];
  const json& run = metrics;  // run.json's sections are carried in metrics
  io::WriteFileAtomically(run_dir / "metrics.json", metrics.dump(1) + "\n");
  std::string report_note;
  if (args.report) report_note = report::WriteEvaluationReport(run_dir, metrics, e.reference, e.dr, e.slam, args.plotly);

  std::printf("evaluate: %s\n", args.run_dir.c_str());
  for (const json& w : metrics["warnings"]) std::printf("  warning: %s\n", w["text"].get<std::string>().c_str());
  if (e.ate_dr)
    std::printf("  ATE (%s): DR %.2f m -> SLAM %.2f m RMSE (max %.2f -> %.2f m)\n", e.reference_label.c_str(),
                e.ate_dr->error_m.rmse, e.ate_slam->error_m.rmse, e.ate_dr->error_m.max, e.ate_slam->error_m.max);
  if (metrics.contains("observable_ate"))
    std::printf("  observable ATE (after the best rotation + scale about the first ping): DR %.2f m -> SLAM %.2f m\n",
                metrics["observable_ate"]["dr"]["rmse_m"].get<double>(),
                metrics["observable_ate"]["slam"]["rmse_m"].get<double>());
  if (metrics.contains("closure_quality")) {
    const json& o = metrics["closure_quality"]["overall"];
    std::printf("  loop closures vs truth: %d of %d accepted; across-track error median %+.3f m, RMS %.3f m; along "
                "median %+.3f m, RMS %.3f m\n",
                o["accepted"].get<int>(), o["problems"].get<int>(), o["across"]["median_m"].get<double>(),
                o["across"]["rms_m"].get<double>(), o["along"]["median_m"].get<double>(),
                o["along"]["rms_m"].get<double>());
    std::string per_pair;
    for (const json& p : metrics["closure_quality"]["pairs"])
      per_pair += fmt::format(" {}-{}:{:+.2f}/{:.2f}", p["swath_a"].get<int>(), p["swath_b"].get<int>(),
                              p["across"]["median_m"].get<double>(), p["across"]["rms_m"].get<double>());
    std::printf("  across-track closure error per pair (median/RMS, m):%s\n", per_pair.c_str());
  }
  if (metrics.contains("rpe"))
    std::printf("  RPE per %.0f m: DR %.2f m -> SLAM %.2f m (mean)\n", args.options.rpe.segment_length_m,
                metrics["rpe"]["dr"]["translation"]["mean_m"].get<double>(),
                metrics["rpe"]["slam"]["translation"]["mean_m"].get<double>());
  if (!e.consistency.empty())
    std::printf("  landmark consistency (%zu correspondences): DR %.2f m -> SLAM %.2f m (mean)\n",
                e.correspondences, e.consistency.at("dr").overall.distance_m.mean,
                e.consistency.at("slam").overall.distance_m.mean);
  if (metrics.contains("match_quality")) {
    std::string per_pair;
    for (const json& p : metrics["match_quality"]["pairs"])
      per_pair += fmt::format(" {}-{}:{}", p["swath_a"].get<int>(), p["swath_b"].get<int>(), p["matches"].get<int>());
    std::printf("  matches per pair:%s (precision %.2f %%)\n", per_pair.c_str(),
                100.0 * metrics["match_quality"]["overall"]["precision"].get<double>());
  }
  if (metrics.contains("landmark_depth_error")) {
    const json& d = metrics["landmark_depth_error"];
    std::printf("  landmark depth error (mean |depth - seabed|): with the depth prior %.2f m (%d landmarks), "
                "without %.2f m (%d)\n",
                d["with_prior"]["absolute"]["mean_m"].get<double>(), d["with_prior"]["absolute"]["count"].get<int>(),
                d["without_prior"]["absolute"]["mean_m"].get<double>(),
                d["without_prior"]["absolute"]["count"].get<int>());
  }
  if (run.contains("mosaic_consistency") && run["mosaic_consistency"].value("pairs", 0) > 0)
    std::printf("  mosaic consistency: DR %.3f -> SLAM %.3f\n", run["mosaic_consistency"]["dr"].get<double>(),
                run["mosaic_consistency"]["slam"].get<double>());
  else if (run.contains("mosaic_consistency"))
    std::printf("  mosaic consistency: not scored (no overlapping swaths)\n");
  for (const json& s : skipped)
    std::printf("  skipped %s: %s\n", s["metric"].get<std::string>().c_str(), s["reason"].get<std::string>().c_str());
  std::printf("  wrote %s\n", (run_dir / "metrics.json").string().c_str());
  if (args.report) std::printf("  %s\n", report_note.c_str());
  return 0;
}

}  // namespace

CommandRunner RegisterEvaluate(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  app.add_option("run_dir", args->run_dir, "an output folder of 'sss-slam run'")->required()->check(CLI::ExistingDirectory);
  app.add_option("--truth", args->options.truth,
                 "survey folder with truth/ (trajectory, correspondences, bathymetry); default: the run's input "
                 "(run.json)");
  app.add_option("--reference", args->options.reference, "trajectory CSV to measure ATE and RPE against; default: the truth")
      ->check(CLI::ExistingFile);
  app.add_option("--annotations", args->options.annotations,
                 "annotations.csv of hand-made correspondences for the landmark consistency; default: the survey's "
                 "annotations.csv, else its oracle correspondences")
      ->check(CLI::ExistingFile);
  app.add_option("--segment", args->options.rpe.segment_length_m, "RPE segment length travelled, m; default 100")
      ->check(PositiveNumber());
  app.add_option("--correct-distance", args->options.match.correct_distance_m,
                 "a match is correct when its two seabed points are this close, m; default 1")
      ->check(PositiveNumber());
  app.add_option("--plotly", args->plotly,
                 "plotly.min.js embedded in report.html; default: $SSS_PLOTLY_JS, else the one scripts/setup "
                 "installed (found at build time)")
      ->check(CLI::ExistingFile);
  app.add_flag("!--no-report", args->report, "write metrics.json only");
  return [args] { return RunEvaluate(*args); };
}

}  // namespace sss::app
