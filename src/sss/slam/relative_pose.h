#pragma once
// Two-ping relative pose estimation (paper Sec. 3.3, eq. 4): from keypoint matches between two
// swaths, the pose of a ping of swath b relative to a ping of swath a, with its covariance — a
// loop-closure constraint for the pose graph.
//
// Variables: the relative pose a_from_b (6 parameters around the DR one) and one landmark per
// match; ping a's pose is fixed at its DR value (the paper's prior). Costs: two keypoint
// measurements per match (eq. 1-2, covariance eq. 6), the odometry term (the DR relative pose
// with the reference's sigmas), and optionally a depth prior per landmark (paper Sec. 4.4).
// Levenberg-Marquardt (Ceres), then the marginal covariance of the relative pose.
//
// The paper solves one problem per keypoint pair. We group the matches of a pair of swaths into
// windows along swath a (group_window_m; 0 = the paper's one-match problems): each match's pings
// are tied to the window's anchor pings by their DR motion (exact enough over a few tens of
// metres), and one problem per window constrains the relative pose in all horizontal directions
// and in yaw, instead of one direction per keypoint.

#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sss/core/survey.h"
#include "sss/image/georeference.h"
#include "sss/slam/closure_consistency.h"
#include "sss/slam/loop_closure.h"
#include "sss/slam/nadir_depth.h"

namespace sss::slam {

// How converged problems are accepted as loop closures.
enum class ClosureAcceptance {
  kConsistency,            // statistical tests against the DR and the pair's other closures (default)
  kDisagreementReduction,  // the reference's rule: the landmark disagreement shrinks > 2x
};

struct RelativePoseOptions {
  // Keypoint measurement noise (eq. 6): slant range sigma and the across-track beam width.
  double sigma_range_m = 0.1;              // the reference: 0.1 m
  double beam_width_rad = 0.1 * std::numbers::pi / 180;  // the reference: 0.1 deg
  // Odometry term: the DR relative pose, per axis of a's body frame; the reference's values
  // (x = 2 |dx|, y = |dy| / 10, z = 0.1 m, roll/pitch 0.1 deg, yaw 0.5 deg), floored.
  double sigma_x_per_dx = 2.0;
  double sigma_y_per_dy = 0.1;
  double min_sigma_xy_m = 1.0;
  double sigma_z_m = 0.1;
  double sigma_roll_pitch_rad = 0.1 * std::numbers::pi / 180;
  double sigma_yaw_rad = 0.5 * std::numbers::pi / 180;
  // Depth prior: the landmark's depth near the seabed under the nearer ping (vehicle depth +
  // altitude), sigma = this x horizontal distance from that ping, floored. When the landmark
  // lies between the two pings' nadirs (seen from opposite sides), the seabed depth is instead
  // interpolated linearly between the two nadirs, sigma = depth_prior_between_sigma_per_m x the
  // distance to the nearer nadir: seen from opposite sides, a depth error d moves the landmark
  // towards both sonars by d x altitude / ground range, i.e. straight into the closure's
  // across-track separation, and a regional slope alone makes the nearer-ping depth decimetres
  // wrong at 50 m (measured: 0.4 m of across-track closure bias on micro-auv's far pairs).
  bool depth_prior = true;
  double depth_prior_sigma_per_m = 0.05;
  double depth_prior_between_sigma_per_m = 0.02;
  bool depth_prior_interpolate = true;
  double min_depth_prior_sigma_m = 0.1;
  // Option (off by default): when a nadir of any swath of the survey (vehicle depth + altitude,
  // averaged per depth_map_cell_m grid cell) lies nearer the landmark than the two pings', its
  // seabed depth with sigma = depth_prior_sigma_per_m x the distance to it, floored at
  // depth_map_min_sigma_m, if that is smaller than the sigma above: far out between two lines
  // there is often a third line overhead (issue 11). Measured (docs/results.md, "Loop closures
  // against truth"): the far pairs' across-track bias falls on 5 of 9 seeds (micro-auv seed 2,
  // pair 0-3: 0.37 -> 0.24 m), but the closures' sigmas halve while their scatter stays, the
  // worst pair's RMS grows on 5 of 9 (rocky seed 3, pair 0-2: 0.29 -> 0.34 m, over the 0.3 m
  // target), and the raw ATE moves by +-0.1 m along the survey's unobservable rotation.
  bool depth_prior_any_swath = false;
  double depth_map_cell_m = 5.0;       // m
  double depth_map_min_sigma_m = 0.1;  // m
  // Grouping of matches into problems (see above).
  double group_window_m = 20.0;
  int max_matches_per_problem = 40;
  int min_matches_per_problem = 1;
  // Acceptance: converged, covariance computed, then by `acceptance`: kConsistency runs the
  // tests of closure_consistency.h with `consistency`; kDisagreementReduction keeps problems
  // whose mean landmark disagreement (distance between the two geo-referenced seabed points of a
  // match) shrank by more than min_disagreement_reduction, or ended below accept_disagreement_m
  // (a disagreement already at the keypoints' own precision cannot halve).
  ClosureAcceptance acceptance = ClosureAcceptance::kConsistency;
  ClosureConsistencyOptions consistency;
  double min_disagreement_reduction = 2.0;
  double accept_disagreement_m = 0.25;
  int max_iterations = 50;
  int threads = 0;  // problems solved in parallel; 0 = all cores

