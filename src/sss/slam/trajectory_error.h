#pragma once
// Absolute trajectory error (ATE): the position error of every ping against a reference (truth),
// without alignment (the first pose is anchored by construction).

#include <vector>

#include "sss/core/survey.h"

namespace sss::slam {

struct TrajectoryError {
  int pings = 0;
  double rmse_m = 0.0;             // 3-D
  double horizontal_rmse_m = 0.0;  // north-east
  double max_m = 0.0;
  double end_m = 0.0;              // at the last ping
};

// Both sets of trajectories must have the same swaths and pings (std::invalid_argument if not).
TrajectoryError AbsoluteTrajectoryError(const std::vector<Trajectory>& estimate, const std::vector<Trajectory>& reference);

}  // namespace sss::slam
