// Acceptance of loop closures by consistency (against the DR and within a swath pair), the
// graph's own chi-square test, and the DR speed-scale variable of the pose graph, on hand-built
// lawnmower trajectories with known errors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sss/core/pose.h"
#include "sss/slam/closure_consistency.h"
#include "sss/slam/pose_graph.h"
#include "sss/slam/speed_scale_pairs.h"
#include "sss/slam/trajectory_error.h"
#include "synthetic_lawnmower.h"

namespace sss::slam {
namespace {

// The DR of `truth` with a body-frame speed-scale error: every step's horizontal motion x (1 + k).
std::vector<Trajectory> WithSpeedScale(const std::vector<Trajectory>& truth, double k) {
  std::vector<Trajectory> dr = truth;
  const PingNav* previous_truth = nullptr;
  PingNav* previous_dr = nullptr;
  for (size_t s = 0; s < truth.size(); ++s)
    for (size_t p = 0; p < truth[s].size(); ++p) {
      if (previous_truth) {
        Eigen::Isometry3d step = previous_truth->WorldFromBody().inverse() * truth[s][p].WorldFromBody();
        step.translation().head<2>() *= 1.0 + k;
        const Eigen::Isometry3d pose = previous_dr->WorldFromBody() * step;
        dr[s][p].position_m = pose.translation();
        dr[s][p].rpy_rad = RollPitchYawFromRotation(pose.linear());
      }
      previous_truth = &truth[s][p];
      previous_dr = &dr[s][p];
    }
  return dr;
}

// The DR of `truth` with a speed-scale error k and a world-frame velocity error (north, east) of
// `drift_mps` whose direction turns by `turn_rad_per_s`: each step's horizontal motion x (1 + k),
// plus the drift over the step's time.
std::vector<Trajectory> WithScaleAndTurningDrift(const std::vector<Trajectory>& truth, double k, double drift_mps,
                                                 double turn_rad_per_s) {
  std::vector<Trajectory> dr = WithSpeedScale(truth, k);
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();
  const PingNav* previous = nullptr;
  for (size_t s = 0; s < dr.size(); ++s)
    for (size_t p = 0; p < dr[s].size(); ++p) {
      if (previous) {
        const double t = truth[s][p].time_s, dt = t - previous->time_s;
        offset += drift_mps * dt * Eigen::Vector2d(std::cos(turn_rad_per_s * t), std::sin(turn_rad_per_s * t));
      }
      dr[s][p].position_m.head<2>() += offset;
      previous = &truth[s][p];
    }
  return dr;
}

// A closure with the true relative pose of two pings and sigma_m, sigma_rad.
LoopClosure TrueClosure(const std::vector<Trajectory>& truth, int sa, int pa, int sb, int pb, double sigma_m = 0.05,
                        double sigma_rad = 0.001) {
  LoopClosure c;
  c.swath_a = sa, c.ping_a = pa, c.swath_b = sb, c.ping_b = pb;
  c.a_from_b = truth[sa][pa].WorldFromBody().inverse() * truth[sb][pb].WorldFromBody();
  c.covariance.setZero();
  c.covariance.diagonal() << sigma_m * sigma_m, sigma_m * sigma_m, sigma_m * sigma_m, sigma_rad * sigma_rad,
      sigma_rad * sigma_rad, sigma_rad * sigma_rad;
  return c;
}

// The ping of the straight part of a swath nearest to `north_m`.
int PingAtNorth(const Trajectory& swath, double north_m) {
  int best = 0;
  for (int p = 0; p < static_cast<int>(swath.size()); ++p) {
    const bool straight = std::abs(std::sin(swath[p].rpy_rad.z())) < 1e-9;
    if (straight && std::abs(swath[p].position_m.x() - north_m) < std::abs(swath[best].position_m.x() - north_m)) best = p;
  }
  return best;
}

// Closures between neighbouring lines every 20 m, pinging the same north on both.
std::vector<LoopClosure> NeighbourClosures(const std::vector<Trajectory>& truth, double length_m) {
  std::vector<LoopClosure> out;
  for (size_t l = 0; l + 1 < truth.size(); ++l)
    for (int n = 20; n < static_cast<int>(length_m) - 10; n += 20)
      out.push_back(TrueClosure(truth, static_cast<int>(l), PingAtNorth(truth[l], n), static_cast<int>(l) + 1,
                                PingAtNorth(truth[l + 1], n)));
  return out;
}

TEST(ClosureConsistencyTest, KeepsClosuresThatAgreeWithTheDrAndRejectsTheOddOnes) {
  const std::vector<Trajectory> truth = Lawnmower(2, 200.0, 30.0);
  const std::vector<Trajectory> dr = WithSpeedScale(truth, 0.003);  // 0.6 m along-track error at the line's end
  std::vector<LoopClosure> closures = NeighbourClosures(truth, 200.0);
  ASSERT_EQ(closures.size(), 9u);
  LoopClosure shifted = closures[4];                     // 2 m across track off: a biased closure
  shifted.a_from_b.translation().y() += 2.0;
  LoopClosure far = closures[5];                         // 40 m off: a wrong match
  far.a_from_b.translation().x() += 40.0;
  closures.push_back(shifted);
  closures.push_back(far);
  TestClosureConsistency(closures, dr, {});
  for (size_t k = 0; k < 9; ++k) EXPECT_EQ(closures[k].outcome, ProblemOutcome::kAccepted) << "closure " << k;
  EXPECT_EQ(closures[9].outcome, ProblemOutcome::kInconsistentWithPair);
  EXPECT_EQ(closures[10].outcome, ProblemOutcome::kInconsistentWithDr);
  // Outcomes set before the test are left alone.
  std::vector<LoopClosure> failed = {closures[0]};
  failed[0].outcome = ProblemOutcome::kNotConverged;
  TestClosureConsistency(failed, dr, {});
  EXPECT_EQ(failed[0].outcome, ProblemOutcome::kNotConverged);
}

// Closures that confirm the DR exactly are accepted (the reference's 2x rule would drop them all).
TEST(ClosureConsistencyTest, ClosuresConfirmingTheDrAreAccepted) {
  const std::vector<Trajectory> truth = Lawnmower(3, 200.0, 30.0);
  std::vector<LoopClosure> closures = NeighbourClosures(truth, 200.0);
  TestClosureConsistency(closures, truth, {});
  for (const LoopClosure& c : closures) EXPECT_EQ(c.outcome, ProblemOutcome::kAccepted);
}

// A 0.5 % speed-scale error: the graph's free variable finds it from neighbour-line closures, and
// the corrected trajectory is far better than without the variable.
TEST(PoseGraphSpeedScaleTest, EstimatesTheDrSpeedScaleErrorFromLoopClosures) {
  const std::vector<Trajectory> truth = Lawnmower(4, 300.0, 30.0);
  const double k = 0.005;
  const std::vector<Trajectory> dr = WithSpeedScale(truth, k);
  const std::vector<LoopClosure> closures = NeighbourClosures(truth, 300.0);
  PoseGraphReport report;
  PoseGraphOptions calibrated;
  calibrated.estimate_speed_scale = true;
  calibrated.speed_scale_from_pairs = false;      // the graph's free variable alone
  calibrated.speed_scale_min_significance = 0.0;  // the marginal sigma here is 0.4 %: keep the estimate
  const std::vector<Trajectory> with = OptimizePoseGraph(dr, closures, calibrated, &report);
  EXPECT_TRUE(report.speed_scale_used);
  PoseGraphOptions no_scale;
  no_scale.estimate_speed_scale = false;
  const std::vector<Trajectory> without = OptimizePoseGraph(dr, closures, no_scale);
  const double ate_dr = AbsoluteTrajectoryError(dr, truth).rmse_m;
  const double ate_with = AbsoluteTrajectoryError(with, truth).rmse_m;
  const double ate_without = AbsoluteTrajectoryError(without, truth).rmse_m;
  EXPECT_NEAR(report.speed_scale_error, k, 0.0005) << "sigma " << report.speed_scale_sigma << " converged " << report.converged << " solves " << report.solves << " wv " << report.world_velocity_error_mps.transpose();
  EXPECT_GT(report.speed_scale_sigma, 0.0);
  EXPECT_LT(report.speed_scale_sigma, 0.01);  // the marginal under the loose per-step odometry model
  EXPECT_LT(ate_with, 0.25 * ate_dr) << "DR " << ate_dr << " m, without the variable " << ate_without << " m";
  EXPECT_LT(ate_with, 0.7 * ate_without);
  EXPECT_TRUE(report.rejected_closures.empty());
}

// Closures of a lawnmower with 5 lines of 400 m, 50 m apart, every 20 m between neighbours, each
// off by a deterministic pseudo-random error of up to +-`error_m` across track (closures are
// never exact).
std::vector<LoopClosure> NoisyNeighbourClosures(const std::vector<Trajectory>& truth, double error_m) {
  std::vector<LoopClosure> closures = NeighbourClosures(truth, 400.0);
  for (size_t k = 0; k < closures.size(); ++k)
    closures[k].a_from_b.translation().y() += error_m * std::sin(2.3 * static_cast<double>(k * k) + 0.7);
  return closures;
}

// The pairs find a 0.5 % scale within 0.03 % under closure errors of 5 cm and a drift of 5 mm/s
// that turns by a radian per hour (its own drift rate per pair); they find no scale in the same
// survey without one.
TEST(SpeedScalePairsTest, FindsAScaleErrorAndNoneWhereThereIsNone) {
  const std::vector<Trajectory> truth = Lawnmower(5, 400.0, 50.0);
  const std::vector<LoopClosure> closures = NoisyNeighbourClosures(truth, 0.05);
  const double turn = 1.0 / 3600.0;
  const SpeedScaleFromPairs scaled =
      EstimateSpeedScaleFromPairs(WithScaleAndTurningDrift(truth, 0.005, 0.005, turn), closures, {});
  ASSERT_EQ(scaled.pairs.size(), 4u);
  EXPECT_NEAR(scaled.mean, 0.005, 0.0003);
  EXPECT_TRUE(scaled.significant) << "t " << scaled.t;
  for (const PairSpeedScale& p : scaled.pairs) EXPECT_EQ(p.swath_b, p.swath_a + 1);
  const std::vector<Trajectory> unscaled_dr = WithScaleAndTurningDrift(truth, 0.0, 0.005, turn);
  const SpeedScaleFromPairs unscaled = EstimateSpeedScaleFromPairs(unscaled_dr, closures, {});
  ASSERT_EQ(unscaled.pairs.size(), 4u);
  EXPECT_LT(std::abs(unscaled.mean), 0.0005);
  EXPECT_FALSE(unscaled.significant) << "t " << unscaled.t << " mean " << unscaled.mean;
  // A wrong closure in pair 1-2 (3 m off across track, as the acceptance tests may pass) is
  // dropped from its pair's fit; without that it moves the pair's k by 3 m / (19 x 50 m).
  std::vector<LoopClosure> with_outlier = closures;
  LoopClosure wrong = with_outlier[NeighbourClosures(truth, 400.0).size() / 4 + 5];
  ASSERT_EQ(wrong.swath_a, 1);
  wrong.a_from_b.translation().y() += 3.0;
  with_outlier.push_back(wrong);
  const std::vector<Trajectory> scaled_dr = WithScaleAndTurningDrift(truth, 0.005, 0.005, turn);
  const SpeedScaleFromPairs robust = EstimateSpeedScaleFromPairs(scaled_dr, with_outlier, {});
  ASSERT_EQ(robust.pairs.size(), 4u);
  EXPECT_EQ(robust.pairs[1].outliers, 1);
  EXPECT_NEAR(robust.pairs[1].speed_scale, scaled.pairs[1].speed_scale, 1e-4);
  SpeedScalePairsOptions no_trim;
  no_trim.outlier_mads = 1e9;
  const SpeedScaleFromPairs trusting = EstimateSpeedScaleFromPairs(scaled_dr, with_outlier, no_trim);
  EXPECT_EQ(trusting.pairs[1].outliers, 0);
  EXPECT_GT(std::abs(trusting.pairs[1].speed_scale - scaled.pairs[1].speed_scale), 0.001);
  // Fewer pairs than min_pairs: never significant, however clear.
  SpeedScalePairsOptions five;
  five.min_pairs = 5;
  EXPECT_FALSE(EstimateSpeedScaleFromPairs(WithScaleAndTurningDrift(truth, 0.005, 0.005, turn), closures, five).significant);
  // Bad options are named.
  SpeedScalePairsOptions bad;
  bad.min_t = 0.0;
  EXPECT_NE(bad.Check().find("min_t"), std::string::npos);
}

// In the pose graph (the defaults): the scale is used, at the pairs' mean, where the pairs find
// it, and the result is far better than the DR; where they find none, the graph is exactly the
// one without calibration.
TEST(SpeedScalePairsTest, ThePoseGraphUsesTheScaleOnlyWhereThePairsFindIt) {
  const std::vector<Trajectory> truth = Lawnmower(5, 400.0, 50.0);
  const std::vector<LoopClosure> closures = NoisyNeighbourClosures(truth, 0.05);
  const double turn = 1.0 / 3600.0;
  const std::vector<Trajectory> scaled_dr = WithScaleAndTurningDrift(truth, 0.005, 0.005, turn);
  PoseGraphReport report;
  const std::vector<Trajectory> scaled = OptimizePoseGraph(scaled_dr, closures, {}, &report);
  EXPECT_TRUE(report.speed_scale_used);
  EXPECT_EQ(report.speed_scale_error, report.speed_scale_pairs.mean);
  EXPECT_NEAR(report.speed_scale_sigma, report.speed_scale_pairs.sd / 2.0, 1e-12);  // 4 pairs
  EXPECT_NE(DescribeSpeedScale(report).find("4 consecutive swath pairs"), std::string::npos) << DescribeSpeedScale(report);
  PoseGraphOptions off;
  off.estimate_speed_scale = false;
  const std::vector<Trajectory> scaled_off = OptimizePoseGraph(scaled_dr, closures, off);
  const double ate_dr = AbsoluteTrajectoryError(scaled_dr, truth).rmse_m;
  const double ate_on = AbsoluteTrajectoryError(scaled, truth).rmse_m;
  const double ate_off = AbsoluteTrajectoryError(scaled_off, truth).rmse_m;
  EXPECT_LT(ate_on, 0.5 * ate_off) << "DR " << ate_dr << " m";

  const std::vector<Trajectory> unscaled_dr = WithScaleAndTurningDrift(truth, 0.0, 0.005, turn);
  PoseGraphReport unscaled_report;
  const std::vector<Trajectory> unscaled = OptimizePoseGraph(unscaled_dr, closures, {}, &unscaled_report);
  EXPECT_FALSE(unscaled_report.speed_scale_used);
  EXPECT_EQ(unscaled_report.speed_scale_error, 0.0);
  EXPECT_EQ(DescribeSpeedScale(unscaled_report).rfind("no DR speed-scale error found", 0), 0u) << DescribeSpeedScale(unscaled_report);
  const std::vector<Trajectory> unscaled_off = OptimizePoseGraph(unscaled_dr, closures, off);
  for (size_t s = 0; s < unscaled.size(); ++s)
    for (size_t p = 0; p < unscaled[s].size(); ++p)
      ASSERT_EQ(unscaled[s][p].position_m, unscaled_off[s][p].position_m) << "swath " << s << " ping " << p;
}

// A closure 3 m off with 5 cm sigmas among true ones fails the graph's chi-square test and goes.
TEST(PoseGraphGateTest, RemovesTheClosureTheSolutionCannotExplain) {
  const std::vector<Trajectory> truth = Lawnmower(3, 200.0, 30.0);
  std::vector<LoopClosure> closures = NeighbourClosures(truth, 200.0);
  const size_t wrong = 3;
  closures[wrong].a_from_b.translation().y() += 3.0;
  PoseGraphReport report;
  const std::vector<Trajectory> out = OptimizePoseGraph(truth, closures, {}, &report);
  ASSERT_EQ(report.rejected_closures.size(), 1u);
  EXPECT_EQ(report.rejected_closures[0], static_cast<int>(wrong));
  EXPECT_LT(AbsoluteTrajectoryError(out, truth).rmse_m, 0.02);
}

// Closures of lines l and l + 2 every 20 m, all displaced `across_m` across track alike (as two
// lines seen from opposite sides at grazing angles are).
std::vector<LoopClosure> BiasedFarClosures(const std::vector<Trajectory>& truth, double length_m, double across_m) {
  std::vector<LoopClosure> out;
  for (size_t l = 0; l + 2 < truth.size(); ++l)
    for (int n = 20; n < static_cast<int>(length_m) - 10; n += 20) {
      out.push_back(TrueClosure(truth, static_cast<int>(l), PingAtNorth(truth[l], n), static_cast<int>(l) + 2,
                                PingAtNorth(truth[l + 2], n)));
      out.back().a_from_b.translation().y() += across_m;
    }
  return out;
}

// Each biased closure passes the closures' own test (0.4 m against 0.05 m sigmas floored at
// 0.15 m), but the pair as a whole contradicts the neighbour pairs: the pair test removes it.
TEST(PoseGraphPairTest, RemovesTheSwathPairWhoseClosuresDisagreeWithTheGraphAlike) {
  const std::vector<Trajectory> truth = Lawnmower(3, 200.0, 30.0);
  const std::vector<Trajectory>& dr = truth;
  std::vector<LoopClosure> closures = NeighbourClosures(truth, 200.0);
  const size_t neighbours = closures.size();
  // The answer without the biased pair.
  const double ate_clean = AbsoluteTrajectoryError(OptimizePoseGraph(dr, closures, {}), truth).rmse_m;
  const std::vector<LoopClosure> far = BiasedFarClosures(truth, 200.0, -0.4);
  closures.insert(closures.end(), far.begin(), far.end());

  PoseGraphOptions without;
  without.pair_gate_max_median_m = 0.0;
  PoseGraphReport plain;
  const double ate_without = AbsoluteTrajectoryError(OptimizePoseGraph(dr, closures, without, &plain), truth).rmse_m;
  EXPECT_TRUE(plain.rejected_closures.empty());  // every biased closure passes its own test
  EXPECT_TRUE(plain.pair_rejected_closures.empty());

  PoseGraphReport report;
  const double ate = AbsoluteTrajectoryError(OptimizePoseGraph(dr, closures, {}, &report), truth).rmse_m;
  ASSERT_EQ(report.rejected_pairs.size(), 1u);
  EXPECT_EQ(report.rejected_pairs[0], std::make_pair(0, 2));
  ASSERT_EQ(report.pair_rejected_closures.size(), far.size());
  for (size_t k = 0; k < far.size(); ++k) EXPECT_EQ(report.pair_rejected_closures[k], static_cast<int>(neighbours + k));
  EXPECT_NEAR(ate, ate_clean, 1e-3);
  EXPECT_GT(ate_without, ate_clean + 0.02);  // measured: 0.036 m against ~0
}

// With nothing else tying its two lines, a pair's residual is its disagreement with the DR: the
// pair test leaves it (the acceptance tests judge that). Closures all 0.4 m off across track
// against a stiff DR: the graph stays at the DR, their median residual (0.4 m) exceeds the
// limit, and only the tie rule keeps them.
TEST(PoseGraphPairTest, KeepsAPairThatAloneTiesItsLines) {
  const std::vector<Trajectory> truth = Lawnmower(2, 200.0, 30.0);
  std::vector<LoopClosure> closures;
  for (int n = 20; n < 190; n += 20) {
    closures.push_back(TrueClosure(truth, 0, PingAtNorth(truth[0], n), 1, PingAtNorth(truth[1], n)));
    closures.back().a_from_b.translation().y() += 0.4;
  }
  PoseGraphOptions options;
  options.closure_gate_chi2 = 0.0;  // the pair test alone
  options.odometry_translation_fraction = 1e-5;
  options.min_odometry_translation_sigma_m = 1e-5;
  options.odometry_roll_pitch_rad_per_sqrt_m = options.odometry_yaw_rad_per_sqrt_m = 1e-7;
  PoseGraphReport report;
  const std::vector<Trajectory> out = OptimizePoseGraph(truth, closures, options, &report);
  EXPECT_LT(AbsoluteTrajectoryError(out, truth).rmse_m, 0.05);  // the DR held
  EXPECT_TRUE(report.rejected_pairs.empty());
  EXPECT_TRUE(report.pair_rejected_closures.empty());
  // The same error on the middle pair of four lines, which true closures of lines two apart tie
  // through the others: now the pair is removed.
  const std::vector<Trajectory> four = Lawnmower(4, 200.0, 30.0);
  std::vector<LoopClosure> tied = NeighbourClosures(four, 200.0);
  for (LoopClosure& c : tied)
    if (c.swath_a == 1) c.a_from_b.translation().y() += 0.4;
  const std::vector<LoopClosure> far = BiasedFarClosures(four, 200.0, 0.0);
  tied.insert(tied.end(), far.begin(), far.end());
  PoseGraphReport tied_report;
  OptimizePoseGraph(four, tied, options, &tied_report);
  ASSERT_EQ(tied_report.rejected_pairs.size(), 1u);
  EXPECT_EQ(tied_report.rejected_pairs[0], std::make_pair(1, 2));
}

}  // namespace
}  // namespace sss::slam
