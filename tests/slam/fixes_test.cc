// Absolute position fixes in the pose graph: placement on the pings, the robust alignment, the
// heading bias they make observable, and outlier fixes, on hand-built lawnmower trajectories
// whose DR comes from the simulator's INS/DVL model with known errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "sss/sim/vehicle.h"
#include "sss/slam/pose_graph.h"
#include "sss/slam/position_fixes.h"
#include "sss/slam/trajectory_error.h"
#include "synthetic_lawnmower.h"

namespace sss::slam {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The DR of `truth` with a constant heading bias and speed-scale error and white noise only.
std::vector<Trajectory> InsDr(const std::vector<Trajectory>& truth, double heading_bias_rad, double speed_scale) {
  sim::DeadReckoningOptions o;
  o.drift_percent = 0.0;  // no random-sign or world-frame parts: the errors are the ones given
  o.heading_bias_rad = heading_bias_rad;
  o.speed_scale_error = speed_scale;
  return sim::IntegrateDeadReckoning(truth, o, 7);
}

// Fixes of the true position every `interval_s` (at ping times), Gaussian error of sigma_m.
std::vector<PositionFix> TrueFixes(const std::vector<Trajectory>& truth, int interval_s, double sigma_m, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_m);
  std::vector<PositionFix> fixes;
  int count = 0;
  for (const Trajectory& t : truth)
    for (const PingNav& p : t)
      if (count++ % interval_s == 0) {
        PositionFix f;
        f.time_s = p.time_s;
        f.position_m = p.position_m.head<2>() + Eigen::Vector2d(noise(rng), noise(rng));
        f.sigma_m = sigma_m;
        fixes.push_back(f);
      }
  return fixes;
}

double MaxHorizontalDifference(const std::vector<Trajectory>& a, const std::vector<Trajectory>& b) {
  double worst = 0.0;
  for (size_t s = 0; s < a.size(); ++s)
    for (size_t p = 0; p < a[s].size(); ++p)
      worst = std::max(worst, (a[s][p].position_m - b[s][p].position_m).head<2>().norm());
  return worst;
}

TEST(PlaceFixesTest, PlacesBetweenPingsAndIgnoresOutsideAndGaps) {
  std::vector<Trajectory> t(2);
  for (double time : {10.0, 11.0, 12.0}) t[0].push_back(PingNav{.time_s = time});
  for (double time : {30.0, 31.0}) t[1].push_back(PingNav{.time_s = time});
  std::vector<PositionFix> fixes(7);
  const double times[] = {9.0, 10.0, 11.25, 20.0, 12.0, 31.0, 31.5};
  for (int k = 0; k < 7; ++k) fixes[k].time_s = times[k];
  const std::vector<FixPlacement> p = PlaceFixes(t, fixes, 5.0);
  EXPECT_EQ(p[0].outcome, FixOutcome::kOutsideSpan);
  EXPECT_EQ(p[1].outcome, FixOutcome::kUsed);
  EXPECT_EQ(p[1].ping, 0);
  EXPECT_EQ(p[1].alpha, 0.0);
  EXPECT_EQ(p[2].ping, 1);
  EXPECT_DOUBLE_EQ(p[2].alpha, 0.25);
  EXPECT_EQ(p[3].outcome, FixOutcome::kInGap);  // 12 s .. 30 s is a turn
  EXPECT_EQ(p[4].outcome, FixOutcome::kUsed);   // at the ping before the gap
  EXPECT_EQ(p[4].ping, 2);
  EXPECT_EQ(p[5].outcome, FixOutcome::kUsed);   // the last ping
  EXPECT_EQ(p[5].ping, 3);
  EXPECT_EQ(p[5].alpha, 1.0);
  EXPECT_EQ(p[6].outcome, FixOutcome::kOutsideSpan);
}

