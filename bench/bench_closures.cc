// Loop-closure benchmark (issue 11): for each seed, simulate the preset, run `sss-slam run`
// (no mosaics) with today's back end and with the reference configuration (the paper's 2x
// disagreement rule, no DR calibration, no graph or pair test, nearest-nadir depth prior), evaluate both
// against the truth, and print per seed the raw ATE and the observable ATE (after the best
// rotation + scale about the first ping) of DR and SLAM, the closures accepted, and the worst
// swath pair's across-track closure error (|median| = bias, RMS), the matching precision and the
// view-dependent displacement of correct matches seen from opposite sides; with --pairs also the
// per-pair table. Ends with the targets checked over all seeds.
//
// Usage: bench_closures SSS_SLAM_BINARY PRESET SEED [SEED...] [--pairs] [--no-reference] [--config FILE]
// --config: a `run --config` file for today's run (not the reference's), for before/after
// comparisons of an option, e.g. `matching: {min_corner_ratio: 0}` (the front end before the
// corner test).

#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "child_process.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The back end before issue 11, as options of today's binary.
constexpr const char* kReferenceConfig =
    "relative_pose:\n  acceptance: disagreement_reduction\n  depth_prior_interpolate: false\n"
    "pose_graph:\n  estimate_speed_scale: false\n  closure_gate_chi2: 0\n  pair_gate_max_median_m: 0\n";

struct Outcome {
  bool ok = false;
  double ate_dr = 0, ate_slam = 0, obs_dr = 0, obs_slam = 0;
  int accepted = 0, problems = 0;
  double worst_median = 0, worst_rms = 0;
  std::string worst_median_pair, worst_rms_pair;
  // Matches against the truth: precision, and the largest displacement along the look direction
  // of correct matches seen from opposite sides (median per ground-range band of >= 30 matches;
  // positive = each sonar sees the point nearer itself).
  double precision = 0, opposite_displacement = 0;
  json pairs;
  double run_s = 0;
};

