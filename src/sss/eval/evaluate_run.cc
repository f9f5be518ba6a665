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

#include "sss/eval/evaluate_run.h"

#include "sss/core/error.h"
#include "sss/core/statistics.h"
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
#include "sss/input/survey_source.h"
#include "sss/slam/loop_closures_csv.h"
#include "sss/slam/relative_pose.h"

namespace sss::eval {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;


// Numbers rounded for a compact file (to 0.1 mm by default; 1e-6 rad for angles).
double Round(double value, double unit = 1e-4) {
  const double per_unit = std::round(1.0 / unit);  // dividing by an integer keeps the shortest decimal form
  return std::round(value * per_unit) / per_unit;
}

json StatsJson(const ErrorStats& s, const std::string& unit = "m") {
  const double u = unit == "rad" ? 1e-6 : 1e-4;
  return {{"count", s.count}, {"rmse_" + unit, Round(s.rmse, u)}, {"mean_" + unit, Round(s.mean, u)},
          {"median_" + unit, Round(s.median, u)}, {"max_" + unit, Round(s.max, u)}};
}

json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "", "missing file (is this a 'sss-slam run' output folder?)");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(path.string(), "", std::string("expected JSON: ") + e.what());
  }
}

std::vector<Trajectory> ReadRunTrajectory(const fs::path& path) { return io::ReadTrajectoryCsv(path); }

// The survey the run read (its sonar, bathymetry, truth), downsampled as the run's was.
std::optional<Survey> LoadRunSurvey(const EvaluateOptions& args, const json& run, std::string* path,
                                    std::string* why_not) {
  if (!args.truth.empty()) {
    *path = args.truth;
  } else {
    for (const char* key : {"input", "input_absolute"}) {
      if (!run.contains(key) || !run[key].is_string()) continue;
      const std::string candidate = run[key].get<std::string>();
      if (fs::exists(candidate)) {
        *path = candidate;
        break;
      }
    }
    if (path->empty()) {
      *why_not = fmt::format("the run's survey ('{}' in run.json) is not found; give --truth SURVEY",
                             run.value("input", std::string()));
      return std::nullopt;
    }
  }
  if (!fs::exists(*path)) throw InputError(*path, "--truth", "no such survey folder");
  input::SurveySource input;
  input.input = *path;
  input.bins_per_side = run.value("bins_per_side", 1301);
  std::vector<std::string> notes;
  return input::LoadSurvey(input, &notes);
}

void CheckTrajectoryShape(const std::vector<Trajectory>& trajectory, const std::vector<Trajectory>& reference,
                          const std::string& file, const std::string& what) {
  try {
    CheckSameShape(trajectory, reference);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, "", fmt::format("{} does not fit the run: {}", what, e.what()));
  }
}

json AteJson(const AbsoluteTrajectoryError& ate) {
  json j = StatsJson(ate.error_m);
  j["horizontal_rmse_m"] = Round(ate.horizontal_rmse_m);
  j["vertical_rmse_m"] = Round(ate.vertical_rmse_m);
  j["end_m"] = Round(ate.end_m);
  return j;
}

json RpeJson(const RelativePoseError& rpe) {
  return {{"translation", StatsJson(rpe.translation_m)},
          {"rotation", StatsJson(rpe.rotation_rad, "rad")},
          {"mean_percent", Round(rpe.mean_percent)}};
}

json ConsistencyJson(const LandmarkConsistency& c) {
  json pairs = json::array();
  for (const PairLandmarkConsistency& p : c.pairs)
    pairs.push_back({{"swath_a", p.swath_a}, {"swath_b", p.swath_b}, {"correspondences", p.correspondences},
                     {"distance", StatsJson(p.distance_m)}});
  return {{"overall", {{"correspondences", c.overall.correspondences}, {"distance", StatsJson(c.overall.distance_m)}}},
          {"pairs", pairs}};
}

// Merges per-trajectory consistency results into one row per pair: {"swath_a", "swath_b",
// "correspondences", "dr": stats, "slam": stats, ["reference": stats]}.
json ConsistencyPairsSideBySide(const std::map<std::string, LandmarkConsistency>& by_trajectory) {
  std::map<std::pair<int, int>, json> rows;
  for (const auto& [name, c] : by_trajectory)
    for (const PairLandmarkConsistency& p : c.pairs) {
      json& row = rows[{p.swath_a, p.swath_b}];
      row["swath_a"] = p.swath_a;
      row["swath_b"] = p.swath_b;
      row["correspondences"] = p.correspondences;
      row[name] = StatsJson(p.distance_m);
    }
  json out = json::array();
  for (auto& [pair, row] : rows) out.push_back(row);
  return out;
}

