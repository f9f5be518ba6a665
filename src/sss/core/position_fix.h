#pragma once
// An absolute horizontal position measurement of the vehicle: a GNSS fix at the surface, a USBL
// fix from the ship, a towfish position from the ship's GNSS and layback (docs/formats.md,
// fixes.csv). It refers to the vehicle's navigation reference point (the body origin of PingNav).

#include <string>

#include <Eigen/Core>

namespace sss {

struct PositionFix {
  double time_s = 0.0;                                   // survey clock (the pings'), s
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // world north, east, m
  double sigma_m = 1.0;  // 1-sigma error per horizontal axis (north and east alike), m
  std::string source;    // free label ("gnss", "usbl", ...); "" when the file has none
  std::string file;      // where it was read from ("" when made in memory)
  int line = 0;          // its line in `file` (1-based), 0 when made in memory
};

}  // namespace sss
