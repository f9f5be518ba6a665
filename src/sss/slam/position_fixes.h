#pragma once
// Absolute position fixes against a trajectory: where each fix falls between the pings (the pose
// graph interpolates between the two pings around its time), and a robust rigid alignment of
// the DR to the fixes (the graph's starting point when there are fixes).

#include <vector>

#include <Eigen/Core>

#include "sss/core/position_fix.h"
#include "sss/core/survey.h"

namespace sss::slam {

enum class FixOutcome {
  kUsed,         // in the graph, and kept by its test
  kRejected,     // in the graph, removed by the graph's test (an outlier)
  kOutsideSpan,  // before the first or after the last ping: ignored
  kInGap,        // between two pings further apart than the allowed gap (e.g. a turn): ignored
};
const char* FixOutcomeName(FixOutcome outcome);

// A fix's place in the survey: between global pings `ping` and `ping + 1` (survey order, all
// swaths in a row), at fraction `alpha` in [0, 1] of the time between them.
struct FixPlacement {
  FixOutcome outcome = FixOutcome::kOutsideSpan;
  int ping = -1;
  double alpha = 0.0;
};

// Places every fix (any order) on the pings of `trajectories` (per swath, in survey order, times
// increasing). A fix at a ping's time is at that ping (alpha 0, or 1 at the last ping); one
// between two pings more than max_gap_s apart is kInGap; outside the first..last ping times,
// kOutsideSpan; else kUsed.
std::vector<FixPlacement> PlaceFixes(const std::vector<Trajectory>& trajectories, const std::vector<PositionFix>& fixes,
                                     double max_gap_s);

// The horizontal body position (north, east) of a placement on the flattened trajectory.
Eigen::Vector2d PositionAt(const std::vector<const PingNav*>& pings, const FixPlacement& placement);

// A 2-D rigid motion: p' = rotation (p - about) + about + translation, rotation by yaw_rad (from
// north towards east, as the headings).
struct RigidMotion2 {
  double yaw_rad = 0.0;
  Eigen::Vector2d about_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d translation_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d Apply(const Eigen::Vector2d& p) const;
};

struct AlignmentOptions {
  double loss_scale = 2.0;  // Cauchy scale of the reweighting, sigmas
  int iterations = 20;
  // Below this spread of the fixes (RMS distance from their weighted centre, m), only a
  // translation is fitted: the rotation would be noise.
  double min_spread_for_rotation_m = 20.0;
};

// The rigid motion that best moves the `from` points (north, east) onto the fixes (iteratively
// reweighted least squares with the Cauchy loss, starting from the median offset, so that
// outliers do not pull it). One fix or fixes close together: translation only.
RigidMotion2 AlignToFixes(const std::vector<Eigen::Vector2d>& from, const std::vector<PositionFix>& fixes,
                          const AlignmentOptions& options = {});

}  // namespace sss::slam
