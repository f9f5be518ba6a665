#pragma once
// Acceptance of loop closures by consistency: a closure is kept when it agrees, within the
// uncertainties, with the DR and with the other closures of its swath pair. This replaces the
// reference's rule "accept when the geo-referenced disagreement shrinks by more than 2x", which
// throws away the most accurate closures: those of adjacent lines, where the DR already agrees to
// a few decimetres. A closure that confirms the DR is information, not a failure.
//
// Each closure implies a correction of ping b's pose relative to ping a's: with a held at its DR
// pose, b moves from its DR pose to world_from_a_dr * a_from_b. Written in the world frame as
// (north, east, yaw), the correction c_k carries the closure's covariance rotated into the world.
//
// 1. Against the DR: c_k must be explained by the DR's own error between the two pings, whose
//    sigma grows with the distance travelled between them: chi2(c_k; cov_k + cov_dr) <= gate.
// 2. Against the pair: two closures k, l of the same swath pair see nearly the same DR error;
//    their corrections may differ by the drift over the distance between their pings (along a
//    and along b). The pairwise test chi2(c_k - c_l; cov_k + cov_l + cov_drift) <= gate defines
//    a consistency graph per pair; the largest set of mutually consistent closures (greedy
//    maximum clique, as in pairwise consistency maximisation, Mangelson et al. 2018) is kept.
// Both tests floor each closure's sigmas first: the closures' covariances come from a model with
// independent pixel noise and are optimistic (neighbouring keypoints share image content).

#include <string>
#include <vector>

#include "sss/core/survey.h"
#include "sss/slam/loop_closure.h"

namespace sss::slam {

struct ClosureConsistencyOptions {
  // 0. Precision: a closure whose horizontal sigma (the larger of x, y in a's frame) exceeds
  // this carries little information and, measured on far pairs seen from opposite sides over
  // relief, most of the bias (errors of 0.5-0.9 m at sigmas of 0.3 m on micro-auv): excluded.
  // 0 = no limit.
  double max_sigma_m = 0.25;
  // Floors on each closure's sigmas in the tests (not in the graph).
  double min_sigma_m = 0.15;         // horizontal, m
  double min_sigma_yaw_rad = 0.003;  // rad (0.17 deg)
  // 1. The DR's error between the two pings: sigma = fraction x distance travelled between them
  // along the survey (a generous INS/DVL bound), floored; yaw sigma likewise per sqrt(m).
  double dr_sigma_fraction = 0.02;
  double dr_min_sigma_m = 2.0;
  double dr_sigma_yaw_rad_per_sqrt_m = 0.001;
  double dr_min_sigma_yaw_rad = 0.02;
  double dr_gate_chi2 = 16.27;  // 3 degrees of freedom (north, east, yaw), 99.9 %
  // 2. Drift allowed between two closures of a pair: sigma = fraction x (distance between their
  // a pings + distance between their b pings), yaw sigma per sqrt(m) of the same distance.
  double pair_drift_fraction = 0.01;
  double pair_drift_yaw_rad_per_sqrt_m = 0.0005;
  double pair_gate_chi2 = 11.34;  // 3 degrees of freedom, 99 %

  std::string Check() const;
};

// Sets the outcome of every closure whose outcome is kAccepted to kTooUncertain,
// kInconsistentWithDr or kInconsistentWithPair when it fails a test; others are left as they are. `navigation`: the DR
// per swath in survey order (the closures' pings index it).
void TestClosureConsistency(std::vector<LoopClosure>& closures, const std::vector<Trajectory>& navigation,
                            const ClosureConsistencyOptions& options);

}  // namespace sss::slam
