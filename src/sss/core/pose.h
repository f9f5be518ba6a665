#pragma once
// SE(3) helpers. World frame: local NED (x north, y east, z down), metres. Body frame: x forward,
// y starboard, z down. Euler angles (roll, pitch, yaw; ZYX convention, radians) appear only at
// I/O boundaries and go through the two functions below.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sss {

// R = Rz(yaw) * Ry(pitch) * Rx(roll); rpy = (roll, pitch, yaw) in radians.
Eigen::Matrix3d RotationFromRollPitchYaw(const Eigen::Vector3d& rpy_rad);

// Inverse of RotationFromRollPitchYaw; pitch in [-pi/2, pi/2], roll and yaw in (-pi, pi].
Eigen::Vector3d RollPitchYawFromRotation(const Eigen::Matrix3d& rotation);

// Wraps an angle to (-pi, pi].
double WrapAngle(double angle_rad);

// Interpolates two poses: linear in translation, slerp in rotation; t in [0, 1].
Eigen::Isometry3d InterpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                                  double t);

}  // namespace sss
