#include "synthetic_lawnmower.h"

#include <cmath>
#include <numbers>

#include "sss/core/pose.h"

namespace sss::slam {

std::vector<Trajectory> Lawnmower(int lines, double length_m, double spacing_m) {
  std::vector<Trajectory> out(lines);
  const double radius = 0.5 * spacing_m;
  double t = 0.0;
  auto add = [&](int swath, double north, double east, double yaw) {
    PingNav p;
    p.time_s = t++;
    p.position_m = {north, east, 10.0};
    p.rpy_rad = {0.0, 0.0, WrapAngle(yaw)};
    p.altitude_m = 15.0;
    p.speed_mps = 1.0;
    out[swath].push_back(p);
  };
  for (int l = 0; l < lines; ++l) {
    const bool north = l % 2 == 0;
    const double east = l * spacing_m;
    for (int k = 0; k < static_cast<int>(length_m); ++k)
      add(l, north ? k : length_m - k, east, north ? 0.0 : std::numbers::pi);
    if (l + 1 == lines) break;
    const int steps = static_cast<int>(std::numbers::pi * radius);
    for (int k = 0; k < steps; ++k) {
      const double a = std::numbers::pi * k / steps;  // turning right at the north end, left at the south end
      const double n = north ? length_m + radius * std::sin(a) : -radius * std::sin(a);
      const double e = east + radius - radius * std::cos(a);
      add(k < steps / 2 ? l : l + 1, n, e, north ? a : std::numbers::pi - a);
    }
  }
  return out;
}

}  // namespace sss::slam