json MatchQualityJson(const std::vector<match::MatchQuality>& quality) {
  json pairs = json::array();
  int matches = 0, correct = 0;
  for (const match::MatchQuality& q : quality) {
    pairs.push_back({{"swath_a", q.swath_a}, {"swath_b", q.swath_b}, {"matches", q.matches}, {"correct", q.correct},
                     {"precision", Round(q.precision)}, {"epe_u_median_pings", Round(q.epe_u_median)},
                     {"epe_v_median_bins", Round(q.epe_v_median)}, {"epe_u_mean_pings", Round(q.epe_u_mean)},
                     {"epe_v_mean_bins", Round(q.epe_v_mean)},
                     {"displacement_along_median_m", Round(q.displacement_along_median_m)},
                     {"displacement_across_median_m", Round(q.displacement_across_median_m)}});
    matches += q.matches;
    correct += q.correct;
  }
  return {{"pairs", pairs},
          {"overall", {{"matches", matches}, {"correct", correct},
                       {"precision", Round(matches > 0 ? static_cast<double>(correct) / matches : 0.0)}}}};
}

// The correct matches' displacement along a's look direction (match::MatchError), by viewing
// geometry (seen from opposite sides or the same side) and mean ground range, in `bins` bands of
// max_range_m / bins; and, per match, every field as a column (for plots and scripts).
json MatchViewGeometryJson(const std::vector<match::MatchError>& errors, double max_range_m, int bins = 5) {
  json rows = json::array();
  const double band = max_range_m / bins;
  for (const bool opposite : {true, false})
    for (int k = 0; k < bins; ++k) {
      std::vector<double> look;
      for (const match::MatchError& e : errors) {
        const double range = 0.5 * (e.ground_range_a_m + e.ground_range_b_m);
        if (!e.correct || e.opposite_sides != opposite || range < k * band || range >= (k + 1) * band) continue;
        look.push_back(e.along_look_a_m);
      }
      if (look.empty()) continue;
      rows.push_back({{"opposite_sides", opposite}, {"ground_range_from_m", Round(k * band)},
                      {"ground_range_to_m", Round((k + 1) * band)}, {"correct_matches", look.size()},
                      {"along_look_a_median_m", Round(Median(look))}});
    }
  json columns = {{"cast", json::array()}, {"correct", json::array()}, {"along_m", json::array()},
                  {"across_m", json::array()}, {"along_look_a_m", json::array()},
                  {"ground_range_a_m", json::array()}, {"ground_range_b_m", json::array()},
                  {"opposite_sides", json::array()}};
  for (const match::MatchError& e : errors) {
    columns["cast"].push_back(e.cast ? 1 : 0);
    columns["correct"].push_back(e.correct ? 1 : 0);
    columns["along_m"].push_back(Round(e.along_m, 1e-3));
    columns["across_m"].push_back(Round(e.across_m, 1e-3));
    columns["along_look_a_m"].push_back(Round(e.along_look_a_m, 1e-3));
    columns["ground_range_a_m"].push_back(Round(e.ground_range_a_m, 1e-2));
    columns["ground_range_b_m"].push_back(Round(e.ground_range_b_m, 1e-2));
    columns["opposite_sides"].push_back(e.opposite_sides ? 1 : 0);
  }
  return {{"by_geometry", rows}, {"per_match", columns}};
}

json SignedJson(const SignedErrorStats& s, const std::string& unit) {
  const double u = unit == "rad" ? 1e-6 : 1e-4;
  return {{"count", s.count}, {"median_" + unit, Round(s.median, u)}, {"rms_" + unit, Round(s.rms, u)},
          {"median_abs_normalized", Round(s.median_abs_normalized, 1e-3)}};
}

