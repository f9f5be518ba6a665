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

#include <string>
#include <vector>

#include "sss/core/survey.h"
#include "sss/slam/relative_pose.h"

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
  // The DR's speed-scale error k (its horizontal motion is (1 + k) x the truth) as one graph
  // variable shared by all odometry factors, with a zero-mean prior of this sigma. It is
  // observable from closures: a U-turn moves the vehicle across track by the line spacing,
  // which closures measure in metres, and lines flown in opposite directions shear along track.
  // Weakly observed (line spacing small against the closures' across-track errors), a free
  // scale turns decimetres of closure bias into metres along track: an estimate smaller than
  // speed_scale_min_significance x its sigma is dropped (set to 0, the graph re-solved).
  // Off by default: measured, it removes most of a true 0.5 % error (rocky: ATE 1.9 -> 0.5 m)
  // but finds 0.3 % where there is 0.04 % (paper seed 2: 0.5 -> 2.0 m) and +-2-3 % on three
  // 70 m lines (small), and the significance test does not tell these apart (docs/slam.md).
  bool estimate_speed_scale = false;
  double speed_scale_prior_sigma = 0.02;      // 1 (fraction)
  double speed_scale_min_significance = 2.0;  // sigmas; 0 = always keep the estimate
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
  // Prior on the first pose.
  double prior_sigma_m = 0.001;
  double prior_sigma_rad = 0.0001;
  bool incremental = true;
  int incremental_iterations = 10;  // per swath
  int final_iterations = 50;
  int threads = 0;  // 0 = all cores

  std::string Check() const;
};

struct PoseGraphReport {
  int poses = 0, odometry_factors = 0, closure_factors = 0, solves = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  bool converged = false;
  std::vector<double> solve_s;  // wall time per solve, s
  // The estimated DR speed-scale error (0 when not estimated) and its sigma (from the
  // marginal covariance; 0 when not computed).
  double speed_scale_error = 0.0, speed_scale_sigma = 0.0;
  // False when the estimate was not significant and the graph was re-solved with it at 0.
  bool speed_scale_used = false;
  Eigen::Vector2d world_velocity_error_mps = Eigen::Vector2d::Zero();  // north, east, m/s
  // Indices (into `closures`) of the closures the graph's test removed.
  std::vector<int> rejected_closures;
};

// `dead_reckoning`: per swath, in survey order. Returns the corrected trajectories (same pings,
// times, altitude and speed; positions and attitudes from the graph).
std::vector<Trajectory> OptimizePoseGraph(const std::vector<Trajectory>& dead_reckoning,
                                          const std::vector<LoopClosure>& closures, const PoseGraphOptions& options,
                                          PoseGraphReport* report = nullptr);

}  // namespace sss::slam