Outcome RunAndEvaluate(const std::string& binary, const std::string& survey, const std::string& out,
                       const std::string& config) {
  Outcome o;
  std::vector<std::string> args = {binary, "run", survey, "--no-mosaics", "--out", out};
  if (!config.empty()) args.insert(args.end(), {"--config", config});
  const sss::bench::ChildMeasurement run = sss::bench::RunChild(args);
  if (run.exit_code != 0) return o;
  o.run_s = run.wall_s;
  if (sss::bench::RunChild({binary, "evaluate", out, "--no-report"}).exit_code != 0) return o;
  std::ifstream in(fs::path(out) / "metrics.json");
  const json m = json::parse(in);
  o.ate_dr = m["ate"]["dr"]["rmse_m"], o.ate_slam = m["ate"]["slam"]["rmse_m"];
  o.obs_dr = m["observable_ate"]["dr"]["rmse_m"], o.obs_slam = m["observable_ate"]["slam"]["rmse_m"];
  const json& q = m["closure_quality"];
  o.accepted = q["overall"]["accepted"], o.problems = q["overall"]["problems"];
  o.precision = m["match_quality"]["overall"]["precision"];
  for (const json& band : m["match_quality"]["view_geometry"]["by_geometry"]) {
    const double d = band["along_look_a_median_m"];
    if (band["opposite_sides"].get<bool>() && band["correct_matches"].get<int>() >= 30 &&
        std::abs(d) > std::abs(o.opposite_displacement))
      o.opposite_displacement = d;
  }
  o.pairs = q["pairs"];
  for (const json& p : q["pairs"]) {
    if (p["accepted"].get<int>() == 0) continue;
    const std::string name = std::to_string(p["swath_a"].get<int>()) + "-" + std::to_string(p["swath_b"].get<int>());
    const double median = std::abs(p["across"]["median_m"].get<double>()), rms = p["across"]["rms_m"].get<double>();
    if (median >= o.worst_median) o.worst_median = median, o.worst_median_pair = name;
    if (rms >= o.worst_rms) o.worst_rms = rms, o.worst_rms_pair = name;
  }
  o.ok = true;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> seeds;
  bool pairs = false, reference = true, usage_error = false;
  std::string now_config;
  for (int k = 3; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--pairs") pairs = true;
    else if (a == "--no-reference") reference = false;
    else if (a == "--config" && k + 1 < argc) now_config = argv[++k];
    else if (a.rfind("--", 0) == 0) usage_error = true;
    else seeds.push_back(a);
  }
  if (argc < 4 || seeds.empty() || usage_error) {
    std::fprintf(stderr, "usage: %s SSS_SLAM_BINARY PRESET SEED [SEED...] [--pairs] [--no-reference] [--config FILE]\n",
                 argv[0]);
    return 2;
  }
  if (!now_config.empty() && !fs::is_regular_file(now_config)) {
    std::fprintf(stderr, "%s: no such file (expected a `run --config` YAML file)\n", now_config.c_str());
    return 2;
  }
  const std::string binary = argv[1], preset = argv[2];
  const fs::path dir = fs::temp_directory_path() / ("sss-bench-closures-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string config = (dir / "reference.yaml").string();
  std::ofstream(config) << kReferenceConfig;
  setenv("SPDLOG_LEVEL", "warn", 1);
  std::printf("Loop closures on '%s': ATE = RMSE of the position error over all pings against the truth (m);\n"
              "observable = the same after removing the best rotation + scale about the first ping (what closures\n"
              "can see); worst pair = the largest |median| and RMS of the accepted closures' across-track error\n"
              "against the true relative pose of their two pings (m). 'ref' = the back end before issue 11.\n"
              "prec = correct matches; opp disp = the largest median displacement of correct matches seen from\n"
              "opposite sides, along the look direction, over ground-range bands (m; + = nearer each sonar).\n",
              preset.c_str());
  if (!now_config.empty()) std::printf("Today's runs use --config %s.\n", now_config.c_str());
  std::printf("  %-5s %7s %7s %6s | %7s %7s %6s | %9s %14s %14s | %7s %7s | %6s %8s | %6s\n", "seed", "ATE DR", "SLAM",
              "ratio", "obs DR", "SLAM", "ratio", "accepted", "worst |median|", "worst RMS", "ref ATE", "ref obs",
              "prec", "opp disp", "run s");
  int failures = 0, worse_raw = 0, worse_obs = 0, ran = 0;
  double max_median = 0, max_rms = 0, max_ratio = 0, max_obs_ratio = 0, sum_ratio = 0, sum_obs_ratio = 0;
  std::string pair_rows;
  for (const std::string& seed : seeds) {
    const std::string survey = (dir / ("survey-" + seed)).string();
    if (sss::bench::RunChild({binary, "simulate", "--preset", preset, "--seed", seed, "--no-previews", "--out", survey})
            .exit_code != 0) {
      std::printf("  %-5s simulate failed\n", seed.c_str());
      ++failures;
      continue;
    }
    const Outcome now = RunAndEvaluate(binary, survey, (dir / ("run-" + seed)).string(), now_config);
    const Outcome ref = reference ? RunAndEvaluate(binary, survey, (dir / ("ref-" + seed)).string(), config) : Outcome{};
    if (!now.ok || (reference && !ref.ok)) {
      std::printf("  %-5s run or evaluate failed\n", seed.c_str());
      ++failures;
      continue;
    }
    ++ran;
    const double ratio = now.ate_slam / now.ate_dr, obs_ratio = now.obs_slam / now.obs_dr;
    std::printf("  %-5s %7.2f %7.2f %6.2f | %7.2f %7.2f %6.2f | %4d/%-4d %7.2f (%-4s) %7.2f (%-4s) | %7s %7s | %5.1f%% "
                "%+8.2f | %6.1f\n",
                seed.c_str(), now.ate_dr, now.ate_slam, ratio, now.obs_dr, now.obs_slam, obs_ratio, now.accepted,
                now.problems, now.worst_median, now.worst_median_pair.c_str(), now.worst_rms,
                now.worst_rms_pair.c_str(), reference ? std::to_string(ref.ate_slam).substr(0, 4).c_str() : "-",
                reference ? std::to_string(ref.obs_slam).substr(0, 4).c_str() : "-", 100.0 * now.precision,
                now.opposite_displacement, now.run_s);
    worse_raw += now.ate_slam > now.ate_dr;
    worse_obs += now.obs_slam > now.obs_dr;
    max_median = std::max(max_median, now.worst_median);
    max_rms = std::max(max_rms, now.worst_rms);
    max_ratio = std::max(max_ratio, ratio);
    max_obs_ratio = std::max(max_obs_ratio, obs_ratio);
    sum_ratio += ratio;
    sum_obs_ratio += obs_ratio;
    if (pairs)
      for (const json& p : now.pairs) {
        char row[512];
        std::snprintf(row, sizeof row,
                      "  %-5s %d-%d %5d/%-5d %+8.3f %7.3f %+8.3f %7.3f %+9.5f %8.5f  %s\n", seed.c_str(),
                      p["swath_a"].get<int>(), p["swath_b"].get<int>(), p["accepted"].get<int>(),
                      p["problems"].get<int>(), p["across"]["median_m"].get<double>(),
                      p["across"]["rms_m"].get<double>(), p["along"]["median_m"].get<double>(),
                      p["along"]["rms_m"].get<double>(), p["yaw"]["median_rad"].get<double>(),
                      p["yaw"]["rms_rad"].get<double>(), p["rejected"].dump().c_str());
        pair_rows += row;
      }
  }
  if (pairs && !pair_rows.empty())
    std::printf("\n  per pair (accepted closures against the truth):\n  %-5s %-3s %11s %8s %7s %8s %7s %9s %8s  %s\n%s",
                "seed", "pair", "acc/problems", "across", "RMS", "along", "RMS", "yaw", "RMS", "rejected (why)",
                pair_rows.c_str());
  if (ran > 0) {
    std::printf("\n  over %d seeds: SLAM/DR raw ATE mean %.2f max %.2f; observable mean %.2f max %.2f; SLAM worse "
                "than DR on %d (raw) and %d (observable) seeds;\n  worst pair: |median across| %.3f m (target <= "
                "0.15), RMS across %.3f m (target <= 0.3)\n",
                ran, sum_ratio / ran, max_ratio, sum_obs_ratio / ran, max_obs_ratio, worse_raw, worse_obs, max_median,
                max_rms);
  }
  std::printf("\n");
  fs::remove_all(dir);
  return failures == 0 ? 0 : 1;
}