json PairClosureJson(const PairClosureQuality& q) {
  json j = {{"problems", q.problems}, {"accepted", q.accepted}, {"rejected", json(q.rejected)},
            {"along", SignedJson(q.along_m, "m")}, {"across", SignedJson(q.across_m, "m")},
            {"yaw", SignedJson(q.yaw_rad, "rad")}};
  if (q.swath_a >= 0) j["swath_a"] = q.swath_a, j["swath_b"] = q.swath_b;
  return j;
}

// Every problem's normalised residual against DR and SLAM; per swath pair, over the accepted
// closures: count, median before and after, the largest after, and how many are not satisfied.
json ClosureResidualsJson(const std::vector<ClosureResidual>& residuals) {
  const RunCheckOptions checks;
  json rows = {{"swath_a", json::array()}, {"swath_b", json::array()}, {"ping_a", json::array()},
               {"ping_b", json::array()}, {"status", json::array()}, {"before", json::array()}, {"after", json::array()}};
  std::map<std::pair<int, int>, std::pair<std::vector<double>, std::vector<double>>> of_pair;
  for (const ClosureResidual& r : residuals) {
    rows["swath_a"].push_back(r.swath_a);
    rows["swath_b"].push_back(r.swath_b);
    rows["ping_a"].push_back(r.ping_a);
    rows["ping_b"].push_back(r.ping_b);
    rows["status"].push_back(slam::OutcomeName(r.outcome));
    rows["before"].push_back(Round(r.before, 1e-3));
    rows["after"].push_back(Round(r.after, 1e-3));
    if (r.outcome != slam::ProblemOutcome::kAccepted) continue;
    auto& [before, after] = of_pair[{r.swath_a, r.swath_b}];
    before.push_back(r.before);
    after.push_back(r.after);
  }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  json pairs = json::array();
  for (const auto& [pair, values] : of_pair) {
    const auto& [before, after] = values;
    pairs.push_back({{"swath_a", pair.first},
                     {"swath_b", pair.second},
                     {"accepted", before.size()},
                     {"median_before", Round(median(before), 1e-3)},
                     {"median_after", Round(median(after), 1e-3)},
                     {"max_after", Round(*std::max_element(after.begin(), after.end()), 1e-3)},
                     {"not_satisfied", std::count_if(after.begin(), after.end(),
                                                     [&](double a) { return a > checks.max_residual_after; })}});
  }
  return {{"closures", rows}, {"pairs", pairs}, {"threshold", checks.max_residual_after}};
}

// Every relative-pose problem of the run against the true relative pose of its two pings.
json ClosureQualityJson(const std::vector<slam::LoopClosure>& problems, const std::vector<Trajectory>& truth,
                        const std::string& file) {
  std::vector<ClosureError> errors;
  json rows = {{"swath_a", json::array()}, {"swath_b", json::array()}, {"ping_a", json::array()},
               {"status", json::array()}, {"along_m", json::array()}, {"across_m", json::array()},
               {"yaw_rad", json::array()}, {"sigma_across_m", json::array()}};
  for (const slam::LoopClosure& c : problems) {
    try {
      errors.push_back(MeasureClosureError(c, truth));
    } catch (const std::invalid_argument& e) {
      throw InputError(file, "", std::string(e.what()) + " (does it belong to this run?)");
    }
    const ClosureError& e = errors.back();
    rows["swath_a"].push_back(e.swath_a);
    rows["swath_b"].push_back(e.swath_b);
    rows["ping_a"].push_back(e.ping_a);
    rows["status"].push_back(slam::OutcomeName(e.outcome));
    rows["along_m"].push_back(Round(e.along_m, 1e-3));
    rows["across_m"].push_back(Round(e.across_m, 1e-3));
    rows["yaw_rad"].push_back(Round(e.yaw_rad, 1e-5));
    rows["sigma_across_m"].push_back(Round(e.sigma_across_m, 1e-3));
  }
  const ClosureQuality q = SummarizeClosureErrors(errors);
  json pairs = json::array();
  for (const PairClosureQuality& p : q.pairs) pairs.push_back(PairClosureJson(p));
  return {{"pairs", pairs}, {"overall", PairClosureJson(q.overall)}, {"closures", rows}};
}

