#pragma once
// The global pose graph (paper Sec. 3.3, eqs. 5-7): one SE(3) body pose per ping of every swath,
// odometry factors between consecutive pings (across the turns between swaths too) from the DR
// relative motion with noise growing with the distance travelled, loop-closure factors with their
// covariance under a robust loss, and a prior on the first pose. Sparse Levenberg-Marquardt
// (Ceres, SuiteSparse Cholesky).
//
// Incremental, as the paper solves it with iSAM2: swath k's poses are added (initialised by
// chaining the DR motion from the last solved pose) with its closures to swaths 0..k-1, and the
// graph is re-solved warm-started from the previous solution; then a final solve.
//
// With absolute position fixes (GNSS, USBL), each fix is a horizontal position prior on the body
// position interpolated between the two pings around its time, under a Cauchy loss; the first-pose
// anchor keeps only depth, roll and pitch (the fixes decide north, east and heading); the DR is
// first aligned to the fixes by a robust rigid fit; the INS heading becomes an absolute
// measurement with a constant bias variable (observable through the fixes); and the DR's
// speed-scale and world-velocity errors are estimated (see estimate_speed_scale). After the solve,
// fixes whose residual fails a chi-square test are removed as outliers and the graph re-solved.

#include <string>
#include <vector>

#include "sss/core/position_fix.h"
#include "sss/core/survey.h"
#include "sss/slam/position_fixes.h"
#include "sss/slam/relative_pose.h"
#include "sss/slam/speed_scale_pairs.h"

