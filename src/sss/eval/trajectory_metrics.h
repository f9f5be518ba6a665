#pragma once
// Trajectory error against a reference (truth or a trusted trajectory), paper Sec. 5 / Table 3
// and Fig. 9: the absolute trajectory error (ATE) of every ping, without alignment (the first
// pose is anchored by construction), and the relative pose error (RPE) over segments of a fixed
// distance travelled.
//
// Both take per-swath trajectories in survey order; pings are matched by (swath, ping) index, so
// the estimate and the reference must have the same swaths and pings (std::invalid_argument if
// not). "Travelled" distance is accumulated along the reference over all pings in survey order,
// the gaps between swaths (the turns, which have no pings) included as straight lines.

#include <string>
#include <vector>

#include "sss/core/survey.h"
#include "sss/eval/error_stats.h"

namespace sss::eval {

// The position error of one ping, m.
struct PingError {
  int swath = 0;
  int ping = 0;
  double travelled_m = 0.0;   // distance along the reference from the first ping, m
  double error_m = 0.0;       // 3-D
  double horizontal_m = 0.0;  // north-east
  double vertical_m = 0.0;    // |down|
};

struct AbsoluteTrajectoryError {
  ErrorStats error_m;          // of the 3-D error over all pings: rmse, mean, median, max
  double horizontal_rmse_m = 0.0;
  double vertical_rmse_m = 0.0;
  double end_m = 0.0;          // at the last ping
  std::vector<PingError> per_ping;  // survey order
};

AbsoluteTrajectoryError ComputeAbsoluteTrajectoryError(const std::vector<Trajectory>& estimate,
                                                       const std::vector<Trajectory>& reference);

struct RelativePoseErrorOptions {
  double segment_length_m = 100.0;  // distance travelled along the reference per segment, m
  double start_spacing_m = 10.0;    // distance travelled between the starts of two segments, m

  // Empty when valid, else a description of the first invalid field.
  std::string Check() const;
};

// For every segment (ping i to the first ping j at least segment_length_m further along the
// reference): the error of the estimated relative pose i_from_j against the reference's,
//   E = (ref_i^-1 ref_j)^-1 (est_i^-1 est_j),
// its translation norm (m) and rotation angle (rad). Invariant to any rigid motion of the whole
// estimate; a length scale error s gives |s - 1| x segment length on a straight line.
struct RelativePoseError {
  ErrorStats translation_m;   // per segment
  ErrorStats rotation_rad;    // per segment
  double segment_length_m = 0.0;
  // Mean translation error as a percentage of the segment length (m per 100 m = %).
  double mean_percent = 0.0;
};

RelativePoseError ComputeRelativePoseError(const std::vector<Trajectory>& estimate,
                                           const std::vector<Trajectory>& reference,
                                           const RelativePoseErrorOptions& options = {});

// The part of the ATE that loop closures can observe at all: the ATE left after removing the best
// horizontal rotation and scale of the estimate about its first ping (least squares over all
// pings; vertical unchanged). A DR heading bias rotates the whole survey about its start and a
// speed-scale error stretches it, and no relative measurement sees either; what remains is the
// survey's internal inconsistency. `rotation_rad` and `scale` are the removed similarity: the
// reference is close to first + scale * R(rotation) * (estimate - first).
struct ObservableTrajectoryError {
  AbsoluteTrajectoryError ate;  // of the aligned estimate
  double rotation_rad = 0.0;    // positive clockwise seen from above (NED yaw)
  double scale = 1.0;
};

ObservableTrajectoryError ComputeObservableTrajectoryError(const std::vector<Trajectory>& estimate,
                                                           const std::vector<Trajectory>& reference);

// Throws std::invalid_argument naming the first swath whose ping count differs.
void CheckSameShape(const std::vector<Trajectory>& estimate, const std::vector<Trajectory>& reference);

}  // namespace sss::eval
