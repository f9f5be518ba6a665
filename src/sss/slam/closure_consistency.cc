#include "sss/slam/closure_consistency.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "sss/core/pose.h"

namespace sss::slam {
namespace {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;

// A closure's correction of b relative to a in the world frame: (north, east, yaw).
struct Correction {
  Vector3 value = Vector3::Zero();
  Matrix3 covariance = Matrix3::Identity();
  double travelled_a_m = 0.0, travelled_b_m = 0.0;  // along the survey, of the two pings
};

Correction CorrectionOf(const LoopClosure& c, const std::vector<Trajectory>& nav,
                        const std::vector<std::vector<double>>& travelled, const ClosureConsistencyOptions& o) {
  const Eigen::Isometry3d world_from_a = WorldFromBodyAtPing(nav[c.swath_a], c.ping_a);
  const Eigen::Isometry3d world_from_b = WorldFromBodyAtPing(nav[c.swath_b], c.ping_b);
  const Eigen::Isometry3d corrected_b = world_from_a * c.a_from_b;
  Correction out;
  out.value.head<2>() = (corrected_b.translation() - world_from_b.translation()).head<2>();
  out.value.z() = WrapAngle(RollPitchYawFromRotation(corrected_b.linear()).z() -
                            RollPitchYawFromRotation(world_from_b.linear()).z());
  // Translation covariance (a's frame) into the world; yaw from the rotation vector's z (near
  // level poses, the world and body z axes nearly coincide).
  const Eigen::Matrix2d r = world_from_a.linear().topLeftCorner<2, 2>();
  out.covariance.setZero();
  out.covariance.topLeftCorner<2, 2>() = r * c.covariance.topLeftCorner<2, 2>() * r.transpose();
  const Eigen::Vector2d cross = r * c.covariance.block<2, 1>(0, 5);
  out.covariance.block<2, 1>(0, 2) = cross;
  out.covariance.block<1, 2>(2, 0) = cross.transpose();
  out.covariance(2, 2) = c.covariance(5, 5);
  // Floors: added isotropically so that correlations are kept.
  const double floor_xy = o.min_sigma_m * o.min_sigma_m, floor_yaw = o.min_sigma_yaw_rad * o.min_sigma_yaw_rad;
  out.covariance(0, 0) += floor_xy;
  out.covariance(1, 1) += floor_xy;
  out.covariance(2, 2) += floor_yaw;
  out.travelled_a_m = travelled[c.swath_a][c.ping_a];
  out.travelled_b_m = travelled[c.swath_b][c.ping_b];
  return out;
}

double ChiSquare(const Vector3& d, const Matrix3& covariance) {
  const Eigen::LDLT<Matrix3> ldlt(covariance);
  if (ldlt.info() != Eigen::Success) return 1e300;
  return d.dot(ldlt.solve(d));
}

}  // namespace

std::string ClosureConsistencyOptions::Check() const {
  if (!(max_sigma_m >= 0.0)) return "max_sigma_m: expected a number >= 0 (0 = no limit)";
  if (!(min_sigma_m > 0.0) || !(min_sigma_yaw_rad > 0.0)) return "min_sigma_m, min_sigma_yaw_rad: expected numbers > 0";
  if (!(dr_sigma_fraction >= 0.0) || !(dr_min_sigma_m > 0.0)) return "dr_sigma_fraction >= 0, dr_min_sigma_m > 0 expected";
  if (!(dr_sigma_yaw_rad_per_sqrt_m >= 0.0) || !(dr_min_sigma_yaw_rad > 0.0))
    return "dr_sigma_yaw_rad_per_sqrt_m >= 0, dr_min_sigma_yaw_rad > 0 expected";
  if (!(pair_drift_fraction >= 0.0) || !(pair_drift_yaw_rad_per_sqrt_m >= 0.0))
    return "pair_drift_fraction, pair_drift_yaw_rad_per_sqrt_m: expected numbers >= 0";
  if (!(dr_gate_chi2 > 0.0) || !(pair_gate_chi2 > 0.0)) return "dr_gate_chi2, pair_gate_chi2: expected numbers > 0";
  return "";
}

void TestClosureConsistency(std::vector<LoopClosure>& closures, const std::vector<Trajectory>& nav,
                            const ClosureConsistencyOptions& o) {
  // Distance travelled along the survey to every ping, m (the gaps between swaths included).
  std::vector<std::vector<double>> travelled(nav.size());
  double d = 0.0;
  const PingNav* previous = nullptr;
  for (size_t s = 0; s < nav.size(); ++s)
    for (const PingNav& p : nav[s]) {
      if (previous) d += (p.position_m - previous->position_m).head<2>().norm();
      previous = &p;
      travelled[s].push_back(d);
    }

  std::map<std::pair<int, int>, std::vector<size_t>> by_pair;
  std::vector<Correction> corrections(closures.size());
  for (size_t k = 0; k < closures.size(); ++k) {
    LoopClosure& c = closures[k];
    if (c.outcome != ProblemOutcome::kAccepted) continue;
    if (o.max_sigma_m > 0.0 && std::max(c.covariance(0, 0), c.covariance(1, 1)) > o.max_sigma_m * o.max_sigma_m) {
      c.outcome = ProblemOutcome::kTooUncertain;
      continue;
    }
    corrections[k] = CorrectionOf(c, nav, travelled, o);
    // 1. Against the DR.
    const double distance = std::abs(corrections[k].travelled_b_m - corrections[k].travelled_a_m);
    const double sigma = std::max(o.dr_min_sigma_m, o.dr_sigma_fraction * distance);
    const double sigma_yaw = std::max(o.dr_min_sigma_yaw_rad, o.dr_sigma_yaw_rad_per_sqrt_m * std::sqrt(distance));
    const Matrix3 dr = Vector3(sigma * sigma, sigma * sigma, sigma_yaw * sigma_yaw).asDiagonal();
    if (ChiSquare(corrections[k].value, corrections[k].covariance + dr) > o.dr_gate_chi2) {
      c.outcome = ProblemOutcome::kInconsistentWithDr;
      continue;
    }
    by_pair[{std::min(c.swath_a, c.swath_b), std::max(c.swath_a, c.swath_b)}].push_back(k);
  }

  // 2. Against the other closures of the pair: the largest mutually consistent set.
  for (const auto& [pair, members] : by_pair) {
    const size_t n = members.size();
    std::vector<std::vector<bool>> consistent(n, std::vector<bool>(n, true));
    std::vector<int> degree(n, 0);
    for (size_t i = 0; i < n; ++i)
      for (size_t j = i + 1; j < n; ++j) {
        const Correction& ci = corrections[members[i]];
        const Correction& cj = corrections[members[j]];
        const double apart = std::abs(ci.travelled_a_m - cj.travelled_a_m) + std::abs(ci.travelled_b_m - cj.travelled_b_m);
        const double sigma = o.pair_drift_fraction * apart;
        const double sigma_yaw = o.pair_drift_yaw_rad_per_sqrt_m * std::sqrt(apart);
        const Matrix3 drift = Vector3(sigma * sigma, sigma * sigma, sigma_yaw * sigma_yaw).asDiagonal();
        const bool ok = ChiSquare(ci.value - cj.value, ci.covariance + cj.covariance + drift) <= o.pair_gate_chi2;
        consistent[i][j] = consistent[j][i] = ok;
        if (ok) ++degree[i], ++degree[j];
      }
    // Greedy maximum clique: by degree (ties by position, for determinism), each joins when
    // consistent with all those already in.
    std::vector<size_t> order(n);
    for (size_t i = 0; i < n; ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return degree[x] > degree[y]; });
    std::vector<size_t> clique;
    for (size_t i : order) {
      bool fits = true;
      for (size_t j : clique) fits = fits && consistent[i][j];
      if (fits) clique.push_back(i);
      else closures[members[i]].outcome = ProblemOutcome::kInconsistentWithPair;
    }
  }
}

}  // namespace sss::slam
