#include "sss/slam/correction_through_gaps.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sss/core/pose.h"

namespace sss::slam {
namespace {

// The correction at one graph ping (see the header):
//   T(p) = corrected_ne + R(yaw_offset) (p - recorded_ne).
struct Correction {
  double time_s = 0.0;
  Eigen::Vector2d recorded_ne = Eigen::Vector2d::Zero();   // recorded north/east, m
  Eigen::Vector2d corrected_ne = Eigen::Vector2d::Zero();  // corrected north/east, m
  double yaw_offset_rad = 0.0;                             // corrected - recorded, wrapped
  Eigen::Vector3d offset_depth_roll_pitch = Eigen::Vector3d::Zero();  // m, rad, rad
};

Correction CorrectionOf(const PingNav& recorded, const PingNav& corrected) {
  Correction c;
  c.time_s = recorded.time_s;
  c.recorded_ne = recorded.position_m.head<2>();
  c.corrected_ne = corrected.position_m.head<2>();
  c.yaw_offset_rad = WrapAngle(corrected.rpy_rad.z() - recorded.rpy_rad.z());
  c.offset_depth_roll_pitch = {corrected.position_m.z() - recorded.position_m.z(),
                               corrected.rpy_rad.x() - recorded.rpy_rad.x(),
                               corrected.rpy_rad.y() - recorded.rpy_rad.y()};
  return c;
}

// T(p) of the header, north/east only.
Eigen::Vector2d Apply(const Correction& c, const Eigen::Vector2d& recorded_ne) {
  return c.corrected_ne + Eigen::Rotation2Dd(c.yaw_offset_rad) * (recorded_ne - c.recorded_ne);
}

// The recorded pose moved by the blend (1 - s) T_a + s T_b; s = 0 (a == b) holds one correction.
PingNav Corrected(const PingNav& recorded, const Correction& a, const Correction& b, double s) {
  PingNav out = recorded;
  const Eigen::Vector2d ne = recorded.position_m.head<2>();
  out.position_m.head<2>() = (1.0 - s) * Apply(a, ne) + s * Apply(b, ne);
  const Eigen::Vector3d offset =
      a.offset_depth_roll_pitch + s * (b.offset_depth_roll_pitch - a.offset_depth_roll_pitch);
  out.position_m.z() += offset[0];
  out.rpy_rad.x() += offset[1];
  out.rpy_rad.y() += offset[2];
  const double yaw_offset = a.yaw_offset_rad + s * WrapAngle(b.yaw_offset_rad - a.yaw_offset_rad);
  out.rpy_rad.z() = WrapAngle(recorded.rpy_rad.z() + yaw_offset);
  return out;
}

// Pairs each corrected pose with the recorded ping at its time: pose_of_ping[i] is the pose of
// recorded ping i, or {-1, -1}.
std::vector<PingIndex> MatchByTime(const Trajectory& recorded,
                                   const std::vector<Trajectory>& corrected, double tolerance_s,
                                   int* unmatched) {
  std::vector<PingIndex> pose_of_ping(recorded.size());
  for (int s = 0; s < static_cast<int>(corrected.size()); ++s) {
    for (int p = 0; p < static_cast<int>(corrected[s].size()); ++p) {
      const double t = corrected[s][p].time_s;
      const auto next = std::lower_bound(recorded.begin(), recorded.end(), t - tolerance_s,
                                         [](const PingNav& r, double x) { return r.time_s < x; });
      const auto i = static_cast<std::size_t>(next - recorded.begin());
      if (next == recorded.end() || next->time_s > t + tolerance_s || pose_of_ping[i].Valid()) {
        ++*unmatched;
        continue;
      }
      pose_of_ping[i] = {s, p};
    }
  }
  return pose_of_ping;
}

}  // namespace

std::string CorrectionThroughGapsOptions::Check() const {
  if (!(std::isfinite(time_tolerance_s) && time_tolerance_s >= 0.0)) {
    return "time_tolerance_s must be >= 0";
  }
  return "";
}

EveryPingNavigation CorrectedNavigationForEveryPing(const Trajectory& recorded,
                                                    const std::vector<Trajectory>& corrected,
                                                    const CorrectionThroughGapsOptions& options) {
  if (const std::string problem = options.Check(); !problem.empty()) {
    throw std::invalid_argument("CorrectionThroughGapsOptions: " + problem);
  }
  for (std::size_t i = 1; i < recorded.size(); ++i) {
    if (!(recorded[i].time_s > recorded[i - 1].time_s)) {
      throw std::invalid_argument("CorrectedNavigationForEveryPing: recorded time not increasing");
    }
  }
  EveryPingNavigation out;
  out.graph_ping =
      MatchByTime(recorded, corrected, options.time_tolerance_s, &out.corrected_unmatched);
  std::vector<std::size_t> knots;  // recorded pings with a corrected pose, in time order
  std::vector<Correction> corrections;
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    const PingIndex k = out.graph_ping[i];
    if (!k.Valid()) continue;
    knots.push_back(i);
    corrections.push_back(CorrectionOf(recorded[i], corrected[k.swath][k.ping]));
  }

  out.nav.reserve(recorded.size());
  out.how.reserve(recorded.size());
  std::size_t next = 0;  // the first knot at or after ping i
  for (std::size_t i = 0; i < recorded.size(); ++i) {
    while (next < knots.size() && knots[next] < i) ++next;
    if (knots.empty()) {
      out.nav.push_back(recorded[i]);
      out.how.push_back(PingCorrection::kRecorded);
    } else if (next < knots.size() && knots[next] == i) {
      const PingIndex k = out.graph_ping[i];
      out.nav.push_back(corrected[k.swath][k.ping]);
      out.nav.back().time_s = recorded[i].time_s;  // the recorded clock, within the tolerance
      out.how.push_back(PingCorrection::kInGraph);
    } else if (next == 0 || next == knots.size()) {
      const Correction& nearest = corrections[next == 0 ? 0 : knots.size() - 1];
      out.nav.push_back(Corrected(recorded[i], nearest, nearest, 0.0));
      out.how.push_back(PingCorrection::kHeld);
    } else {
      const Correction& a = corrections[next - 1];
      const Correction& b = corrections[next];
      const double s = (recorded[i].time_s - a.time_s) / (b.time_s - a.time_s);
      out.nav.push_back(Corrected(recorded[i], a, b, s));
      out.how.push_back(PingCorrection::kInterpolated);
    }
  }
  for (const PingCorrection how : out.how) {
    out.in_graph += how == PingCorrection::kInGraph ? 1 : 0;
    out.interpolated += how == PingCorrection::kInterpolated ? 1 : 0;
    out.held += how == PingCorrection::kHeld ? 1 : 0;
    out.recorded += how == PingCorrection::kRecorded ? 1 : 0;
  }
  return out;
}

double MaxHorizontalStep(const Trajectory& nav) {
  double worst = 0.0;
  for (std::size_t i = 1; i < nav.size(); ++i) {
    worst = std::max(worst, (nav[i].position_m - nav[i - 1].position_m).head<2>().norm());
  }
  return worst;
}

}  // namespace sss::slam
