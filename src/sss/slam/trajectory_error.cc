#include "sss/slam/trajectory_error.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sss::slam {

TrajectoryError AbsoluteTrajectoryError(const std::vector<Trajectory>& estimate, const std::vector<Trajectory>& reference) {
  if (estimate.size() != reference.size()) throw std::invalid_argument("ATE: the trajectories have different swaths");
  TrajectoryError e;
  double sum = 0.0, sum_h = 0.0;
  for (size_t s = 0; s < estimate.size(); ++s) {
    if (estimate[s].size() != reference[s].size()) throw std::invalid_argument("ATE: a swath has different pings");
    for (size_t p = 0; p < estimate[s].size(); ++p) {
      const Eigen::Vector3d d = estimate[s][p].position_m - reference[s][p].position_m;
      sum += d.squaredNorm();
      sum_h += d.head<2>().squaredNorm();
      e.max_m = std::max(e.max_m, d.norm());
      e.end_m = d.norm();
      ++e.pings;
    }
  }
  if (e.pings > 0) {
    e.rmse_m = std::sqrt(sum / e.pings);
    e.horizontal_rmse_m = std::sqrt(sum_h / e.pings);
  }
  return e;
}

}  // namespace sss::slam
