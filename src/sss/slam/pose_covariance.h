#pragma once
// The covariance of a relative pose estimated together with its landmarks.

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <ceres/ceres.h>

namespace sss::slam {

// The 6 x 6 covariance of the pose blocks (t, omega: 3 each) of `problem` at its current values,
// with the landmarks (3 each, `landmarks`) eliminated: (H_pp - sum_k H_pk H_kk^-1 H_kp)^-1 with
// H = J^T J (no loss functions). Every residual may see the pose and at most one landmark, so the
// landmarks' block is block-diagonal; the result is Ceres's Covariance of the two blocks (QR of the
// whole Jacobian) to rounding, in a small fraction of its time. Empty when a landmark's block or
// the complement is not positive definite (a rank-deficient Jacobian), or a residual sees two
// landmarks.
std::optional<Eigen::Matrix<double, 6, 6>> PoseCovariance(ceres::Problem& problem, double* t, double* omega,
                                                          std::vector<Eigen::Vector3d>& landmarks);

}  // namespace sss::slam