namespace sss::slam {

struct PoseGraphOptions {
  // Odometry noise per step between consecutive pings: translation sigma = fraction x step
  // length (floored), rotation sigmas x sqrt(step length in m).
  double odometry_translation_fraction = 0.02;
  double min_odometry_translation_sigma_m = 0.005;
  double odometry_roll_pitch_rad_per_sqrt_m = 0.0002;
  double odometry_yaw_rad_per_sqrt_m = 0.0005;
  // Loop closures: covariance scaled by this factor (variance), Cauchy loss with this scale on
  // the whitened residual (sigmas).
  double closure_covariance_scale = 1.0;
  double closure_loss_scale = 2.0;
  // The DR's speed-scale error k (its horizontal motion is (1 + k) x the truth), observable from
  // closures: a U-turn moves the vehicle across track by the line spacing, which closures
  // measure in metres. Weakly observed (line spacing small against the closures' across-track
  // errors), a free scale turns decimetres of closure error into metres along track, so without
  // fixes the consecutive swath pairs decide first (speed_scale_pairs.h): each pair's closures
  // give one estimate of k, and only when their mean stands out from their spread (t >=
  // speed_scale_pairs.min_t over >= min_pairs pairs) is k used; otherwise the graph is solved
  // without the calibration variables, as with estimate_speed_scale false. Used, k is held at the
  // pairs' mean (speed_scale_held_at_pairs) and the graph estimates the world-frame velocity
  // error with it. Measured (docs/slam.md): on rocky and relief (true +0.5 %) the pairs find
  // +0.43...+0.59 % at t 3.1-11 (raw ATE 0.06-0.33 x DR instead of 0.43-1.22); on paper and
  // micro-auv |t| <= 2.0, so nothing changes there. The graph's own free estimate
  // (speed_scale_held_at_pairs false: a variable with a zero-mean prior of
  // speed_scale_prior_sigma, dropped when below speed_scale_min_significance x its marginal
  // sigma) found +0.37 % on paper seeds 2 and 3 at 2.7 sigma, as significant as rocky's true
  // scale; our reading: the DR's drift turns over the survey, the graph's model holds it
  // constant, and the misfit goes into k (speed_scale_from_pairs false: that estimate alone, as
  // before).
  // With fixes the scale is observable through them: calibrate_speed_scale_with_fixes below.
  bool estimate_speed_scale = true;
  double speed_scale_prior_sigma = 0.02;      // 1 (fraction)
  double speed_scale_min_significance = 2.0;  // sigmas; 0 = always keep the estimate
  bool speed_scale_from_pairs = true;
  SpeedScalePairsOptions speed_scale_pairs;
  bool speed_scale_held_at_pairs = true;
  // A constant world-frame DR velocity error (north, east) as a graph variable with a zero-mean
  // prior of this sigma per axis (only with estimate_speed_scale). It keeps the scale from
  // explaining drift: drift offsets between lines grow with the time between them, scale
  // offsets with the distance.
  bool estimate_world_velocity_error = true;
  double world_velocity_prior_sigma_mps = 0.02;  // m/s
  // The graph's own consistency test: after the final solve, a closure whose squared residual
  // (without the robust loss), whitened by its covariance plus the floors below, exceeds this is
  // removed and the graph re-solved, up to closure_gate_rounds times. 0 = no test. The floors
  // (as in the acceptance tests) stand for what the closures' optimistic covariances leave out;
  // measured without them, the test removed 46 of 128 accurate closures on micro-auv seed 3,
  // where the white-noise odometry cannot follow the DR's correlated errors.
  double closure_gate_chi2 = 22.46;  // 6 degrees of freedom, 99.9 %
  int closure_gate_rounds = 2;
  double closure_gate_min_sigma_m = 0.15;      // m, added in quadrature per translation axis
  double closure_gate_min_sigma_rad = 0.003;   // rad, per rotation axis
  // The pair test, after the closures' own: the closures of one swath pair can all be displaced
  // alike (two lines seen from opposite sides at grazing angles, where relief shades the seabed
  // differently from each side: measured 0.5 m across track at 40-76 m on rocky with fine
  // relief), so each passes its chi-square test while the pair pulls the graph. When the median
  // across-track residual of a pair's closures exceeds pair_gate_max_median_m, the pair with the
  // largest one loses all its closures and the graph is re-solved, up to pair_gate_rounds times.
  // 0 = no test.
  double pair_gate_max_median_m = 0.1;  // m
  int pair_gate_rounds = 5;
  // Absolute position fixes (only used when OptimizePoseGraph is given fixes).
  // A fix between two pings further apart than this is not used (a turn cut out of the survey,
  // where the straight line between the two pings is not the path).
  double max_fix_gap_s = 5.0;          // s
  double fix_loss_scale = 2.0;         // Cauchy scale on the whitened fix residual, sigmas (0 = none)
  // After the solve, a fix whose squared whitened residual (no loss) exceeds this is an outlier:
  // removed and the graph re-solved, up to fix_gate_rounds times (with the closures' test). 0 = no test.
  double fix_gate_chi2 = 13.82;        // 2 degrees of freedom, 99.9 %
  int fix_gate_rounds = 3;
  // The INS heading as an absolute measurement: logged yaw = true yaw + bias + error, the bias one
  // graph variable (zero-mean prior of heading_bias_prior_sigma_rad). The error is weighted by
  // distance: over every heading_correlation_m of track the heading factors together carry the
  // information of one measurement of sigma heading_sigma_rad (per ping: sigma x
  // sqrt(correlation / step)), so the ping rate does not change the answer. A navigation-grade
  // INS holds its heading to ~0.02 deg; the default is looser. An INS whose heading wanders (a
  // random walk of degrees, as a magnetic compass) needs a larger heading_sigma_rad.
  bool estimate_heading_bias = true;
  double heading_sigma_rad = 0.002;            // rad per heading_correlation_m
  double heading_correlation_m = 100.0;        // m
  double heading_bias_prior_sigma_rad = 0.035;  // rad (2 deg)
  // With fixes, the speed-scale and world-velocity variables above are estimated whatever
  // estimate_speed_scale says: the fixes observe them directly.
  // The world-velocity prior is then this one: with few fixes (surface GNSS at the start and the
  // end only) the calibration variables are not all observable, and the prior decides which of
  // them explains the misfit. A DR that drifts 0.1 % of 2 m/s has a world-velocity error of
  // ~0.002 m/s; a heading bias of 0.3 deg at 2 m/s moves it 0.01 m/s sideways.
  bool calibrate_speed_scale_with_fixes = true;
  double fixes_world_velocity_prior_sigma_mps = 0.003;  // m/s
  // Prior on the first pose (with fixes: on its depth, roll and pitch only).
  double prior_sigma_m = 0.001;
  double prior_sigma_rad = 0.0001;
  // Graph poses ("key poses"). With key_poses_at_constraints (the default), only the pings that
  // a closure or a position fix holds, and each swath's first and last ping, are graph poses;
  // the DR between two of them is one odometry factor whose covariance is the per-ping chain's
  // (each step's noise carried through the steps after it, so that a rotation error swings the
  // track after it), i.e. the per-ping graph with its unconstrained poses marginalised out, to
  // first order. In the result, the pings between two key poses take the per-ping graph's
  // answer given those two (the chain bent by the share of the disagreement each step explains).
  // Measured (docs/results.md): the per-ping graph's trajectory within 0.5 mm on paper, the graph
  // solved 7-22x faster.
  bool key_poses_at_constraints = true;
  // Besides those, one graph pose per key_pose_spacing_m of DR track in each swath (and the two
  // pings around each position fix); 0 = none. A closure at a ping between key poses acts on the
  // nearest one through the DR motion from it to the ping (fixed), with the DR's covariance
  // between them added to its own. With key_poses_at_constraints false and 0, one pose per ping.
  double key_pose_spacing_m = 0.0;  // m
  bool incremental = true;
  int incremental_iterations = 10;  // per swath
  int final_iterations = 50;
  int threads = 0;  // 0 = all cores

