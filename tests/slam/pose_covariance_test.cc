// The relative pose's covariance by the landmarks' Schur complement against Ceres's Covariance
// (sparse QR of the whole Jacobian) on a problem of the relative-pose shape: a pose (t, omega),
// landmarks seen by residuals of their own and by residuals with the pose, a prior on the pose.
#include "sss/slam/pose_covariance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace sss::slam {
namespace {

struct OnLandmark {  // two nonlinear residuals of one landmark
  double a, b;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = T(0.1) * x[0] * x[0] + x[1] - T(a);
    r[1] = x[1] - T(2.0) * x[2] + sin(x[0]) - T(b);
    return true;
  }
};

struct WithPose {  // two residuals of the pose and one landmark
  double a, b;
  template <typename T>
  bool operator()(const T* t, const T* w, const T* x, T* r) const {
    r[0] = x[0] - t[0] + w[2] * x[1] - T(0.3) * t[1] - T(a);
    r[1] = x[2] - t[2] - w[0] * x[1] + w[1] * x[0] * x[0] - T(b);
    return true;
  }
};

struct PosePrior {  // t and omega around zero, sigmas 2 and 0.1
  template <typename T>
  bool operator()(const T* t, const T* w, T* r) const {
    for (int i = 0; i < 3; ++i) r[i] = t[i] / T(2.0), r[3 + i] = w[i] / T(0.1);
    return true;
  }
};

struct PoseProblem {
  double t[3], omega[3];
  std::vector<Eigen::Vector3d> landmarks;
  ceres::Problem problem;
};

// `blind`: the landmarks' own residuals do not see their third coordinate (and the pose ones see
// it only through x[2] - t[2], shared by every landmark): the Jacobian is rank-deficient.
void Build(PoseProblem& s, int n, bool blind, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 3; ++i) s.t[i] = 3.0 * u(rng), s.omega[i] = 0.05 * u(rng);
  s.landmarks.resize(n);
  for (Eigen::Vector3d& x : s.landmarks) x = Eigen::Vector3d(5 * u(rng), 5 * u(rng), 5 * u(rng));
  for (Eigen::Vector3d& x : s.landmarks) {
    if (blind) {
      s.problem.AddResidualBlock(new ceres::AutoDiffCostFunction<WithPose, 2, 3, 3, 3>(new WithPose{u(rng), u(rng)}),
                                 nullptr, s.t, s.omega, x.data());
      continue;
    }
    s.problem.AddResidualBlock(new ceres::AutoDiffCostFunction<OnLandmark, 2, 3>(new OnLandmark{u(rng), u(rng)}),
                               nullptr, x.data());
    s.problem.AddResidualBlock(new ceres::AutoDiffCostFunction<WithPose, 2, 3, 3, 3>(new WithPose{u(rng), u(rng)}),
                               nullptr, s.t, s.omega, x.data());
  }
  s.problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PosePrior, 6, 3, 3>(new PosePrior), nullptr, s.t, s.omega);
}

TEST(PoseCovarianceTest, EqualsCeresCovarianceOfThePoseBlocks) {
  for (const int n : {1, 7, 40}) {
    PoseProblem s;
    Build(s, n, false, 17u + n);
    const std::optional<Eigen::Matrix<double, 6, 6>> schur = PoseCovariance(s.problem, s.t, s.omega, s.landmarks);
    ASSERT_TRUE(schur.has_value()) << n;
    ceres::Covariance::Options options;
    options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
    ceres::Covariance covariance(options);
    const std::vector<std::pair<const double*, const double*>> blocks = {{s.t, s.t}, {s.t, s.omega}, {s.omega, s.omega}};
    ASSERT_TRUE(covariance.Compute(blocks, &s.problem));
    Eigen::Matrix<double, 3, 3, Eigen::RowMajor> tt, to, oo;
    covariance.GetCovarianceBlock(s.t, s.t, tt.data());
    covariance.GetCovarianceBlock(s.t, s.omega, to.data());
    covariance.GetCovarianceBlock(s.omega, s.omega, oo.data());
    Eigen::Matrix<double, 6, 6> ceres_covariance;
    ceres_covariance << tt, to, to.transpose(), oo;
    EXPECT_LT((*schur - ceres_covariance).norm(), 1e-10 * ceres_covariance.norm()) << n;
    EXPECT_GT(ceres_covariance.diagonal().minCoeff(), 1e-6) << n;  // informative: not the prior's alone
    EXPECT_LT(ceres_covariance(0, 0), 4.0) << n;
  }
}

TEST(PoseCovarianceTest, RankDeficientJacobianHasNone) {
  PoseProblem s;
  Build(s, 5, true, 3u);  // each landmark: 3 unknowns, 2 residuals
  EXPECT_FALSE(PoseCovariance(s.problem, s.t, s.omega, s.landmarks).has_value());
  ceres::Covariance::Options options;
  options.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  ceres::Covariance covariance(options);
  const std::vector<std::pair<const double*, const double*>> blocks = {{s.t, s.t}};
  EXPECT_FALSE(covariance.Compute(blocks, &s.problem));
}

}  // namespace
}  // namespace sss::slam
