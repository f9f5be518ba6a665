#pragma once
// Simulated absolute position fixes (FixOptions): GNSS at the surface before and after the
// survey, USBL tracking from the ship with multipath outliers, each with its true error.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "sss/core/position_fix.h"
#include "sss/core/survey.h"
#include "sss/sim/options.h"

namespace sss::sim {

// The source labels of the simulated fixes (PositionFix::source).
inline constexpr const char* kGnssSource = "gnss";
inline constexpr const char* kUsblSource = "usbl";

// What a simulated fix got wrong.
struct FixTruth {
  // The fix's position minus the true position, world north and east, m.
  Eigen::Vector2d error_m = Eigen::Vector2d::Zero();
  bool outlier = false;  // a multipath outlier (USBL only)
};

struct SimulatedFixes {
  std::vector<PositionFix> fixes;  // in time order (stable: at equal times GNSS before USBL)
  std::vector<FixTruth> truth;     // truth[i] belongs to fixes[i]
};

// The fixes of a survey whose true trajectory is `truth` (all swaths, in time order, one
// continuous time series). Each fix draws from its own random stream, keyed by `seed`, its source
// and its index, so the fixes do not change any other simulated quantity. With
// options.surface_gnss, fixes.front() is the GNSS fix at the first ping. No pings or
// !options.Enabled(): no fixes. Preconditions: options.Check() is empty; ping times increase.
SimulatedFixes SimulateFixes(const std::vector<Trajectory>& truth, const FixOptions& options,
                             uint64_t seed);

// The true horizontal position (north, east, m) at `time_s`, linear between the two pings
// around it, clamped to the first and last ping. Precondition: at least one ping.
Eigen::Vector2d TruePositionAt(const std::vector<Trajectory>& truth, double time_s);

// Moves every ping of `navigation` horizontally by `offset_m` (north, east, m).
void ShiftHorizontally(std::vector<Trajectory>& navigation, const Eigen::Vector2d& offset_m);

}  // namespace sss::sim
