#pragma once
// What a run can be judged by without any truth: how far SLAM moved each ping from the DR, how
// well the corrected trajectory satisfies each loop closure (before and after the solve,
// normalised by the closure's sigmas), and a short list of warnings when something looks wrong
// (a pair with many matches but no accepted closure, an accepted closure the solution does not
// satisfy, a correction larger than the DR's uncertainty allows, a swath matched to no other).

#include <string>
#include <vector>

#include "sss/core/survey.h"
#include "sss/slam/loop_closure.h"

namespace sss::eval {

// The correction SLAM - DR per ping, in survey order.
struct Correction {
  std::vector<double> travelled_m;    // DR distance travelled from the first ping, m
  std::vector<double> horizontal_m;   // |SLAM - DR| horizontal, m
  std::vector<double> vertical_m;     // SLAM - DR down, m
  std::vector<double> swath_start_m;  // travelled distance at each swath's first ping, m
};
Correction MeasureCorrection(const std::vector<Trajectory>& dr, const std::vector<Trajectory>& slam);

struct ClosureResidualOptions {
  // Added in quadrature to each closure's sigmas, as the graph's test does (pose_graph.h).
  double min_sigma_m = 0.15;     // m
  double min_sigma_rad = 0.003;  // rad
};

// One problem's disagreement with a trajectory: along, across and yaw errors of the closure's
// relative pose against the trajectory's, each over its (floored) sigma, combined:
// sqrt(e_along^2 + e_across^2 + e_yaw^2) (3 degrees of freedom).
struct ClosureResidual {
  int swath_a = 0, ping_a = 0, swath_b = 0, ping_b = 0;
  slam::ProblemOutcome outcome = slam::ProblemOutcome::kAccepted;
  double before = 0.0;  // against the DR
  double after = 0.0;   // against the SLAM trajectory
};
// Throws std::invalid_argument when a problem's pings do not index the trajectories.
std::vector<ClosureResidual> MeasureClosureResiduals(const std::vector<slam::LoopClosure>& problems,
                                                     const std::vector<Trajectory>& dr,
                                                     const std::vector<Trajectory>& slam,
                                                     const ClosureResidualOptions& options = {});

struct RunCheckOptions {
  ClosureResidualOptions residual;
  // An accepted closure whose normalised residual after the solve exceeds this is "not
  // satisfied": sqrt of the graph's own chi-square threshold (pose_graph.h closure_gate_chi2,
  // 22.46, 6 dof at 99.9 %), so a flagged closure fails the graph's test on these three components
  // alone.
  double max_residual_after = 4.74;
  // A pair with at least this many matches and no accepted closure is suspicious.
  int min_matches_for_a_closure = 20;
  // The DR's uncertainty: sigma = max(dr_min_sigma_m, dr_sigma_fraction x distance travelled
  // from the first ping); a correction beyond correction_sigmas x sigma is suspicious. (Off when
  // the run had absolute fixes: they may move the whole survey.)
  double dr_sigma_fraction = 0.02;  // fraction of the distance
  double dr_min_sigma_m = 2.0;      // m
  double correction_sigmas = 3.0;
  bool check_correction = true;
  int max_listed = 5;  // closures named per warning, at most
};

struct RunWarning {
  std::string kind;  // no_closure_for_pair, closure_not_satisfied, correction_too_large, swath_unmatched
  std::string text;  // one line, naming the pair, pings or swath
};

std::vector<RunWarning> FindRunWarnings(const std::vector<slam::LoopClosure>& problems,
                                        const std::vector<ClosureResidual>& residuals,
                                        const std::vector<PixelMatch>& matches, const std::vector<Trajectory>& dr,
                                        const std::vector<Trajectory>& slam, const RunCheckOptions& options = {});

}  // namespace sss::eval
