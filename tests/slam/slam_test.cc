// The back end: cost Jacobians against numerical differentiation, a relative pose recovered from
// two synthetic pings with known truth, the depth ambiguity of paper Fig. 13, and the pose graph
// on `small` (better than DR; a wrong loop closure with a tight covariance does no harm).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include <ceres/ceres.h>

#include "sss/core/pose.h"
#include "sss/core/sonar_geometry.h"
#include "sss/match/survey_matcher.h"
#include "sss/sim/random.h"
#include "sss/sim/simulator.h"
#include "sss/slam/costs.h"
#include "sss/slam/pose_graph.h"
#include "sss/slam/relative_pose.h"
#include "sss/slam/trajectory_error.h"

namespace sss::slam {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Evaluates a cost function's Jacobians analytically (autodiff) and by central differences.
void ExpectJacobiansMatchNumeric(const ceres::CostFunction& analytic, const ceres::CostFunction& numeric,
                                 std::vector<std::vector<double>> parameters, double tolerance) {
  const int residuals = analytic.num_residuals();
  std::vector<double*> blocks;
  for (auto& p : parameters) blocks.push_back(p.data());
  std::vector<std::vector<double>> ja(parameters.size()), jn(parameters.size());
  std::vector<double*> pa, pn;
  for (size_t b = 0; b < parameters.size(); ++b) {
    ja[b].resize(residuals * parameters[b].size());
    jn[b].resize(residuals * parameters[b].size());
    pa.push_back(ja[b].data());
    pn.push_back(jn[b].data());
  }
  std::vector<double> ra(residuals), rn(residuals);
  ASSERT_TRUE(analytic.Evaluate(blocks.data(), ra.data(), pa.data()));
  ASSERT_TRUE(numeric.Evaluate(blocks.data(), rn.data(), pn.data()));
  for (int i = 0; i < residuals; ++i) EXPECT_NEAR(ra[i], rn[i], 1e-9);
  for (size_t b = 0; b < parameters.size(); ++b)
    for (size_t k = 0; k < ja[b].size(); ++k) {
      const double scale = std::max(1.0, std::abs(ja[b][k]));
      EXPECT_NEAR(ja[b][k], jn[b][k], tolerance * scale) << "block " << b << " entry " << k;
    }
}

Eigen::Isometry3d Pose(const Eigen::Vector3d& t, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  p.linear() = RotationFromRollPitchYaw(rpy);
  p.translation() = t;
  return p;
}

TEST(SlamCostTest, KeypointMeasurementJacobiansMatchNumericalDifferentiation) {
  const Eigen::Isometry3d body_from_sensor = Pose({1.5, 0.25, 0.3}, {0.01, -0.02, 0.03});
  const Eigen::Quaterniond q = Eigen::Quaterniond(RotationFromRollPitchYaw({0.02, -0.01, 1.2})).normalized();
  std::vector<std::vector<double>> params = {{10.0, -4.0, 60.0}, {q.x(), q.y(), q.z(), q.w()}, {12.0, 35.0, 79.0}};
  using Cost = KeypointMeasurementCost;
  Cost* functor = new Cost(body_from_sensor, 40.0, 0.1, 0.1 * kDeg);
  ceres::AutoDiffCostFunction<Cost, 2, 3, 4, 3> analytic(functor);
  ceres::NumericDiffCostFunction<Cost, ceres::CENTRAL, 2, 3, 4, 3> numeric(new Cost(body_from_sensor, 40.0, 0.1, 0.1 * kDeg));
  ExpectJacobiansMatchNumeric(analytic, numeric, params, 1e-5);
}

TEST(SlamCostTest, RelativeKeypointAndPoseJacobiansMatchNumericalDifferentiation) {
  const Eigen::Isometry3d world_from_a = Pose({100.0, 20.0, 60.0}, {0.01, 0.02, 0.4});
  const Eigen::Quaterniond q_dr(RotationFromRollPitchYaw({0.0, 0.01, std::numbers::pi}));
  const Eigen::Isometry3d b_from_sensor = Pose({1.0, -0.2, 0.3}, {0.0, 0.0, 0.0});
  {
    using Cost = RelativeKeypointCost;
    ceres::AutoDiffCostFunction<Cost, 2, 3, 3, 3> analytic(new Cost(world_from_a, q_dr, b_from_sensor, 45.0, 0.1, 0.1 * kDeg));
    ceres::NumericDiffCostFunction<Cost, ceres::CENTRAL, 2, 3, 3, 3> numeric(
        new Cost(world_from_a, q_dr, b_from_sensor, 45.0, 0.1, 0.1 * kDeg));
    ExpectJacobiansMatchNumeric(analytic, numeric, {{3.0, 50.0, 0.2}, {0.01, -0.02, 0.03}, {130.0, 45.0, 78.0}}, 1e-5);
  }
  {
    using Cost = RelativePoseCost;
    Eigen::Matrix<double, 6, 6> sqrt_info = Eigen::Matrix<double, 6, 6>::Identity();
    sqrt_info(0, 1) = 0.3;
    const Eigen::Isometry3d measured = Pose({1.0, 49.0, 0.1}, {0.01, 0.0, 3.1});
    ceres::AutoDiffCostFunction<Cost, 6, 3, 4, 3, 4> analytic(new Cost(measured, sqrt_info));
    ceres::NumericDiffCostFunction<Cost, ceres::CENTRAL, 6, 3, 4, 3, 4> numeric(new Cost(measured, sqrt_info));
    const Eigen::Quaterniond qa(RotationFromRollPitchYaw({0.01, 0.02, 0.4})), qb(RotationFromRollPitchYaw({0.0, 0.01, 3.5}));
    ExpectJacobiansMatchNumeric(analytic, numeric,
                                {{1.0, 2.0, 3.0}, {qa.x(), qa.y(), qa.z(), qa.w()}, {4.0, 50.0, 3.2}, {qb.x(), qb.y(), qb.z(), qb.w()}},
                                1e-5);
  }
}

TEST(SlamCostTest, CalibratedOdometryJacobiansMatchNumericalDifferentiation) {
  using Cost = CalibratedOdometryCost;
  Eigen::Matrix<double, 6, 6> sqrt_info = Eigen::Matrix<double, 6, 6>::Identity() * 20.0;
  sqrt_info(1, 5) = 0.4;
  const Eigen::Isometry3d measured = Pose({0.5, 0.02, 0.01}, {0.0, 0.001, 0.002});
  ceres::AutoDiffCostFunction<Cost, 6, 3, 4, 3, 4, 1, 2> analytic(new Cost(measured, 0.25, sqrt_info));
  ceres::NumericDiffCostFunction<Cost, ceres::CENTRAL, 6, 3, 4, 3, 4, 1, 2> numeric(new Cost(measured, 0.25, sqrt_info));
  const Eigen::Quaterniond qa(RotationFromRollPitchYaw({0.01, 0.02, 0.4})), qb(RotationFromRollPitchYaw({0.01, 0.021, 0.402}));
  ExpectJacobiansMatchNumeric(analytic, numeric,
                              {{1.0, 2.0, 3.0}, {qa.x(), qa.y(), qa.z(), qa.w()}, {1.46, 2.19, 3.01},
                               {qb.x(), qb.y(), qb.z(), qb.w()}, {0.004}, {0.01, -0.02}},
                              1e-5);
  // With no calibration error the cost is RelativePoseCost's.
  RelativePoseCost plain(measured, sqrt_info);
  const Cost calibrated(measured, 0.25, sqrt_info);
  const double ta[3] = {1.0, 2.0, 3.0}, tb[3] = {1.46, 2.19, 3.01}, k[1] = {0.0}, v[2] = {0.0, 0.0};
  const double q_a[4] = {qa.x(), qa.y(), qa.z(), qa.w()}, q_b[4] = {qb.x(), qb.y(), qb.z(), qb.w()};
  double r1[6], r2[6];
  plain(ta, q_a, tb, q_b, r1);
  calibrated(ta, q_a, tb, q_b, k, v, r2);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(r1[i], r2[i], 1e-12);
}

// Two straight lines 60 m apart, flown in opposite directions at 18 m altitude over a flat seabed
// at 80 m; the DR of line b is off by (2.0, -1.5) m and 0.3 deg of yaw.
struct TwoLines {
  SonarDescription sonar;
  std::vector<Trajectory> truth, dr;
};

TwoLines MakeTwoLines(double altitude_error_b_m = 0.0, Eigen::Vector3d dr_error_t = {2.0, -1.5, 0.0},
                      double dr_error_yaw = 0.3 * kDeg) {
  TwoLines t;
  t.sonar.max_range_m = 100.0;
  t.sonar.bins_per_side = 800;
  t.sonar.port_lever_arm_m = {0.0, -0.2, 0.0};
  t.sonar.starboard_lever_arm_m = {0.0, 0.2, 0.0};
  for (int line = 0; line < 2; ++line) {
    Trajectory nav;
    for (int p = 0; p < 240; ++p) {
      PingNav n;
      n.time_s = line * 1000.0 + p * 0.25;
      const double along = p * 0.5;
      n.position_m = line == 0 ? Eigen::Vector3d(along, 0.0, 62.0) : Eigen::Vector3d(120.0 - along, 60.0, 62.0);
      n.rpy_rad = {0.0, 0.0, line == 0 ? 0.0 : std::numbers::pi};
      n.altitude_m = 18.0;
      nav.push_back(n);
    }
    t.truth.push_back(nav);
  }
  t.dr = t.truth;
  const Eigen::Isometry3d error = Pose(dr_error_t, {0.0, 0.0, dr_error_yaw});
  const Eigen::Vector3d centre = t.truth[1][120].position_m;
  for (PingNav& n : t.dr[1]) {
    Eigen::Isometry3d pose = Pose(n.position_m - centre, n.rpy_rad);
    pose = error * pose;
    n.position_m = pose.translation() + centre;
    n.rpy_rad = RollPitchYawFromRotation(pose.linear());
    n.altitude_m += altitude_error_b_m;
  }
  return t;
}

// Seabed points seen by both lines, as pixel matches (true pixels).
std::vector<PixelMatch> ObservedMatches(const TwoLines& t, const std::vector<Eigen::Vector3d>& points) {
  const std::vector<Eigen::Isometry3d> a = BodyPoses(t.truth[0]), b = BodyPoses(t.truth[1]);
  std::vector<PixelMatch> out;
  for (const Eigen::Vector3d& x : points) {
    const std::vector<PixelObservation> oa = ObservePoint(a, t.sonar, x), ob = ObservePoint(b, t.sonar, x);
    if (oa.size() != 1 || ob.size() != 1) continue;
    out.push_back({0, oa[0].ping, oa[0].column, 1, ob[0].ping, ob[0].column, 0.0});
  }
  return out;
}

std::vector<image::SwathGeoreference> Georeferences(const TwoLines& t) {
  std::vector<image::SwathGeoreference> geos;
  for (const Trajectory& nav : t.dr) geos.emplace_back(nav, t.sonar, t.sonar.SlantAxis(), image::SeabedModel::kFlat);
  return geos;
}

TEST(RelativePoseTest, RecoversTheTrueRelativePoseOfTwoSyntheticPings) {
  const TwoLines t = MakeTwoLines();
  std::vector<Eigen::Vector3d> points;
  for (double north = 45.0; north <= 75.0; north += 3.0)
    for (double east : {-30.0, 12.0, 30.0, 48.0, 85.0}) points.push_back({north, east, 80.0});
  const std::vector<PixelMatch> matches = ObservedMatches(t, points);
  ASSERT_GE(matches.size(), 40u);
  const RelativePoseResult r = EstimateRelativePose(matches, 120, 120, Georeferences(t), t.sonar, RelativePoseOptions{});
  ASSERT_EQ(r.outcome, ProblemOutcome::kAccepted);
  const Eigen::Isometry3d truth = BodyPoses(t.truth[0])[120].inverse() * BodyPoses(t.truth[1])[120];
  const Eigen::Isometry3d dr = BodyPoses(t.dr[0])[120].inverse() * BodyPoses(t.dr[1])[120];
  const double dr_error = (dr.translation() - truth.translation()).head<2>().norm();
  const double error = (r.closure.a_from_b.translation() - truth.translation()).head<2>().norm();
  EXPECT_GT(dr_error, 2.0);
  EXPECT_LT(error, 0.05) << "DR error " << dr_error << " m, " << r.closure.matches << " matches, disagreement "
                         << r.closure.disagreement_before_m << " -> " << r.closure.disagreement_after_m << " m";
  const double yaw_error = std::abs(WrapAngle(RollPitchYawFromRotation(r.closure.a_from_b.linear()).z() -
                                              RollPitchYawFromRotation(truth.linear()).z()));
  EXPECT_LT(yaw_error, 0.02 * kDeg);
  // The covariance: along track known to centimetres; across track (ranges and the landmarks'
  // depth trade off) to about a decimetre.
  EXPECT_LT(std::sqrt(r.closure.covariance(0, 0)), 0.05);
  EXPECT_LT(std::sqrt(r.closure.covariance(1, 1)), 0.2);
  EXPECT_LT(r.closure.disagreement_after_m, 0.1 * r.closure.disagreement_before_m);
}

// Paper Fig. 13 (left): a landmark between two lines, seen from both. With line b's altitude 3 m
// wrong its geo-referenced point is at the wrong depth and the two range circles leave the
// landmark's depth free; the depth prior (from the nearer ping) pins it.
TEST(RelativePoseTest, DepthPriorResolvesTheDegenerateDepth) {
  const TwoLines t = MakeTwoLines(3.0);
  const std::vector<Eigen::Vector3d> points = {{60.0, 27.0, 80.0}};
  const std::vector<PixelMatch> matches = ObservedMatches(t, points);
  ASSERT_EQ(matches.size(), 1u);
  RelativePoseOptions with, without;
  // The paper's prior (the seabed under the nearer ping): line b's wrong altitude does not enter
  // it. The prior interpolated between the two nadirs (our default for opposite-side views)
  // trusts both altitudes, so it would carry half of b's 3 m error.
  with.depth_prior_interpolate = false;
  without.depth_prior = false;
  const RelativePoseResult a = EstimateRelativePose(matches, 120, 120, Georeferences(t), t.sonar, with);
  const RelativePoseResult b = EstimateRelativePose(matches, 120, 120, Georeferences(t), t.sonar, without);
  ASSERT_EQ(a.landmarks.size(), 1u);
  ASSERT_EQ(b.landmarks.size(), 1u);
  const double depth_error_with = std::abs(a.landmarks[0].position_m.z() - 80.0);
  const double depth_error_without = std::abs(b.landmarks[0].position_m.z() - 80.0);
  EXPECT_LT(depth_error_with, 0.3);
  EXPECT_GT(depth_error_without, 3.0 * depth_error_with) << "with " << depth_error_with << " m";
}

// The same landmark with line b's altitude 3 m wrong, and a third line flown right over it (its
// altitude right). The prior interpolated between a's and b's nadirs carries half of b's error;
// the one from the survey's nearest nadir (depth_prior_any_swath) reads the seabed under the
// third line.
TEST(RelativePoseTest, DepthPriorFromANadirOverheadIgnoresTheWrongAltitude) {
  const TwoLines t = MakeTwoLines(3.0);
  const std::vector<Eigen::Vector3d> points = {{60.0, 27.0, 80.0}};
  const std::vector<PixelMatch> matches = ObservedMatches(t, points);
  ASSERT_EQ(matches.size(), 1u);
  Trajectory overhead = t.truth[0];
  for (PingNav& n : overhead) n.position_m.y() = 27.0;  // 62 m deep, 18 m above the seabed
  std::vector<Trajectory> survey = t.dr;
  survey.push_back(overhead);
  const NadirDepthMap nadirs(survey, 5.0);
  RelativePoseOptions interpolated, any_swath;
  any_swath.depth_prior_any_swath = true;
  const RelativePoseResult a = EstimateRelativePose(matches, 120, 120, Georeferences(t), t.sonar, interpolated);
  const RelativePoseResult b = EstimateRelativePose(matches, 120, 120, Georeferences(t), t.sonar, any_swath, &nadirs);
  ASSERT_EQ(a.landmarks.size(), 1u);
  ASSERT_EQ(b.landmarks.size(), 1u);
  const double error_interpolated = std::abs(a.landmarks[0].position_m.z() - 80.0);
  const double error_any_swath = std::abs(b.landmarks[0].position_m.z() - 80.0);
  EXPECT_GT(error_interpolated, 1.0);
  EXPECT_LT(error_any_swath, 0.3) << "interpolated " << error_interpolated << " m";
}

struct SmallSlam {
  Survey survey;
  std::vector<Trajectory> dr;
  std::vector<LoopClosure> closures;
};

SmallSlam SmallClosures(uint64_t seed) {
  sim::SimulatorOptions o = sim::PresetOptions("small");
  o.seed = seed;
  SmallSlam s;
  s.survey = sim::Simulate(o).survey;
  s.dr = LoggedNavigation(s.survey);
  const match::SurveyMatches m = match::MatchSurvey(s.survey, s.dr, {});
  s.closures = EstimateLoopClosures(m.pixel_matches, s.dr, s.survey.sonar, {});
  return s;
}

// Measured: ATE 0.85 -> 0.50 m, 0.75 -> 0.27 m, 0.78 -> 0.74 m on seeds 1-3 (acceptance by
// consistency; with the reference's 2x rule 0.64, 0.20, 0.62 m).
TEST(PoseGraphTest, SmallSurveyBeatsDeadReckoning) {
  for (uint64_t seed : {1, 2, 3}) {
    const SmallSlam s = SmallClosures(seed);
    ASSERT_FALSE(s.closures.empty()) << "seed " << seed;
    PoseGraphReport report;
    const std::vector<Trajectory> slam = OptimizePoseGraph(s.dr, s.closures, {}, &report);
    const double dr = AbsoluteTrajectoryError(s.dr, s.survey.truth->trajectory).rmse_m;
    const double corrected = AbsoluteTrajectoryError(slam, s.survey.truth->trajectory).rmse_m;
    EXPECT_LT(corrected, 0.97 * dr) << "seed " << seed << ": DR " << dr << " m, SLAM " << corrected << " m";
    EXPECT_GT(report.solves, 0);
  }
}

// A wrong loop closure (20 m off, 1 cm / 0.01 rad sigmas) between the two ends of the survey:
// with the robust loss the result stays close to the one without it and better than DR.
TEST(PoseGraphTest, WrongTightLoopClosureDoesNotMakeItWorseThanDeadReckoning) {
  const SmallSlam s = SmallClosures(1);
  const double dr = AbsoluteTrajectoryError(s.dr, s.survey.truth->trajectory).rmse_m;
  const double clean = AbsoluteTrajectoryError(OptimizePoseGraph(s.dr, s.closures, {}), s.survey.truth->trajectory).rmse_m;
  std::vector<LoopClosure> injected = s.closures;
  LoopClosure wrong;
  wrong.swath_a = 0;
  wrong.ping_a = 10;
  wrong.swath_b = 2;
  wrong.ping_b = static_cast<int>(s.dr[2].size()) - 10;
  const Eigen::Isometry3d a = Pose(s.dr[0][10].position_m, s.dr[0][10].rpy_rad);
  const Eigen::Isometry3d b = Pose(s.dr[2][wrong.ping_b].position_m, s.dr[2][wrong.ping_b].rpy_rad);
  wrong.a_from_b = a.inverse() * b;
  wrong.a_from_b.translation() += Eigen::Vector3d(20.0, 0.0, 0.0);
  wrong.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 1e-4;
  injected.push_back(wrong);
  const double with_wrong = AbsoluteTrajectoryError(OptimizePoseGraph(s.dr, injected, {}), s.survey.truth->trajectory).rmse_m;
  EXPECT_LT(with_wrong, dr) << "clean " << clean << " m";
  EXPECT_LT(with_wrong, clean + 0.1);
  // Without the robust loss and without the graph's chi-square test the same closure drags the
  // trajectory far off. With both (the default), the test removes the wrong closure; the test
  // alone, without the loss, would also remove the good closures it dragged (measured: the
  // result then falls back to DR).
  PoseGraphOptions plain;
  plain.closure_loss_scale = 0.0;
  plain.closure_gate_chi2 = 0.0;
  const double unprotected = AbsoluteTrajectoryError(OptimizePoseGraph(s.dr, injected, plain), s.survey.truth->trajectory).rmse_m;
  EXPECT_GT(unprotected, 2.0 * dr);
  PoseGraphReport report;
  OptimizePoseGraph(s.dr, injected, {}, &report);
  ASSERT_FALSE(report.rejected_closures.empty());
  EXPECT_EQ(report.rejected_closures.back(), static_cast<int>(injected.size()) - 1);
}

// The graph with one pose per ping.
std::vector<Trajectory> PerPingGraph(const SmallSlam& s, PoseGraphReport* report) {
  PoseGraphOptions every_ping;
  every_ping.key_poses_at_constraints = false;
  return OptimizePoseGraph(s.dr, s.closures, every_ping, report);
}

// The default graph: poses only where closures hold the track (and at the swaths' ends), the DR
// chains between marginalised. It is the per-ping graph's answer to well under a millimetre
// (measured on paper seeds 1-3: 0.16-0.49 mm at most), with a fraction of the poses. A chain
// covariance without the lever arm (each step's variances summed per axis) moves it by 8-15 cm.
TEST(PoseGraphTest, KeyPosesAtTheClosuresGiveThePerPingAnswer) {
  for (uint64_t seed : {1, 2}) {
    const SmallSlam s = SmallClosures(seed);
    PoseGraphReport per_ping_report, key_report;
    const std::vector<Trajectory> per_ping = PerPingGraph(s, &per_ping_report);
    const std::vector<Trajectory> key = OptimizePoseGraph(s.dr, s.closures, {}, &key_report);
    EXPECT_EQ(per_ping_report.poses, per_ping_report.pings);
    EXPECT_EQ(key_report.pings, per_ping_report.pings);
    EXPECT_LE(key_report.poses, 2 * static_cast<int>(s.closures.size()) + 2 * static_cast<int>(s.dr.size()));
    EXPECT_LT(key_report.poses, per_ping_report.pings / 4) << "seed " << seed;
    ASSERT_EQ(key.size(), s.dr.size());
    double max_difference = 0.0, max_yaw_difference = 0.0, moved = 0.0;
    for (size_t w = 0; w < key.size(); ++w) {
      ASSERT_EQ(key[w].size(), s.dr[w].size());
      for (size_t p = 0; p < key[w].size(); ++p) {
        max_difference = std::max(max_difference, (key[w][p].position_m - per_ping[w][p].position_m).norm());
        max_yaw_difference = std::max(max_yaw_difference, std::abs(key[w][p].rpy_rad.z() - per_ping[w][p].rpy_rad.z()));
        moved = std::max(moved, (key[w][p].position_m - s.dr[w][p].position_m).norm());
      }
    }
    std::printf("seed %d: %d key poses of %d pings; largest difference to the per-ping graph %.5f m, %.2e rad\n",
                static_cast<int>(seed), key_report.poses, key_report.pings, max_difference, max_yaw_difference);
    EXPECT_LT(max_difference, 0.002) << "seed " << seed;
    EXPECT_LT(max_yaw_difference, 1e-4) << "seed " << seed;
    EXPECT_GT(moved, 0.1) << "seed " << seed;  // and they are corrections
  }
}

// Key poses every 2 m instead of one pose per ping: a fraction of the poses, every ping still
// corrected (between its key poses, without jumps), and close to the per-ping answer.
TEST(PoseGraphTest, KeyPosesGiveAboutThePerPingAnswerWithFewerPoses) {
  for (uint64_t seed : {1, 2}) {
    const SmallSlam s = SmallClosures(seed);
    PoseGraphReport per_ping_report, key_report;
    const std::vector<Trajectory> per_ping = PerPingGraph(s, &per_ping_report);
    PoseGraphOptions keyed;
    keyed.key_poses_at_constraints = false;
    keyed.key_pose_spacing_m = 2.0;
    const std::vector<Trajectory> key = OptimizePoseGraph(s.dr, s.closures, keyed, &key_report);
    EXPECT_EQ(per_ping_report.poses, per_ping_report.pings);
    EXPECT_EQ(key_report.pings, per_ping_report.pings);
    EXPECT_LT(key_report.poses, per_ping_report.pings / 2) << "seed " << seed;
    const double ate_ping = AbsoluteTrajectoryError(per_ping, s.survey.truth->trajectory).rmse_m;
    const double ate_key = AbsoluteTrajectoryError(key, s.survey.truth->trajectory).rmse_m;
    EXPECT_NEAR(ate_key, ate_ping, 0.1 * ate_ping) << "seed " << seed;
    ASSERT_EQ(key.size(), s.dr.size());
    double max_jump = 0.0, moved = 0.0;
    for (size_t w = 0; w < key.size(); ++w) {
      ASSERT_EQ(key[w].size(), s.dr[w].size());
      for (size_t p = 1; p < key[w].size(); ++p) {
        const double step = (key[w][p].position_m - key[w][p - 1].position_m).norm();
        const double dr_step = (s.dr[w][p].position_m - s.dr[w][p - 1].position_m).norm();
        max_jump = std::max(max_jump, std::abs(step - dr_step));
        moved = std::max(moved, (key[w][p].position_m - s.dr[w][p].position_m).norm());
      }
    }
    EXPECT_LT(max_jump, 0.02) << "seed " << seed;  // corrections change smoothly from ping to ping
    EXPECT_GT(moved, 0.1) << "seed " << seed;      // and they are corrections
  }
}

TEST(PoseGraphTest, NoClosuresLeavesDeadReckoningUnchanged) {
  const SmallSlam s = SmallClosures(1);
  const std::vector<Trajectory> out = OptimizePoseGraph(s.dr, {}, {});
  ASSERT_EQ(out.size(), s.dr.size());
  for (size_t k = 0; k < out.size(); ++k)
    for (size_t p = 0; p < out[k].size(); ++p) {
      EXPECT_EQ(out[k][p].position_m, s.dr[k][p].position_m);
      EXPECT_EQ(out[k][p].rpy_rad, s.dr[k][p].rpy_rad);
    }
}

TEST(TrajectoryErrorTest, ConstantOffsetGivesItsLength) {
  const TwoLines t = MakeTwoLines();
  std::vector<Trajectory> shifted = t.truth;
  for (Trajectory& nav : shifted)
    for (PingNav& p : nav) p.position_m += Eigen::Vector3d(0.6, 0.8, 0.0);
  const TrajectoryError e = AbsoluteTrajectoryError(shifted, t.truth);
  EXPECT_NEAR(e.rmse_m, 1.0, 1e-12);
  EXPECT_NEAR(e.max_m, 1.0, 1e-12);
  EXPECT_EQ(AbsoluteTrajectoryError(t.truth, t.truth).rmse_m, 0.0);
}

}  // namespace
}  // namespace sss::slam