TEST(AlignToFixesTest, RecoversARotationAndShiftDespiteAnOutlier) {
  RigidMotion2 truth;
  truth.yaw_rad = 0.5 * kDeg;
  truth.about_m = {100.0, 50.0};
  truth.translation_m = {3.0, -2.0};
  std::vector<Eigen::Vector2d> from;
  std::vector<PositionFix> fixes;
  for (int k = 0; k < 40; ++k) {
    from.emplace_back(10.0 * k, (k % 5) * 20.0);
    PositionFix f;
    f.position_m = truth.Apply(from.back());
    f.sigma_m = 2.0;
    fixes.push_back(f);
  }
  fixes[17].position_m += Eigen::Vector2d(30.0, 25.0);  // multipath
  const RigidMotion2 fit = AlignToFixes(from, fixes);
  for (int k = 0; k < 40; ++k) {
    if (k == 17) continue;
    EXPECT_LT((fit.Apply(from[k]) - truth.Apply(from[k])).norm(), 0.05) << k;
  }
  EXPECT_NEAR(fit.yaw_rad, truth.yaw_rad, 0.01 * kDeg);
}

// The check: a known 0.3 deg heading bias (and a 0.2 % speed scale), USBL fixes every
// 10 s of 0.5 m: the bias is found to within 0.02 deg and the trajectory follows the truth.
TEST(PoseGraphFixesTest, EstimatesTheHeadingBiasFromUsblFixes) {
  const std::vector<Trajectory> truth = Lawnmower(5, 600.0, 40.0);
  const double bias = 0.3 * kDeg;
  const std::vector<Trajectory> dr = InsDr(truth, bias, 0.002);
  const std::vector<PositionFix> fixes = TrueFixes(truth, 10, 0.5, 1);
  PoseGraphReport report;
  const std::vector<Trajectory> out = OptimizePoseGraph(dr, {}, fixes, {}, &report);
  EXPECT_TRUE(report.heading_bias_estimated);
  EXPECT_NEAR(report.heading_bias_rad, bias, 0.02 * kDeg) << "sigma " << report.heading_bias_sigma_rad / kDeg << " deg";
  EXPECT_GT(report.heading_bias_sigma_rad, 0.0);
  EXPECT_LT(report.heading_bias_sigma_rad, 0.05 * kDeg);
  // The scale is shared with the loose per-step odometry (2 % of each step): within 3 of its sigmas.
  EXPECT_LT(report.speed_scale_sigma, 0.001);
  EXPECT_NEAR(report.speed_scale_error, 0.002, 3.0 * report.speed_scale_sigma);
  const double ate_dr = AbsoluteTrajectoryError(dr, truth).horizontal_rmse_m;
  const double ate = AbsoluteTrajectoryError(out, truth).horizontal_rmse_m;
  EXPECT_GT(ate_dr, 1.5);  // the bias alone: ~0.005 x the distance from the start
  EXPECT_LT(ate, 0.15) << "DR " << ate_dr;
  EXPECT_EQ(report.fixes_used, static_cast<int>(fixes.size()));
  EXPECT_EQ(report.fixes_rejected, 0);
}

// The default graph has poses only at the pings around each fix (and the swaths' ends); its
// heading factors stand for the track since the previous key pose. Against one pose per ping:
// the same heading bias and speed scale, the trajectory within millimetres (measured 1.1 mm at most).
TEST(PoseGraphFixesTest, KeyPosesAtTheFixesGiveThePerPingAnswer) {
  const std::vector<Trajectory> truth = Lawnmower(5, 600.0, 40.0);
  const std::vector<Trajectory> dr = InsDr(truth, 0.3 * kDeg, 0.002);
  const std::vector<PositionFix> fixes = TrueFixes(truth, 10, 0.5, 1);
  PoseGraphOptions every_ping;
  every_ping.key_poses_at_constraints = false;
  PoseGraphReport per_ping_report, key_report;
  const std::vector<Trajectory> per_ping = OptimizePoseGraph(dr, {}, fixes, every_ping, &per_ping_report);
  const std::vector<Trajectory> key = OptimizePoseGraph(dr, {}, fixes, {}, &key_report);
  EXPECT_LT(key_report.poses, key_report.pings / 4);
  EXPECT_EQ(per_ping_report.poses, per_ping_report.pings);
  EXPECT_NEAR(key_report.heading_bias_rad, per_ping_report.heading_bias_rad, 0.005 * kDeg);
  EXPECT_NEAR(key_report.speed_scale_error, per_ping_report.speed_scale_error, 0.0002);
  const double difference = MaxHorizontalDifference(key, per_ping);
  std::printf("key poses %d of %d pings; largest difference to the per-ping graph %.4f m\n", key_report.poses,
              key_report.pings, difference);
  EXPECT_LT(difference, 0.005);
}

