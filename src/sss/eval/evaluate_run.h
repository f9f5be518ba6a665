#pragma once
// The evaluation of a run folder (the job of `sss-slam evaluate`): the measurements of paper
// Sec. 5 for the run's DR and SLAM trajectories side by side — ATE, observable ATE and RPE
// against the truth or a reference trajectory, each loop closure against the true relative pose,
// landmark consistency of the oracle or annotated correspondences, match quality, landmark depth
// error with and without the depth prior — plus what needs no truth (closure residuals,
// warnings, the correction, and run.json's counts, timings and mosaic consistency). The result is
// metrics.json's content (docs/formats.md); nothing is written.

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sss/core/survey.h"
#include "sss/eval/landmark_consistency.h"
#include "sss/eval/trajectory_metrics.h"
#include "sss/match/evaluate.h"

namespace sss::eval {

struct EvaluateOptions {
  std::string truth;        // survey folder with truth/; "" = run.json's "input"
  std::string reference;    // trajectory CSV for ATE and RPE; "" = the survey's truth
  std::string annotations;  // annotations.csv; "" = SURVEY/annotations.csv, then the oracle
  RelativePoseErrorOptions rpe;
  match::EvaluationOptions match;
};

struct RunEvaluation {
  nlohmann::json metrics;  // metrics.json; metrics["skipped"] says which metrics were not measured and why
  std::optional<std::vector<Trajectory>> reference;
  std::string reference_label;  // "truth" or the reference CSV
  std::vector<Trajectory> dr, slam;
  std::optional<AbsoluteTrajectoryError> ate_dr, ate_slam;
  std::map<std::string, LandmarkConsistency> consistency;  // "dr", "slam", "reference"
  std::size_t correspondences = 0;                         // used for the landmark consistency
};

// Throws sss::InputError for a folder that is not a run's (missing or bad files, named).
RunEvaluation EvaluateRun(const std::filesystem::path& run_dir, const EvaluateOptions& options = {});

}  // namespace sss::eval
