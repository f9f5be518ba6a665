#include "sss/core/survey.h"

#include <algorithm>
#include <cmath>

#include "sss/core/pose.h"

namespace sss {

Eigen::Isometry3d PingNav::WorldFromBody() const {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = RotationFromRollPitchYaw(rpy_rad);
  pose.translation() = position_m;
  return pose;
}

int Survey::NumPings() const {
  int total = 0;
  for (const Swath& swath : swaths) total += swath.NumPings();
  return total;
}

std::vector<Trajectory> LoggedNavigation(const Survey& survey) {
  std::vector<Trajectory> out;
  out.reserve(survey.swaths.size());
  for (const Swath& swath : survey.swaths) out.push_back(swath.nav);
  return out;
}

Eigen::Isometry3d WorldFromBodyAtPing(const Trajectory& nav, double ping) {
  if (nav.empty()) return Eigen::Isometry3d::Identity();
  const double clamped = std::clamp(ping, 0.0, static_cast<double>(nav.size() - 1));
  const int i0 = std::min(static_cast<int>(std::floor(clamped)), static_cast<int>(nav.size()) - 1);
  const double t = clamped - i0;
  if (t == 0.0 || i0 + 1 >= static_cast<int>(nav.size())) return nav[i0].WorldFromBody();
  return InterpolatePose(nav[i0].WorldFromBody(), nav[i0 + 1].WorldFromBody(), t);
}

Eigen::Isometry3d WorldFromSensorAtPing(const Trajectory& nav, double ping,
                                        const SonarDescription& sonar, Side side) {
  Eigen::Isometry3d body_from_sensor = Eigen::Isometry3d::Identity();
  body_from_sensor.translation() = sonar.LeverArm(side);
  return WorldFromBodyAtPing(nav, ping) * body_from_sensor;
}

}  // namespace sss