  std::string Check() const;
};

// The numeric and boolean options that decide a run's relative-pose problems and their
// acceptance, each by the name `run.json` "config" stores it under: visit(name, field) for each,
// `Options` = RelativePoseOptions or const RelativePoseOptions. `run` writes them, `evaluate`
// reads them back to solve the run's problems again (the acceptance rule, an enum, goes apart).
template <class Options, class Visit>
void VisitStoredOptions(Options& o, Visit&& visit) {
  visit("depth_prior", o.depth_prior);
  visit("depth_prior_sigma_per_m", o.depth_prior_sigma_per_m);
  visit("depth_prior_interpolate", o.depth_prior_interpolate);
  visit("depth_prior_between_sigma_per_m", o.depth_prior_between_sigma_per_m);
  visit("min_depth_prior_sigma_m", o.min_depth_prior_sigma_m);
  visit("depth_prior_any_swath", o.depth_prior_any_swath);
  visit("depth_map_cell_m", o.depth_map_cell_m);
  visit("depth_map_min_sigma_m", o.depth_map_min_sigma_m);
  visit("group_window_m", o.group_window_m);
  visit("max_matches_per_problem", o.max_matches_per_problem);
  visit("min_disagreement_reduction", o.min_disagreement_reduction);
  visit("accept_disagreement_m", o.accept_disagreement_m);
  visit("sigma_range_m", o.sigma_range_m);
  visit("beam_width_rad", o.beam_width_rad);
  auto& c = o.consistency;
  visit("consistency_max_sigma_m", c.max_sigma_m);
  visit("consistency_min_sigma_m", c.min_sigma_m);
  visit("consistency_min_sigma_yaw_rad", c.min_sigma_yaw_rad);
  visit("consistency_dr_sigma_fraction", c.dr_sigma_fraction);
  visit("consistency_dr_min_sigma_m", c.dr_min_sigma_m);
  visit("consistency_dr_sigma_yaw_rad_per_sqrt_m", c.dr_sigma_yaw_rad_per_sqrt_m);
  visit("consistency_dr_min_sigma_yaw_rad", c.dr_min_sigma_yaw_rad);
  visit("consistency_dr_gate_chi2", c.dr_gate_chi2);
  visit("consistency_pair_drift_fraction", c.pair_drift_fraction);
  visit("consistency_pair_drift_yaw_rad_per_sqrt_m", c.pair_drift_yaw_rad_per_sqrt_m);
  visit("consistency_pair_gate_chi2", c.pair_gate_chi2);
}

struct LandmarkEstimate {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // solved, in the world frame of a's DR
  Eigen::Vector3d initial_m = Eigen::Vector3d::Zero();   // from the geo-referenced pixels
};

struct RelativePoseResult {
  ProblemOutcome outcome = ProblemOutcome::kNoGeometry;
  LoopClosure closure;
  std::vector<LandmarkEstimate> landmarks;  // one per match
};

// One problem: matches between swath a and swath b, anchored at integer pings `anchor_a` and
// `anchor_b`.
// `georeferences`: every swath along its DR trajectory, in raw slant-range columns (flat seabed
// or bathymetry), for the initial landmarks and the disagreement.
// `nadirs` (optional): the survey's nadir depths for the depth prior (depth_prior_any_swath).
RelativePoseResult EstimateRelativePose(const std::vector<PixelMatch>& matches, int anchor_a, int anchor_b,
                                        const std::vector<image::SwathGeoreference>& georeferences,
                                        const SonarDescription& sonar, const RelativePoseOptions& options,
                                        const NadirDepthMap* nadirs = nullptr);

struct ClosureReport {
  int problems = 0, accepted = 0;
  int not_converged = 0, no_covariance = 0, disagreement_not_reduced = 0, no_geometry = 0;
  int inconsistent_with_dr = 0, inconsistent_with_pair = 0, rejected_by_graph = 0, too_uncertain = 0,
      pair_inconsistent_with_graph = 0;

  // Counts `outcomes` into the fields above (problems = their number).
  static ClosureReport Of(const std::vector<LoopClosure>& outcomes);
};

// All problems of all matches (grouped as the options say), solved in parallel, then accepted as
// the options say; the accepted closures, in a deterministic order. `all` (optional) receives
// every problem's closure with its outcome, in the same order; `landmarks` (optional) the solved
// landmarks of accepted problems.
std::vector<LoopClosure> EstimateLoopClosures(const std::vector<PixelMatch>& matches,
                                              const std::vector<Trajectory>& navigation, const SonarDescription& sonar,
                                              const RelativePoseOptions& options, ClosureReport* report = nullptr,
                                              std::vector<LandmarkEstimate>* landmarks = nullptr,
                                              std::vector<LoopClosure>* all = nullptr);

}  // namespace sss::slam