// The same with key poses every 5 m: the pings around each fix are key poses, so the fixes act as
// in the per-ping graph.
TEST(PoseGraphFixesTest, KeyPosesFindTheHeadingBiasToo) {
  const std::vector<Trajectory> truth = Lawnmower(5, 600.0, 40.0);
  const double bias = 0.3 * kDeg;
  const std::vector<Trajectory> dr = InsDr(truth, bias, 0.002);
  const std::vector<PositionFix> fixes = TrueFixes(truth, 10, 0.5, 1);
  PoseGraphOptions keyed;
  keyed.key_poses_at_constraints = false;
  keyed.key_pose_spacing_m = 5.0;
  PoseGraphReport report;
  const std::vector<Trajectory> out = OptimizePoseGraph(dr, {}, fixes, keyed, &report);
  EXPECT_LT(report.poses, report.pings / 2);
  EXPECT_NEAR(report.heading_bias_rad, bias, 0.02 * kDeg);
  EXPECT_LT(AbsoluteTrajectoryError(out, truth).horizontal_rmse_m, 0.15);
  EXPECT_EQ(report.fixes_used, static_cast<int>(fixes.size()));
}

// A fix 40 m off with a 2 m sigma: rejected, and the trajectory moves by less than 0.1 m.
TEST(PoseGraphFixesTest, AnOutlierFixIsRejectedAndDoesNotMoveTheTrajectory) {
  const std::vector<Trajectory> truth = Lawnmower(3, 400.0, 40.0);
  const std::vector<Trajectory> dr = InsDr(truth, 0.3 * kDeg, 0.003);
  std::vector<PositionFix> fixes = TrueFixes(truth, 10, 2.0, 2);
  const std::vector<Trajectory> clean = OptimizePoseGraph(dr, {}, fixes, {});
  const size_t outlier = fixes.size() / 2;
  fixes[outlier].position_m += Eigen::Vector2d(40.0 * std::cos(1.0), 40.0 * std::sin(1.0));
  PoseGraphReport report;
  const std::vector<Trajectory> out = OptimizePoseGraph(dr, {}, fixes, {}, &report);
  EXPECT_EQ(report.fix_outcomes[outlier], FixOutcome::kRejected);
  EXPECT_EQ(report.fixes_rejected, 1);
  EXPECT_GT(report.fix_residual_m[outlier].norm(), 35.0);
  EXPECT_LT(MaxHorizontalDifference(out, clean), 0.1);
  // Without the robust loss and the test it pulls the trajectory by metres.
  PoseGraphOptions plain;
  plain.fix_loss_scale = 0.0;
  plain.fix_gate_chi2 = 0.0;
  EXPECT_GT(MaxHorizontalDifference(OptimizePoseGraph(dr, {}, fixes, plain), clean), 0.5);
}

// Surface GNSS at the first and last ping only (1.5 m): the heading bias rotation is mostly removed.
TEST(PoseGraphFixesTest, SurfaceFixesAtStartAndEndRemoveMostOfAHeadingBias) {
  const std::vector<Trajectory> truth = Lawnmower(5, 600.0, 40.0);
  const std::vector<Trajectory> dr = InsDr(truth, 0.4 * kDeg, 0.0);
  std::vector<PositionFix> fixes(2);
  fixes[0].time_s = truth.front().front().time_s, fixes[0].position_m = truth.front().front().position_m.head<2>();
  fixes[1].time_s = truth.back().back().time_s, fixes[1].position_m = truth.back().back().position_m.head<2>();
  fixes[0].position_m += Eigen::Vector2d(0.8, -0.5), fixes[1].position_m += Eigen::Vector2d(-0.6, 1.0);
  for (PositionFix& f : fixes) f.sigma_m = 1.5;
  PoseGraphReport report;
  const std::vector<Trajectory> out = OptimizePoseGraph(dr, {}, fixes, {}, &report);
  const double ate_dr = AbsoluteTrajectoryError(dr, truth).horizontal_rmse_m;
  const double ate = AbsoluteTrajectoryError(out, truth).horizontal_rmse_m;
  EXPECT_LT(ate, 0.5 * ate_dr) << "DR " << ate_dr << " m, bias " << report.heading_bias_rad / kDeg << " deg, align "
                               << report.initial_alignment.yaw_rad / kDeg << " scale " << report.speed_scale_error
                               << " used " << report.speed_scale_used << " wv "
                               << report.world_velocity_error_mps.transpose() << " solves " << report.solves
                               << " conv " << report.converged << " cost " << report.initial_cost << " -> "
                               << report.final_cost;
  // Two fixes 620 m apart with 1.5 m errors fix the rotation to ~0.15 deg (1 sigma).
  EXPECT_NEAR(report.heading_bias_rad, 0.4 * kDeg, 0.25 * kDeg);
}

