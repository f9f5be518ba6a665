#pragma once
// A loop closure between two pings of two swaths: the measured relative body pose with its
// covariance, and what became of it (accepted into the pose graph, or why not).

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sss::slam {

// The fate of one relative-pose problem. The first five come from the problem itself, the rest
// from the acceptance tests (closure_consistency.h) and the pose graph's own test.
enum class ProblemOutcome {
  kAccepted,
  kNotConverged,             // Levenberg-Marquardt did not converge
  kNoCovariance,             // the marginal covariance is not computable or not positive definite
  kDisagreementNotReduced,   // the reference's rule (ClosureAcceptance::kDisagreementReduction)
  kNoGeometry,               // no match reaches the seabed in both swaths
  kInconsistentWithDr,       // farther from the DR than the DR's own uncertainty allows
  kInconsistentWithPair,     // disagrees with the other closures of its swath pair
  kRejectedByGraph,          // its residual after the pose-graph solve fails the chi-square test
  kTooUncertain,             // its horizontal sigma exceeds the acceptance limit
  kPairInconsistentWithGraph,  // its swath pair's closures disagree with the graph (the pair test)
};

// "accepted", "not_converged", ...: the names used in loop_closures.csv and run.json.
std::string OutcomeName(ProblemOutcome outcome);
// The inverse of OutcomeName; false when `name` is none of them.
bool OutcomeFromName(const std::string& name, ProblemOutcome* outcome);

struct LoopClosure {
  int swath_a = 0, ping_a = 0, swath_b = 0, ping_b = 0;
  Eigen::Isometry3d a_from_b = Eigen::Isometry3d::Identity();
  // Covariance of (translation in a's frame, m; rotation vector, rad), left perturbation.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Identity();
  int matches = 0;
  double disagreement_before_m = 0.0;  // mean, along DR
  double disagreement_after_m = 0.0;   // mean, with the estimated relative pose
  ProblemOutcome outcome = ProblemOutcome::kAccepted;
};

}  // namespace sss::slam
