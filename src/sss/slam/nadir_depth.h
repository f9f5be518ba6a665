#pragma once
// The seabed depth under the survey's own track: every ping's nadir (vehicle depth + altitude,
// at the vehicle's DR position), averaged on a horizontal grid, and the nearest of them to a
// point. A landmark seen far out from two lines often lies right under a third line of the same
// survey; its seabed depth there is measured, not guessed.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "sss/core/survey.h"

namespace sss::slam {

struct NadirDepth {
  double depth_m = 0.0;     // seabed depth (world z, down), m
  double distance_m = 0.0;  // horizontal distance from the query point to the cell's mean nadir, m
};

class NadirDepthMap {
 public:
  NadirDepthMap() = default;
  // Pings with a finite, positive altitude and a finite position; `cell_m` > 0 (coarser when
  // the survey's extent would need more than 4e6 cells).
  NadirDepthMap(const std::vector<Trajectory>& navigation, double cell_m);

  bool empty() const { return cells_.empty(); }
  // The cell whose mean nadir lies nearest to `point_m` (north, east), if one lies within
  // `max_distance_m`.
  std::optional<NadirDepth> Nearest(const Eigen::Vector2d& point_m, double max_distance_m) const;

 private:
  struct Cell {
    double north_m = 0.0, east_m = 0.0, depth_m = 0.0;
    int pings = 0;
  };
  const Cell* At(long row, long col) const;

  double cell_m_ = 1.0;
  double north_min_m_ = 0.0, east_min_m_ = 0.0;
  long rows_ = 0, cols_ = 0;
  std::vector<Cell> cells_;  // rows_ x cols_, row-major; pings == 0: no nadir there
};

}  // namespace sss::slam
