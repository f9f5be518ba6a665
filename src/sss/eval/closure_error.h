#pragma once
// Loop closures judged against the truth, closure by closure: the error of each measured
// relative pose a_from_b against the true relative pose of the same two pings, in the true body
// frame of ping a (x along track, y across track to starboard), and per swath pair the median
// (the bias) and the RMS of those errors, with the number of problems accepted and rejected and
// why. A closure can come from true matches and still be biased (view-dependent appearance);
// only this comparison shows it.

#include <map>
#include <string>
#include <vector>

#include "sss/core/survey.h"
#include "sss/slam/loop_closure.h"

namespace sss::eval {

struct ClosureError {
  int swath_a = 0, ping_a = 0, swath_b = 0, ping_b = 0;
  slam::ProblemOutcome outcome = slam::ProblemOutcome::kAccepted;
  // Estimate - truth of b's position in a's frame, m, and of the relative yaw, rad.
  double along_m = 0.0, across_m = 0.0, vertical_m = 0.0, yaw_rad = 0.0;
  // The closure's own sigmas (square roots of its covariance diagonal).
  double sigma_along_m = 0.0, sigma_across_m = 0.0, sigma_yaw_rad = 0.0;
};

// `truth`: per swath in survey order; the closure's pings must index it (std::invalid_argument
// naming the closure if not).
ClosureError MeasureClosureError(const slam::LoopClosure& closure, const std::vector<Trajectory>& truth);

// Signed errors of one axis: median (bias), RMS, and the median of |error / sigma|.
struct SignedErrorStats {
  int count = 0;
  double median = 0.0;
  double rms = 0.0;
  double median_abs_normalized = 0.0;
};

struct PairClosureQuality {
  int swath_a = 0, swath_b = 0;
  int problems = 0, accepted = 0;
  std::map<std::string, int> rejected;  // by outcome name (slam::OutcomeName)
  // Over the accepted closures.
  SignedErrorStats along_m, across_m, yaw_rad;
};

struct ClosureQuality {
  std::vector<PairClosureQuality> pairs;  // by (swath_a, swath_b), a < b
  PairClosureQuality overall;             // swath_a = swath_b = -1
};

ClosureQuality SummarizeClosureErrors(const std::vector<ClosureError>& errors);

}  // namespace sss::eval
