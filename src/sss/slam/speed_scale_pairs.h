#pragma once

// The DR's speed-scale error measured pair by pair of consecutive swaths (issue 11): the test
// that decides whether the pose graph estimates it.
//
// A DR whose horizontal motion is (1 + k) x the truth puts two consecutive lines (1 + k) x their
// spacing apart: a closure between them, measuring b's across-track offset y in a's frame in
// metres, disagrees with the DR by k y; a world-frame drift adds an offset growing with the time
// between the two pings. Per consecutive pair, the closures' disagreements d = y_DR - y_closure
// are fitted by least squares as d = k_pair y + beta_pair dt (one drift rate per pair, so a drift
// that turns over the survey stays out of k). The pairs' estimates k_pair are independent
// measurements of k (each fit once more without the closures it cannot explain); their spread,
// not the closures' covariances (which assume independent matches), says how well k is known:
// k counts when |mean| / (sd / sqrt(n)) reaches min_t.
//
// Measured (docs/slam.md): rocky and relief (true k +0.5 %): means +0.44...+0.60 %, t 3.1-11;
// paper (true +-0.04 %): -0.05...+0.06 %, |t| <= 1.0; micro-auv (true +-0.39 %, with a drift of
// 1 % that turns): |t| <= 2.0. Closures between non-consecutive swaths do not take part: the DR
// between them spans a whole line and its drift is not linear in the time between them.

#include <string>
#include <vector>

#include "sss/core/survey.h"
#include "sss/slam/loop_closure.h"

namespace sss::slam {

struct SpeedScalePairsOptions {
  int min_closures_per_pair = 5;  // pairs with fewer closures are not used
  int min_pairs = 3;              // fewer usable pairs: never significant
  double min_t = 3.0;             // |mean| / (sd / sqrt(n)) for the scale to count
  // A pair whose closures all lie nearer than this to a's track (|y| < min_across_m: lines that
  // cross or fly over each other) carries no scale: k y is lost in the closures' noise, m.
  double min_across_m = 5.0;
  // One wrong closure (the acceptance tests pass closures within metres of the DR; the graph's
  // own test removes them later) would move a pair's k by its error / (closures x spacing): after
  // the fit, closures whose residual exceeds outlier_mads x the pair's robust sigma (1.4826 x the
  // median absolute residual), and at least min_outlier_m, are dropped and the pair refitted.
  double outlier_mads = 4.0;
  double min_outlier_m = 0.05;  // m

  std::string Check() const;
};

struct PairSpeedScale {
  int swath_a = 0, swath_b = 0;  // consecutive, a < b
  int closures = 0;               // used in the fit
  int outliers = 0;               // dropped from it
  double median_across_m = 0.0;  // b's across-track offset in a's frame, median over the closures
  double speed_scale = 0.0;      // k_pair, fraction
  double drift_mps = 0.0;        // beta_pair, m/s across track in a's frame
};

struct SpeedScaleFromPairs {
  std::vector<PairSpeedScale> pairs;  // the usable ones, in swath order
  double mean = 0.0, sd = 0.0;        // of the pairs' k, fraction (sd: sample, 0 for one pair)
  double t = 0.0;                     // mean / (sd / sqrt(n)); 0 for fewer than two pairs
  bool significant = false;
};

// `dead_reckoning`: per swath, in survey order (as OptimizePoseGraph takes it); `closures`: the
// accepted ones (invalid indices are skipped).
SpeedScaleFromPairs EstimateSpeedScaleFromPairs(const std::vector<Trajectory>& dead_reckoning,
                                                const std::vector<LoopClosure>& closures,
                                                const SpeedScalePairsOptions& options);

}  // namespace sss::slam