// The relative-pose options the run used (run.json "config"; the rest at their defaults).
slam::RelativePoseOptions RelativePoseOptionsOfRun(const json& run) {
  slam::RelativePoseOptions o;
  const json config = run.value("config", json::object());
  // Older runs store fewer of them: the rest stay at their defaults.
  slam::VisitStoredOptions(o, [&](const char* name, auto& value) { value = config.value(name, value); });
  if (config.value("acceptance", std::string("consistency")) == "disagreement_reduction")
    o.acceptance = slam::ClosureAcceptance::kDisagreementReduction;
  if (const std::string e = o.Check(); !e.empty()) throw InputError("run.json", "config", e);
  return o;
}

}  // namespace

RunEvaluation EvaluateRun(const fs::path& run_dir, const EvaluateOptions& args) {
  if (const std::string e = args.rpe.Check(); !e.empty()) throw InputError("", "--segment", e);
  const json run = ReadJson(run_dir / "run.json");
  RunEvaluation out;
  const std::vector<Trajectory> dr = ReadRunTrajectory(run_dir / "trajectory_dr.csv");
  const std::vector<Trajectory> slam = ReadRunTrajectory(run_dir / "trajectory_slam.csv");
  CheckTrajectoryShape(slam, dr, (run_dir / "trajectory_slam.csv").string(), "the SLAM trajectory");
  const std::vector<PixelMatch> matches = io::ReadMatchesCsv(run_dir / "matches.csv", static_cast<int>(dr.size()));

  json metrics;
  json skipped = json::array();
  auto skip = [&](const std::string& metric, const std::string& reason) {
    skipped.push_back({{"metric", metric}, {"reason", reason}});
  };
  metrics["run"] = run_dir.string();
  metrics["correspondences_used_by_run"] = run.value("correspondences", std::string("detected"));
  for (const char* key : {"counts", "stages", "config", "mosaic_consistency", "seconds", "peak_rss_mib",
                          "trajectory_unchanged_because", "closure_outcomes", "dr_calibration", "fixes"})
    if (run.contains(key)) metrics[key] = run[key];
  {
    std::map<std::pair<int, int>, int> per_pair;
    for (const PixelMatch& m : matches) ++per_pair[{m.swath_a, m.swath_b}];
    json j = json::array();
    for (const auto& [pair, n] : per_pair) j.push_back({{"swath_a", pair.first}, {"swath_b", pair.second}, {"matches", n}});
    metrics["matches_per_pair"] = j;
  }
  if (!run.contains("mosaic_consistency")) skip("mosaic_consistency", "the run wrote no mosaics (--no-mosaics)");

  std::string survey_path, why_no_survey;
  const std::optional<Survey> survey = LoadRunSurvey(args, run, &survey_path, &why_no_survey);
  metrics["survey"] = survey ? json(survey_path) : json(nullptr);
  if (survey && survey->swaths.size() != dr.size())
    throw InputError(survey_path, "", fmt::format("expected a survey of {} swaths (as the run's), got {}", dr.size(),
                                                  survey->swaths.size()));
  const bool has_truth = survey && survey->truth;

  // ATE and RPE against the reference.
  std::optional<std::vector<Trajectory>> reference;
  std::string reference_label;
  if (!args.reference.empty()) {
    io::TrajectoryCsvOptions options;
    options.expected_swaths = static_cast<int>(dr.size());
    reference = io::ReadTrajectoryCsv(args.reference, options);
    CheckTrajectoryShape(*reference, dr, args.reference, "the reference trajectory");
    reference_label = args.reference;
  } else if (has_truth) {
    reference = survey->truth->trajectory;
    CheckTrajectoryShape(*reference, dr, survey_path, "the survey's truth/trajectory.csv");
    reference_label = "truth";
  }
  const std::string no_reference =
      survey ? "the survey has no truth/trajectory.csv and no --reference was given" : why_no_survey;
  std::optional<AbsoluteTrajectoryError> ate_dr, ate_slam;
  if (reference) {
    ate_dr = ComputeAbsoluteTrajectoryError(dr, *reference);
    ate_slam = ComputeAbsoluteTrajectoryError(slam, *reference);
    json curve = {{"swath", json::array()}, {"ping", json::array()}, {"travelled_m", json::array()},
                  {"dr_m", json::array()}, {"slam_m", json::array()}};
    for (size_t k = 0; k < ate_dr->per_ping.size(); ++k) {
      curve["swath"].push_back(ate_dr->per_ping[k].swath);
      curve["ping"].push_back(ate_dr->per_ping[k].ping);
      curve["travelled_m"].push_back(Round(ate_dr->per_ping[k].travelled_m, 1e-2));
      curve["dr_m"].push_back(Round(ate_dr->per_ping[k].error_m, 1e-3));
      curve["slam_m"].push_back(Round(ate_slam->per_ping[k].error_m, 1e-3));
    }
    metrics["ate"] = {{"reference", reference_label}, {"dr", AteJson(*ate_dr)}, {"slam", AteJson(*ate_slam)},
                      {"per_ping", curve}};
    // The part loop closures can observe: after the best rotation and scale about the first ping.
    for (const auto& [name, trajectory] : {std::pair<std::string, const std::vector<Trajectory>*>{"dr", &dr},
                                           {"slam", &slam}}) {
      const ObservableTrajectoryError o = ComputeObservableTrajectoryError(*trajectory, *reference);
      json j = AteJson(o.ate);
      j["removed_rotation_rad"] = Round(o.rotation_rad, 1e-6);
      j["removed_scale"] = Round(o.scale, 1e-6);
      metrics["observable_ate"][name] = j;
    }
    metrics["observable_ate"]["reference"] = reference_label;
    metrics["rpe"] = {{"reference", reference_label},
                      {"segment_length_m", args.rpe.segment_length_m},
                      {"start_spacing_m", args.rpe.start_spacing_m},
                      {"dr", RpeJson(ComputeRelativePoseError(dr, *reference, args.rpe))},
                      {"slam", RpeJson(ComputeRelativePoseError(slam, *reference, args.rpe))}};
  } else {
    skip("ate", no_reference);
    skip("rpe", no_reference);
  }

  // Each relative-pose problem against the true relative pose of its two pings.
  if (reference && fs::exists(run_dir / "loop_closures.csv")) {
    metrics["closure_quality"] = ClosureQualityJson(slam::ReadLoopClosuresCsv(run_dir / "loop_closures.csv"), *reference,
                                                    (run_dir / "loop_closures.csv").string());
    metrics["closure_quality"]["reference"] = reference_label;
  } else {
    skip("closure_quality", reference ? "the run folder has no loop_closures.csv" : no_reference);
  }

  // What needs no truth: each closure against the DR and the SLAM trajectory, and the warnings.
  {
    std::vector<slam::LoopClosure> problems;
    if (fs::exists(run_dir / "loop_closures.csv")) problems = slam::ReadLoopClosuresCsv(run_dir / "loop_closures.csv");
    std::vector<ClosureResidual> residuals;
    try {
      residuals = MeasureClosureResiduals(problems, dr, slam);
    } catch (const std::invalid_argument& e) {
      throw InputError((run_dir / "loop_closures.csv").string(), "", std::string(e.what()) + " (does it belong to this run?)");
    }
    metrics["closure_residuals"] = ClosureResidualsJson(residuals);
    RunCheckOptions checks;
    checks.check_correction = !run.contains("fixes");  // fixes may move the whole survey
    json warnings = json::array();
    for (const RunWarning& w : FindRunWarnings(problems, residuals, matches, dr, slam, checks))
      warnings.push_back({{"kind", w.kind}, {"text", w.text}});
    metrics["warnings"] = warnings;
    const Correction c = MeasureCorrection(dr, slam);
    double largest = 0.0, sum = 0.0;
    for (const double h : c.horizontal_m) largest = std::max(largest, h), sum += h;
    metrics["correction"] = {{"max_horizontal_m", Round(largest, 1e-3)},
                             {"mean_horizontal_m", Round(c.horizontal_m.empty() ? 0.0 : sum / c.horizontal_m.size(), 1e-3)}};
  }

  // Landmark consistency of the annotated or oracle correspondences.
  std::vector<PixelMatch> correspondences;
  std::string source;
  std::string annotations = args.annotations;
  if (annotations.empty() && survey && fs::is_directory(survey_path) && fs::exists(fs::path(survey_path) / "annotations.csv"))
    annotations = (fs::path(survey_path) / "annotations.csv").string();
  if (!annotations.empty()) {
    for (const io::ReferenceAnnotation& a : io::ReadAnnotationsCsv(annotations, static_cast<int>(dr.size())))
      correspondences.push_back({a.swath_a, a.ping_a, a.bin_a, a.swath_b, a.ping_b, a.bin_b, 0.0});
    source = annotations;
  } else if (has_truth) {
    correspondences = PixelPairsOf(survey->truth->correspondences);
    source = "oracle (truth/correspondences.csv)";
  }
  std::map<std::string, LandmarkConsistency> consistency;
  if (!survey) {
    skip("landmark_consistency", why_no_survey);
  } else if (correspondences.empty()) {
    skip("landmark_consistency", "no correspondences: the survey has no truth/correspondences.csv or annotations.csv "
                                 "and no --annotations was given");
  } else {
    LandmarkConsistencyOptions options;
    const BathymetryGrid* bathymetry = survey->bathymetry ? &*survey->bathymetry : nullptr;
    if (!bathymetry) options.seabed = image::SeabedModel::kFlat;
    consistency["dr"] = MeasureLandmarkConsistency(correspondences, dr, survey->sonar, bathymetry, options);
    consistency["slam"] = MeasureLandmarkConsistency(correspondences, slam, survey->sonar, bathymetry, options);
    if (reference)
      consistency["reference"] =
          MeasureLandmarkConsistency(correspondences, *reference, survey->sonar, bathymetry, options);
    json j = {{"correspondences", source},
              {"seabed", bathymetry ? "bathymetry (truth/bathymetry.tif, ray casting)"
                                    : "flat (no bathymetry: depth + altitude per ping)"},
              {"pairs", ConsistencyPairsSideBySide(consistency)}};
    for (const auto& [name, c] : consistency) j[name] = ConsistencyJson(c)["overall"];
    metrics["landmark_consistency"] = j;
  }

  // Match quality against the truth.
  if (has_truth && survey->bathymetry) {
    std::set<std::pair<int, int>> pairs;
    for (const PixelMatch& m : matches) pairs.insert({m.swath_a, m.swath_b});
    for (const Correspondence& c : survey->truth->correspondences) pairs.insert({c.swath_a, c.swath_b});
    std::vector<match::MatchError> per_match;
    json j = MatchQualityJson(
        match::EvaluateMatches(matches, *survey, {pairs.begin(), pairs.end()}, args.match, &per_match));
    j["view_geometry"] = MatchViewGeometryJson(per_match, survey->sonar.max_range_m);
    j["correct_distance_m"] = args.match.correct_distance_m;
    j["matches"] = metrics["correspondences_used_by_run"];
    metrics["match_quality"] = j;
  } else {
    skip("match_quality", survey ? "needs the survey's truth trajectory and bathymetry" : why_no_survey);
  }
  // Landmark depth error with and without the depth prior: the run's relative-pose problems
  // solved again both ways (the run does not write its landmarks).
  if (survey && survey->bathymetry && !matches.empty()) {
    slam::RelativePoseOptions options = RelativePoseOptionsOfRun(run);
    json j = {{"matches", metrics["correspondences_used_by_run"]}};
    for (const bool prior : {true, false}) {
      options.depth_prior = prior;
      slam::ClosureReport report;
      std::vector<slam::LandmarkEstimate> landmarks;
      slam::EstimateLoopClosures(matches, dr, survey->sonar, options, &report, &landmarks);
      const LandmarkDepthError e = MeasureLandmarkDepthError(landmarks, *survey->bathymetry);
      j[prior ? "with_prior" : "without_prior"] = {{"problems", report.problems},
                                                   {"accepted_problems", report.accepted},
                                                   {"absolute", StatsJson(e.absolute_m)},
                                                   {"mean_signed_m", Round(e.mean_signed_m)},
                                                   {"initial_absolute", StatsJson(e.initial_absolute_m)}};
    }
    metrics["landmark_depth_error"] = j;
  } else {
    skip("landmark_depth_error", !survey              ? why_no_survey
                                 : matches.empty()    ? "the run has no matches"
                                                      : "needs a bathymetry grid (truth/bathymetry.tif)");
  }
  metrics["skipped"] = skipped;

  out.metrics = std::move(metrics);
  out.reference = std::move(reference);
  out.reference_label = reference_label;
  out.dr = dr;
  out.slam = slam;
  out.ate_dr = ate_dr;
  out.ate_slam = ate_slam;
  out.consistency = std::move(consistency);
  out.correspondences = correspondences.size();
  return out;
}

}  // namespace sss::eval