  std::string Check() const;
};

struct PoseGraphReport {
  int pings = 0;  // input pings
  int poses = 0, odometry_factors = 0, closure_factors = 0, solves = 0;  // graph (key) poses, factors
  double initial_cost = 0.0, final_cost = 0.0;
  bool converged = false;
  std::vector<double> solve_s;  // wall time per solve, s
  int incremental_solves = 0;   // the first solve_s entries: one per swath with new factors
  // The estimated DR speed-scale error (0 when not estimated) and its sigma (from the
  // marginal covariance, or the pairs' standard error when held at their mean; 0 when not
  // computed).
  double speed_scale_error = 0.0, speed_scale_sigma = 0.0;
  // False when the estimate was not significant and the graph was re-solved with it at 0.
  bool speed_scale_used = false;
  // The consecutive pairs' estimate (computed with estimate_speed_scale and
  // speed_scale_from_pairs; empty otherwise).
  SpeedScaleFromPairs speed_scale_pairs;
  bool speed_scale_tested_by_pairs = false;  // the pairs decided whether to use the scale
  Eigen::Vector2d world_velocity_error_mps = Eigen::Vector2d::Zero();  // north, east, m/s
  // Indices (into `closures`) of the closures the graph's test removed.
  std::vector<int> rejected_closures;
  // ... and those the pair test removed (pair_gate_max_median_m), with the pairs, worst first.
  std::vector<int> pair_rejected_closures;
  std::vector<std::pair<int, int>> rejected_pairs;
  // Per input fix: its outcome and, for fixes placed in the graph (used or rejected), the
  // residual estimate - fix (north, east, m) after the final solve and before it (the DR's, as
  // given); NaN for the others.
  std::vector<FixOutcome> fix_outcomes;
  std::vector<Eigen::Vector2d> fix_residual_m, fix_residual_dr_m;
  int fixes_used = 0, fixes_rejected = 0;
  // The rigid alignment of the DR to the fixes the graph started from.
  RigidMotion2 initial_alignment;
  // The estimated INS heading bias (logged yaw - true yaw, rad) and its sigma (0 when not
  // estimated or not computed).
  bool heading_bias_estimated = false;
  double heading_bias_rad = 0.0, heading_bias_sigma_rad = 0.0;
};

// `dead_reckoning`: per swath, in survey order. Returns the corrected trajectories (same pings,
// times, altitude and speed; positions and attitudes from the graph).
// `fixes`: absolute position fixes in the world frame (any order; those outside the pings'
// time span or in gaps are reported and ignored).
// One line on the speed scale for logs and the run's summary, e.g. "DR speed-scale error +0.594 %
// +- 0.080 % (4 consecutive swath pairs: mean +0.594 %, t = 7.4)" or "no DR speed-scale error
// found (4 consecutive swath pairs: mean +0.014 %, t = 0.1)"; "" when it was not estimated.
std::string DescribeSpeedScale(const PoseGraphReport& report);

std::vector<Trajectory> OptimizePoseGraph(const std::vector<Trajectory>& dead_reckoning,
                                          const std::vector<LoopClosure>& closures,
                                          const std::vector<PositionFix>& fixes, const PoseGraphOptions& options,
                                          PoseGraphReport* report = nullptr);
// Without fixes.
std::vector<Trajectory> OptimizePoseGraph(const std::vector<Trajectory>& dead_reckoning,
                                          const std::vector<LoopClosure>& closures, const PoseGraphOptions& options,
                                          PoseGraphReport* report = nullptr);

}  // namespace sss::slam
