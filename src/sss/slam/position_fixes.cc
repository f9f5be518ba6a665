#include "sss/slam/position_fixes.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace sss::slam {

const char* FixOutcomeName(FixOutcome outcome) {
  switch (outcome) {
    case FixOutcome::kUsed: return "used";
    case FixOutcome::kRejected: return "rejected";
    case FixOutcome::kOutsideSpan: return "outside_span";
    case FixOutcome::kInGap: return "in_gap";
  }
  return "?";
}

std::vector<FixPlacement> PlaceFixes(const std::vector<Trajectory>& trajectories, const std::vector<PositionFix>& fixes,
                                     double max_gap_s) {
  std::vector<double> times;
  for (const Trajectory& t : trajectories)
    for (const PingNav& p : t) times.push_back(p.time_s);
  std::vector<FixPlacement> out(fixes.size());
  if (times.empty()) return out;
  for (size_t k = 0; k < fixes.size(); ++k) {
    const double t = fixes[k].time_s;
    FixPlacement& placement = out[k];
    if (t < times.front() || t > times.back()) continue;  // kOutsideSpan
    // The last ping at or before t.
    const int i = static_cast<int>(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
    if (i == static_cast<int>(times.size()) - 1) {
      placement = {FixOutcome::kUsed, std::max(i - 1, 0), times.size() > 1 ? 1.0 : 0.0};
      continue;
    }
    const double gap = times[i + 1] - times[i];
    if (t > times[i] && gap > max_gap_s) {
      placement.outcome = FixOutcome::kInGap;
      continue;
    }
    placement = {FixOutcome::kUsed, i, gap > 0.0 ? (t - times[i]) / gap : 0.0};
  }
  return out;
}

Eigen::Vector2d PositionAt(const std::vector<const PingNav*>& pings, const FixPlacement& p) {
  const Eigen::Vector2d a = pings[p.ping]->position_m.head<2>();
  if (p.alpha == 0.0 || p.ping + 1 >= static_cast<int>(pings.size())) return a;
  return (1.0 - p.alpha) * a + p.alpha * pings[p.ping + 1]->position_m.head<2>();
}

Eigen::Vector2d RigidMotion2::Apply(const Eigen::Vector2d& p) const {
  return Eigen::Rotation2Dd(yaw_rad) * (p - about_m) + about_m + translation_m;
}

RigidMotion2 AlignToFixes(const std::vector<Eigen::Vector2d>& from, const std::vector<PositionFix>& fixes,
                          const AlignmentOptions& o) {
  RigidMotion2 motion;
  const size_t n = std::min(from.size(), fixes.size());
  if (n == 0) return motion;
  // Start: the per-axis median offset (robust to a minority of outliers).
  for (int axis = 0; axis < 2; ++axis) {
    std::vector<double> offsets;
    for (size_t k = 0; k < n; ++k) offsets.push_back(fixes[k].position_m[axis] - from[k][axis]);
    std::nth_element(offsets.begin(), offsets.begin() + offsets.size() / 2, offsets.end());
    motion.translation_m[axis] = offsets[offsets.size() / 2];
  }
  // Note: rotations in the world frame (x north, y east) with yaw from north towards east are
  // the ordinary counter-clockwise rotations of (x, y) by yaw.
  for (int iteration = 0; iteration < o.iterations; ++iteration) {
    std::vector<double> weight(n);
    double sum_w = 0.0;
    Eigen::Vector2d centre_from = Eigen::Vector2d::Zero(), centre_to = Eigen::Vector2d::Zero();
    for (size_t k = 0; k < n; ++k) {
      const double sigma = fixes[k].sigma_m;
      const double r = (motion.Apply(from[k]) - fixes[k].position_m).norm() / (sigma * o.loss_scale);
      weight[k] = 1.0 / (sigma * sigma * (1.0 + r * r));
      sum_w += weight[k];
      centre_from += weight[k] * from[k];
      centre_to += weight[k] * fixes[k].position_m;
    }
    centre_from /= sum_w;
    centre_to /= sum_w;
    double spread2 = 0.0, cross = 0.0, dot = 0.0;
    for (size_t k = 0; k < n; ++k) {
      const Eigen::Vector2d a = from[k] - centre_from, b = fixes[k].position_m - centre_to;
      spread2 += weight[k] * a.squaredNorm();
      dot += weight[k] * a.dot(b);
      cross += weight[k] * (a.x() * b.y() - a.y() * b.x());
    }
    motion.about_m = centre_from;
    motion.yaw_rad = std::sqrt(spread2 / sum_w) >= o.min_spread_for_rotation_m ? std::atan2(cross, dot) : 0.0;
    motion.translation_m = centre_to - centre_from;
  }
  return motion;
}

}  // namespace sss::slam