// Fixes all outside the pings' time span: nothing changes.
TEST(PoseGraphFixesTest, FixesOutsideTheSpanLeaveTheDrUnchanged) {
  const std::vector<Trajectory> truth = Lawnmower(2, 100.0, 40.0);
  const std::vector<Trajectory> dr = InsDr(truth, 0.3 * kDeg, 0.0);
  std::vector<PositionFix> fixes(1);
  fixes[0].time_s = truth.back().back().time_s + 100.0;
  PoseGraphReport report;
  const std::vector<Trajectory> out = OptimizePoseGraph(dr, {}, fixes, {}, &report);
  EXPECT_EQ(report.fix_outcomes[0], FixOutcome::kOutsideSpan);
  EXPECT_EQ(MaxHorizontalDifference(out, dr), 0.0);
  EXPECT_FALSE(report.heading_bias_estimated);
}

// A fix exactly at the last ping of a swath (its factor also refers to the next swath's first
// ping, not yet in the graph when that swath is solved incrementally): used, and the solve is sound.
TEST(PoseGraphFixesTest, AFixAtTheLastPingOfASwathIsUsed) {
  const std::vector<Trajectory> truth = Lawnmower(3, 200.0, 40.0);
  const std::vector<Trajectory> dr = InsDr(truth, 0.3 * kDeg, 0.0);
  std::vector<PositionFix> fixes = TrueFixes(truth, 25, 1.0, 3);
  PositionFix at_end;
  at_end.time_s = truth[0].back().time_s;
  at_end.position_m = truth[0].back().position_m.head<2>();
  at_end.sigma_m = 1.0;
  fixes.push_back(at_end);
  PoseGraphReport report;
  const std::vector<Trajectory> out = OptimizePoseGraph(dr, {}, fixes, {}, &report);
  EXPECT_EQ(report.fix_outcomes.back(), FixOutcome::kUsed);
  EXPECT_TRUE(report.converged);
  EXPECT_TRUE(std::isfinite(AbsoluteTrajectoryError(out, truth).rmse_m));
  EXPECT_LT(report.fix_residual_m.back().norm(), 3.0);
  // The same as with the fix a microsecond earlier (between the last two pings of the swath).
  fixes.back().time_s -= 1e-6;
  const std::vector<Trajectory> before = OptimizePoseGraph(dr, {}, fixes, {});
  EXPECT_LT(MaxHorizontalDifference(out, before), 0.01);
}

// A single ping spans no time: its fix is not used (and nothing breaks).
TEST(PoseGraphFixesTest, ASinglePingSurveyIgnoresItsFix) {
  std::vector<Trajectory> one(1, Trajectory(1));
  one[0][0].time_s = 5.0;
  std::vector<PositionFix> fixes(1);
  fixes[0].time_s = 5.0;
  fixes[0].position_m = {3.0, 4.0};
  PoseGraphReport report;
  const std::vector<Trajectory> out = OptimizePoseGraph(one, {}, fixes, {}, &report);
  EXPECT_EQ(report.fix_outcomes[0], FixOutcome::kOutsideSpan);
  EXPECT_EQ(out[0][0].position_m, one[0][0].position_m);
}

}  // namespace
}  // namespace sss::slam
