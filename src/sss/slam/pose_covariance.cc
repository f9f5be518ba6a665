#include "sss/slam/pose_covariance.h"

#include <Eigen/Cholesky>

namespace sss::slam {

std::optional<Eigen::Matrix<double, 6, 6>> PoseCovariance(ceres::Problem& problem, double* t, double* omega,
                                                          std::vector<Eigen::Vector3d>& landmarks) {
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.parameter_blocks = {t, omega};
  for (Eigen::Vector3d& x : landmarks) evaluate.parameter_blocks.push_back(x.data());
  ceres::CRSMatrix jacobian;
  if (!problem.Evaluate(evaluate, nullptr, nullptr, nullptr, &jacobian)) return std::nullopt;
  const int n = static_cast<int>(landmarks.size());
  Eigen::Matrix<double, 6, 6> pose_pose = Eigen::Matrix<double, 6, 6>::Zero();
  std::vector<Eigen::Matrix<double, 6, 3>> pose_landmark(n, Eigen::Matrix<double, 6, 3>::Zero());
  std::vector<Eigen::Matrix3d> landmark_landmark(n, Eigen::Matrix3d::Zero());
  for (int r = 0; r < jacobian.num_rows; ++r) {
    Eigen::Matrix<double, 6, 1> pose = Eigen::Matrix<double, 6, 1>::Zero();
    Eigen::Vector3d point = Eigen::Vector3d::Zero();
    int k = -1;  // the row's landmark
    for (int i = jacobian.rows[r]; i < jacobian.rows[r + 1]; ++i) {
      const int col = jacobian.cols[i];
      if (col < 6) {
        pose[col] = jacobian.values[i];
      } else {
        const int row_landmark = (col - 6) / 3;
        if (k >= 0 && row_landmark != k) return std::nullopt;  // not the structure assumed
        k = row_landmark;
        point[(col - 6) % 3] = jacobian.values[i];
      }
    }
    pose_pose.noalias() += pose * pose.transpose();
    if (k >= 0) {
      pose_landmark[k].noalias() += pose * point.transpose();
      landmark_landmark[k].noalias() += point * point.transpose();
    }
  }
  Eigen::Matrix<double, 6, 6> complement = pose_pose;
  for (int k = 0; k < n; ++k) {
    const Eigen::LLT<Eigen::Matrix3d> block(landmark_landmark[k]);
    if (block.info() != Eigen::Success) return std::nullopt;
    complement.noalias() -= pose_landmark[k] * block.solve(pose_landmark[k].transpose());
  }
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(complement);
  if (llt.info() != Eigen::Success) return std::nullopt;
  Eigen::Matrix<double, 6, 6> covariance = llt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  return Eigen::Matrix<double, 6, 6>(0.5 * (covariance + covariance.transpose()));
}


}  // namespace sss::slam
