// Evaluation metrics on hand-built trajectories and seabeds with known answers: ATE and RPE of
// offset, scaled and rotated copies of a trajectory, ray casting against the analytic seabed
// point on flat, sloped and stepped grids, and landmark consistency of two lines seeing the same
// seabed points, along the truth and along shifted trajectories.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "sss/core/pose.h"
#include "sss/core/sonar_geometry.h"
#include "sss/eval/closure_error.h"
#include "sss/eval/error_stats.h"
#include "sss/eval/landmark_consistency.h"
#include "sss/eval/landmark_depth.h"
#include "sss/eval/run_checks.h"
#include "sss/eval/trajectory_metrics.h"

namespace sss::eval {
namespace {

// A straight line of `pings` pings 1 m apart, starting at (north0, east), heading `yaw_rad`.
Trajectory Line(int pings, double north0, double east, double yaw_rad, double depth_m = 0.0, double altitude_m = 20.0) {
  Trajectory t;
  const Eigen::Vector2d dir(std::cos(yaw_rad), std::sin(yaw_rad));
  for (int p = 0; p < pings; ++p) {
    PingNav n;
    n.time_s = p;
    n.position_m = {north0 + p * dir.x(), east + p * dir.y(), depth_m};
    n.rpy_rad = {0.0, 0.0, yaw_rad};
    n.altitude_m = altitude_m;
    n.speed_mps = 1.0;
    t.push_back(n);
  }
  return t;
}

std::vector<Trajectory> Shifted(std::vector<Trajectory> t, const Eigen::Vector3d& by) {
  for (Trajectory& s : t)
    for (PingNav& n : s) n.position_m += by;
  return t;
}

TEST(ErrorStatsTest, SummarizesKnownValues) {
  const ErrorStats s = SummarizeErrors({6.0, 1.0, 2.0});
  EXPECT_EQ(s.count, 3);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_DOUBLE_EQ(s.median, 2.0);
  EXPECT_DOUBLE_EQ(s.max, 6.0);
  EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(41.0 / 3.0));
  EXPECT_DOUBLE_EQ(SummarizeErrors({1.0, 4.0}).median, 2.5);
  EXPECT_EQ(SummarizeErrors({}).count, 0);
}

TEST(AbsoluteTrajectoryErrorTest, IdenticalTrajectoriesGiveZero) {
  const std::vector<Trajectory> truth = {Line(50, 0, 0, 0), Line(50, 60, 30, std::numbers::pi)};
  const AbsoluteTrajectoryError ate = ComputeAbsoluteTrajectoryError(truth, truth);
  EXPECT_EQ(ate.error_m.count, 100);
  EXPECT_EQ(ate.error_m.rmse, 0.0);
  EXPECT_EQ(ate.error_m.max, 0.0);
  ASSERT_EQ(ate.per_ping.size(), 100u);
  // Travelled: 49 m along line 0, the 60.2 m gap to line 1's start (60 north - 49, 30 east),
  // then 49 m.
  EXPECT_NEAR(ate.per_ping.back().travelled_m, 49.0 + std::hypot(11.0, 30.0) + 49.0, 1e-9);
}

TEST(AbsoluteTrajectoryErrorTest, ConstantOffsetOfOneMetreGivesOneMetre) {
  const std::vector<Trajectory> truth = {Line(50, 0, 0, 0), Line(30, 10, 40, 1.0)};
  const AbsoluteTrajectoryError horizontal = ComputeAbsoluteTrajectoryError(Shifted(truth, {0.6, 0.8, 0.0}), truth);
  EXPECT_NEAR(horizontal.error_m.rmse, 1.0, 1e-12);
  EXPECT_NEAR(horizontal.error_m.mean, 1.0, 1e-12);
  EXPECT_NEAR(horizontal.error_m.median, 1.0, 1e-12);
  EXPECT_NEAR(horizontal.error_m.max, 1.0, 1e-12);
  EXPECT_NEAR(horizontal.horizontal_rmse_m, 1.0, 1e-12);
  EXPECT_NEAR(horizontal.vertical_rmse_m, 0.0, 1e-12);
  EXPECT_NEAR(horizontal.end_m, 1.0, 1e-12);
  const AbsoluteTrajectoryError vertical = ComputeAbsoluteTrajectoryError(Shifted(truth, {0.0, 0.0, -1.0}), truth);
  EXPECT_NEAR(vertical.error_m.rmse, 1.0, 1e-12);
  EXPECT_NEAR(vertical.horizontal_rmse_m, 0.0, 1e-12);
  EXPECT_NEAR(vertical.vertical_rmse_m, 1.0, 1e-12);
}

TEST(AbsoluteTrajectoryErrorTest, GrowingErrorGivesItsStatistics) {
  // Error p metres east at ping p of 5: errors 0..4, RMSE sqrt(30 / 5), mean 2, median 2, max 4.
  const std::vector<Trajectory> truth = {Line(5, 0, 0, 0)};
  std::vector<Trajectory> estimate = truth;
  for (int p = 0; p < 5; ++p) estimate[0][p].position_m.y() += p;
  const AbsoluteTrajectoryError ate = ComputeAbsoluteTrajectoryError(estimate, truth);
  EXPECT_NEAR(ate.error_m.rmse, std::sqrt(6.0), 1e-12);
  EXPECT_NEAR(ate.error_m.mean, 2.0, 1e-12);
  EXPECT_NEAR(ate.error_m.median, 2.0, 1e-12);
  EXPECT_NEAR(ate.error_m.max, 4.0, 1e-12);
  EXPECT_NEAR(ate.per_ping[3].error_m, 3.0, 1e-12);
  EXPECT_NEAR(ate.per_ping[3].travelled_m, 3.0, 1e-12);
}

TEST(AbsoluteTrajectoryErrorTest, DifferentShapesAreRefused) {
  EXPECT_THROW(ComputeAbsoluteTrajectoryError({Line(5, 0, 0, 0)}, {Line(6, 0, 0, 0)}), std::invalid_argument);
  EXPECT_THROW(ComputeAbsoluteTrajectoryError({Line(5, 0, 0, 0)}, {}), std::invalid_argument);
}

TEST(RelativePoseErrorTest, RigidMotionOfTheWholeTrajectoryGivesZero) {
  const std::vector<Trajectory> truth = {Line(301, 0, 0, 0.3)};
  const RelativePoseError offset = ComputeRelativePoseError(Shifted(truth, {5.0, -3.0, 1.0}), truth);
  // Starts every 10 m while a full 100 m segment fits: 0, 10, ..., 200.
  EXPECT_EQ(offset.translation_m.count, 21);
  EXPECT_NEAR(offset.translation_m.max, 0.0, 1e-9);
  // The whole survey rotated by 30 degrees about the origin (positions and headings).
  const double yaw = 30.0 * std::numbers::pi / 180.0;
  std::vector<Trajectory> rotated = truth;
  for (PingNav& n : rotated[0]) {
    n.position_m = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * n.position_m;
    n.rpy_rad.z() += yaw;
  }
  const RelativePoseError r = ComputeRelativePoseError(rotated, truth);
  EXPECT_NEAR(r.translation_m.max, 0.0, 1e-9);
  EXPECT_NEAR(r.rotation_rad.max, 0.0, 1e-9);
}

TEST(RelativePoseErrorTest, OnePercentScaleErrorGivesOneMetrePer100Metres) {
  const std::vector<Trajectory> truth = {Line(301, 0, 0, 0)};
  std::vector<Trajectory> scaled = truth;
  for (PingNav& n : scaled[0]) n.position_m *= 1.01;
  const RelativePoseError rpe = ComputeRelativePoseError(scaled, truth);
  EXPECT_NEAR(rpe.translation_m.mean, 1.0, 1e-9);
  EXPECT_NEAR(rpe.translation_m.max, 1.0, 1e-9);
  EXPECT_NEAR(rpe.mean_percent, 1.0, 1e-9);
  EXPECT_NEAR(rpe.rotation_rad.max, 0.0, 1e-12);
  // A constant 1 degree heading error with the line turned alike: body-frame relative poses
  // are unchanged, so no RPE (the ATE sees it).
  std::vector<Trajectory> turned = {Line(301, 0, 0, std::numbers::pi / 180.0)};
  EXPECT_NEAR(ComputeRelativePoseError(turned, truth).translation_m.max, 0.0, 1e-9);
  EXPECT_GT(ComputeAbsoluteTrajectoryError(turned, truth).error_m.max, 5.0);
  RelativePoseErrorOptions options;
  options.segment_length_m = 50.0;
  EXPECT_NEAR(ComputeRelativePoseError(scaled, truth, options).translation_m.mean, 0.5, 1e-9);
  options.segment_length_m = 0.0;
  EXPECT_THROW(ComputeRelativePoseError(scaled, truth, options), std::invalid_argument);
}

TEST(RelativePoseErrorTest, DriftingHeadingGivesTheChordError) {
  // The estimate's position drifts sideways by 1 cm per metre while its heading stays right:
  // over 100 m the relative translation is off by 1 m across track.
  const std::vector<Trajectory> truth = {Line(201, 0, 0, 0)};
  std::vector<Trajectory> estimate = truth;
  for (int p = 0; p < 201; ++p) estimate[0][p].position_m.y() += 0.01 * p;
  const RelativePoseError rpe = ComputeRelativePoseError(estimate, truth);
  EXPECT_EQ(rpe.translation_m.count, 11);
  EXPECT_NEAR(rpe.translation_m.mean, 1.0, 1e-9);
}

// Ray casting into bathymetry grids against the analytic seabed point. The sensor is at the
// origin heading north, level: starboard looks east (+y), port west; the across-track plane is
// north = 0.
BathymetryGrid Grid(double cell_m, const std::function<double(double east)>& depth_of_east) {
  BathymetryGrid g;
  g.origin_north_m = -20.0;
  g.origin_east_m = -60.0;
  g.cell_size_m = cell_m;
  const int n = static_cast<int>(std::lround(120.0 / cell_m)) + 1;
  g.depth_m = cv::Mat_<float>(static_cast<int>(std::lround(40.0 / cell_m)) + 1, n);
  for (int r = 0; r < g.depth_m.rows; ++r)
    for (int c = 0; c < n; ++c) g.depth_m(r, c) = static_cast<float>(depth_of_east(g.origin_east_m + c * cell_m));
  return g;
}

TEST(RayCastTest, FlatSeabedGivesThePythagoreanGroundRange) {
  const BathymetryGrid flat = Grid(0.5, [](double) { return 20.0; });
  const Eigen::Isometry3d sensor = Eigen::Isometry3d::Identity();
  for (const double range : {20.5, 25.0, 40.0, 58.0}) {
    const auto starboard = CastSlantRangeOntoSeabed(sensor, Side::kStarboard, range, flat);
    const auto port = CastSlantRangeOntoSeabed(sensor, Side::kPort, range, flat);
    ASSERT_TRUE(starboard && port) << range;
    const double ground = std::sqrt(range * range - 400.0);
    EXPECT_NEAR(starboard->y(), ground, 1e-3) << range;
    EXPECT_NEAR(port->y(), -ground, 1e-3) << range;
    EXPECT_NEAR(starboard->z(), 20.0, 1e-4);
    EXPECT_NEAR(starboard->x(), 0.0, 1e-12);
  }
  EXPECT_FALSE(CastSlantRangeOntoSeabed(sensor, Side::kStarboard, 19.0, flat));  // water column
}

TEST(RayCastTest, SlopedSeabedGivesTheCircleLineIntersection) {
  // depth = 20 + 0.2 east; on the range circle y^2 + z^2 = r^2:
  // (1 + s^2) y^2 + 2 d0 s y + d0^2 - r^2 = 0, the positive root to starboard, negative to port.
  const double d0 = 20.0, s = 0.2, r = 40.0;
  const BathymetryGrid sloped = Grid(0.5, [&](double east) { return d0 + s * east; });
  const double a = 1 + s * s, b = 2 * d0 * s, c = d0 * d0 - r * r;
  const double y_starboard = (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);  // 30.34
  const double y_port = (-b - std::sqrt(b * b - 4 * a * c)) / (2 * a);       // -38.03
  const auto starboard = CastSlantRangeOntoSeabed(Eigen::Isometry3d::Identity(), Side::kStarboard, r, sloped);
  const auto port = CastSlantRangeOntoSeabed(Eigen::Isometry3d::Identity(), Side::kPort, r, sloped);
  ASSERT_TRUE(starboard && port);
  EXPECT_NEAR(starboard->y(), y_starboard, 1e-3);
  EXPECT_NEAR(starboard->z(), d0 + s * y_starboard, 1e-3);
  EXPECT_NEAR(port->y(), y_port, 1e-3);
  EXPECT_NEAR(port->z(), d0 + s * y_port, 1e-3);
  EXPECT_NEAR(y_starboard, 30.34, 0.01);
  EXPECT_NEAR(y_port, -38.03, 0.01);
}

TEST(RayCastTest, StepInTheSeabedIsHitOnTheSideTheCircleReachesFirst) {
  // A 5 m step up at 30 m east: 20 m deep before it, 15 m after (within one 0.1 m cell).
  const BathymetryGrid step = Grid(0.1, [](double east) { return east < 29.99 ? 20.0 : 15.0; });
  const Eigen::Isometry3d sensor = Eigen::Isometry3d::Identity();
  // r = 40: the circle meets the upper level at y = sqrt(40^2 - 15^2) = 37.08 > 30.
  const auto far = CastSlantRangeOntoSeabed(sensor, Side::kStarboard, 40.0, step);
  ASSERT_TRUE(far);
  EXPECT_NEAR(far->y(), std::sqrt(1600.0 - 225.0), 1e-3);
  EXPECT_NEAR(far->z(), 15.0, 1e-3);
  // r = 33: at y = 30 the circle is at z = 13.7, above the step's top; it reaches the seabed
  // before the step, on the lower level, at y = sqrt(33^2 - 20^2) = 26.25.
  const auto near = CastSlantRangeOntoSeabed(sensor, Side::kStarboard, 33.0, step);
  ASSERT_TRUE(near);
  EXPECT_NEAR(near->y(), std::sqrt(1089.0 - 400.0), 1e-3);
  EXPECT_NEAR(near->z(), 20.0, 1e-3);
  // Port sees no step: the lower level at y = -26.25.
  const auto port = CastSlantRangeOntoSeabed(sensor, Side::kPort, 33.0, step);
  ASSERT_TRUE(port);
  EXPECT_NEAR(port->y(), -std::sqrt(1089.0 - 400.0), 1e-3);
}

// Two lines 40 m apart in opposite directions over a flat seabed 20 m deep; both see a row of
// seabed points half way between them, at 28.28 m slant range on their starboard sides.
class LandmarkConsistencyTest : public testing::Test {
 protected:
  void SetUp() override {
    sonar_.max_range_m = 60.0;
    sonar_.bins_per_side = 600;
    bathymetry_ = Grid(0.5, [](double) { return 20.0; });
    bathymetry_.origin_north_m = -20.0;
    bathymetry_.depth_m = cv::Mat_<float>(321, bathymetry_.depth_m.cols, 20.0f);  // north -20..140
    truth_ = {Line(101, 0, 0, 0), Line(101, 100, 40, std::numbers::pi)};
    const double column = sonar_.ColumnOfSlantRange(std::sqrt(800.0), Side::kStarboard);
    for (int north = 20; north <= 80; north += 10) {
      // Swath 0 passes north n at ping n; swath 1 at ping 100 - n.
      correspondences_.push_back({0, double(north), column, 1, double(100 - north), column, 0.0});
    }
  }
  SonarDescription sonar_;
  BathymetryGrid bathymetry_;
  std::vector<Trajectory> truth_;
  std::vector<PixelMatch> correspondences_;
};

TEST_F(LandmarkConsistencyTest, TrueTrajectoryGivesZero) {
  const LandmarkConsistency c = MeasureLandmarkConsistency(correspondences_, truth_, sonar_, &bathymetry_);
  EXPECT_EQ(c.overall.correspondences, 7);
  EXPECT_EQ(c.overall.distance_m.count, 7);
  EXPECT_LT(c.overall.distance_m.max, 1e-3);
  ASSERT_EQ(c.pairs.size(), 1u);
  EXPECT_EQ(c.pairs[0].swath_a, 0);
  EXPECT_EQ(c.pairs[0].swath_b, 1);
}

TEST_F(LandmarkConsistencyTest, ShiftedLineGivesTheShift) {
  // Line 1 placed 1 m north and 2 m east of the truth: its seabed points move by the same
  // (the seabed is flat), so every correspondence is sqrt(5) m inconsistent.
  std::vector<Trajectory> shifted = truth_;
  for (PingNav& n : shifted[1]) n.position_m += Eigen::Vector3d(1.0, 2.0, 0.0);
  const LandmarkConsistency c = MeasureLandmarkConsistency(correspondences_, shifted, sonar_, &bathymetry_);
  EXPECT_NEAR(c.overall.distance_m.mean, std::sqrt(5.0), 2e-3);
  EXPECT_NEAR(c.overall.distance_m.max, std::sqrt(5.0), 2e-3);
  // Both lines shifted alike: consistent again.
  const LandmarkConsistency both =
      MeasureLandmarkConsistency(correspondences_, Shifted(truth_, {3.0, -1.0, 0.0}), sonar_, &bathymetry_);
  EXPECT_LT(both.overall.distance_m.max, 1e-3);
  // The flat-seabed model (depth + altitude = 20 m) gives the same answer here.
  LandmarkConsistencyOptions flat;
  flat.seabed = image::SeabedModel::kFlat;
  EXPECT_NEAR(MeasureLandmarkConsistency(correspondences_, shifted, sonar_, nullptr, flat).overall.distance_m.mean,
              std::sqrt(5.0), 2e-3);
}

TEST_F(LandmarkConsistencyTest, ReportsPerPairAndSkipsPixelsInTheWaterColumn) {
  std::vector<Trajectory> three = truth_;
  three.push_back(truth_[0]);  // a repeat of line 0: same pixels, same points
  three[2] = Shifted({three[2]}, {0.0, 0.5, 0.0})[0];
  std::vector<PixelMatch> c = correspondences_;
  const double column = sonar_.ColumnOfSlantRange(std::sqrt(800.0), Side::kStarboard);
  c.push_back({0, 50.0, column, 2, 50.0, column, 0.0});                                                 // 0.5 m
  c.push_back({0, 50.0, sonar_.ColumnOfSlantRange(10.0, Side::kStarboard), 2, 50.0, column, 0.0});  // water
  const LandmarkConsistency m = MeasureLandmarkConsistency(c, three, sonar_, &bathymetry_);
  ASSERT_EQ(m.pairs.size(), 2u);
  EXPECT_EQ(m.pairs[1].swath_b, 2);
  EXPECT_EQ(m.pairs[1].correspondences, 2);
  EXPECT_EQ(m.pairs[1].distance_m.count, 1);
  EXPECT_NEAR(m.pairs[1].distance_m.mean, 0.5, 1e-3);
  EXPECT_LT(m.distance_m.back(), 0.0);
  EXPECT_EQ(m.overall.distance_m.count, 8);
  c.push_back({0, 1.0, column, 3, 1.0, column, 0.0});
  EXPECT_THROW(MeasureLandmarkConsistency(c, three, sonar_, &bathymetry_), std::invalid_argument);
}

}  // namespace
}  // namespace sss::eval

namespace sss::eval {
namespace {

TEST(LandmarkDepthErrorTest, MeasuresDepthAgainstTheSeabed) {
  BathymetryGrid seabed;
  seabed.origin_north_m = 0.0;
  seabed.origin_east_m = 0.0;
  seabed.cell_size_m = 1.0;
  seabed.depth_m = cv::Mat_<float>(11, 11);
  for (int r = 0; r < 11; ++r)
    for (int c = 0; c < 11; ++c) seabed.depth_m(r, c) = static_cast<float>(20.0 + 0.1 * c);  // 20 m + 0.1 east
  std::vector<slam::LandmarkEstimate> landmarks(2);
  landmarks[0].position_m = {5.0, 5.0, 21.0};  // seabed 20.5: 0.5 m below it
  landmarks[1].position_m = {2.0, 8.0, 19.3};  // seabed 20.8: 1.5 m above it
  landmarks[0].initial_m = {5.0, 5.0, 20.5};
  landmarks[1].initial_m = {2.0, 8.0, 22.8};
  const LandmarkDepthError e = MeasureLandmarkDepthError(landmarks, seabed);
  EXPECT_NEAR(e.absolute_m.mean, 1.0, 1e-5);
  EXPECT_NEAR(e.absolute_m.max, 1.5, 1e-5);
  EXPECT_NEAR(e.mean_signed_m, -0.5, 1e-5);
  EXPECT_NEAR(e.initial_absolute_m.mean, 1.0, 1e-5);
  EXPECT_EQ(MeasureLandmarkDepthError({}, seabed).absolute_m.count, 0);
}

// Rotating and scaling the whole estimate about its first ping (what a DR heading bias and a
// speed-scale error do) leaves no observable error; a shift of one line stays.
TEST(ObservableTrajectoryErrorTest, RotationAndScaleAboutTheFirstPingAreRemovedAShiftedLineIsNot) {
  const std::vector<Trajectory> truth = {Line(200, 0.0, 0.0, 0.0), Line(200, 199.0, 40.0, std::numbers::pi)};
  const double theta = 0.01, scale = 1.005;
  std::vector<Trajectory> rotated = truth;
  for (Trajectory& s : rotated)
    for (PingNav& n : s) {
      const Eigen::Vector2d p = n.position_m.head<2>();
      n.position_m.head<2>() = scale * (Eigen::Rotation2Dd(theta) * p);
    }
  ASSERT_GT(ComputeAbsoluteTrajectoryError(rotated, truth).error_m.rmse, 1.0);
  const ObservableTrajectoryError o = ComputeObservableTrajectoryError(rotated, truth);
  EXPECT_LT(o.ate.error_m.rmse, 1e-9);
  EXPECT_NEAR(o.rotation_rad, -theta, 1e-12);  // the removed rotation undoes the applied one
  EXPECT_NEAR(o.scale, 1.0 / scale, 1e-12);

  std::vector<Trajectory> shifted = truth;
  for (PingNav& n : shifted[1]) n.position_m.y() += 1.0;  // line 1 one metre east
  const ObservableTrajectoryError s = ComputeObservableTrajectoryError(shifted, truth);
  // Half the pings are 1 m off; a rotation/scale can only trade part of that.
  EXPECT_GT(s.ate.error_m.rmse, 0.3);
  EXPECT_LT(s.ate.error_m.rmse, ComputeAbsoluteTrajectoryError(shifted, truth).error_m.rmse + 1e-12);
}

// A closure equal to the true relative pose plus a known error, in a's frame.
TEST(ClosureErrorTest, MeasuresTheErrorInTheFirstPingsFrameAndSummarizesPerPair) {
  const std::vector<Trajectory> truth = {Line(100, 0.0, 0.0, std::numbers::pi / 2), Line(100, 99.0, 30.0, -std::numbers::pi / 2)};
  std::vector<ClosureError> errors;
  for (int k = 0; k < 5; ++k) {
    slam::LoopClosure c;
    c.swath_a = 0, c.ping_a = 10 + 10 * k, c.swath_b = 1, c.ping_b = 80 - 10 * k;
    const Eigen::Isometry3d a_from_b = truth[0][c.ping_a].WorldFromBody().inverse() * truth[1][c.ping_b].WorldFromBody();
    c.a_from_b = a_from_b;
    c.a_from_b.translation() += Eigen::Vector3d(0.1 * k, 0.5, 0.0);  // along 0.1 k, across 0.5
    c.a_from_b.linear() = c.a_from_b.linear() * RotationFromRollPitchYaw({0.0, 0.0, 0.002});
    c.covariance.diagonal() << 0.01, 0.25, 0.01, 1e-6, 1e-6, 1e-6;
    c.outcome = k == 4 ? slam::ProblemOutcome::kInconsistentWithPair : slam::ProblemOutcome::kAccepted;
    errors.push_back(MeasureClosureError(c, truth));
    EXPECT_NEAR(errors.back().along_m, 0.1 * k, 1e-9);
    EXPECT_NEAR(errors.back().across_m, 0.5, 1e-9);
    EXPECT_NEAR(errors.back().yaw_rad, 0.002, 1e-9);
    EXPECT_NEAR(errors.back().sigma_across_m, 0.5, 1e-12);
  }
  const ClosureQuality q = SummarizeClosureErrors(errors);
  ASSERT_EQ(q.pairs.size(), 1u);
  const PairClosureQuality& p = q.pairs[0];
  EXPECT_EQ(p.problems, 5);
  EXPECT_EQ(p.accepted, 4);
  EXPECT_EQ(p.rejected.at("inconsistent_with_pair"), 1);
  EXPECT_NEAR(p.along_m.median, 0.15, 1e-9);  // of 0, 0.1, 0.2, 0.3
  EXPECT_NEAR(p.along_m.rms, std::sqrt((0.01 + 0.04 + 0.09) / 4.0), 1e-9);
  EXPECT_NEAR(p.across_m.median, 0.5, 1e-9);
  EXPECT_NEAR(p.across_m.median_abs_normalized, 1.0, 1e-9);
  slam::LoopClosure outside;
  outside.ping_b = 500;
  EXPECT_THROW(MeasureClosureError(outside, truth), std::invalid_argument);
}

// Checks without truth: the correction per ping, closure residuals before and after, and the
// warnings naming an injected wrong closure, a pair with matches but no closure, an implausible
// correction and a swath matched to nothing.
TEST(RunChecksTest, CorrectionResidualsAndWarningsNameWhatIsWrong) {
  const std::vector<Trajectory> slam = {Line(100, 0.0, 0.0, std::numbers::pi / 2), Line(100, 99.0, 30.0, -std::numbers::pi / 2),
                                        Line(100, 0.0, 60.0, std::numbers::pi / 2)};
  const std::vector<Trajectory> dr = Shifted(slam, {0.0, 0.5, 0.0});  // SLAM moved everything by 0.5 m
  const Correction c = MeasureCorrection(dr, slam);
  ASSERT_EQ(c.horizontal_m.size(), 300u);
  EXPECT_NEAR(c.horizontal_m[150], 0.5, 1e-12);
  EXPECT_NEAR(c.travelled_m[99], 99.0, 1e-9);
  ASSERT_EQ(c.swath_start_m.size(), 3u);
  EXPECT_NEAR(c.swath_start_m[1], 99.0 + std::hypot(99.0, 69.0), 1e-9);  // the gap between the lines counts

  std::vector<slam::LoopClosure> problems;
  for (int k = 0; k < 4; ++k) {
    slam::LoopClosure cl;
    cl.swath_a = 0, cl.ping_a = 10 + 20 * k, cl.swath_b = 1, cl.ping_b = 89 - 20 * k;
    cl.a_from_b = slam[0][cl.ping_a].WorldFromBody().inverse() * slam[1][cl.ping_b].WorldFromBody();
    cl.covariance = Eigen::Matrix<double, 6, 6>::Identity() * 0.0025;  // 5 cm, 0.05 rad
    if (k == 2) cl.a_from_b.translation().y() += 3.0;                   // the wrong one
    problems.push_back(cl);
  }
  const std::vector<ClosureResidual> r = MeasureClosureResiduals(problems, dr, slam);
  ASSERT_EQ(r.size(), 4u);
  EXPECT_NEAR(r[0].after, 0.0, 1e-9);
  EXPECT_NEAR(r[2].after, 3.0 / std::sqrt(0.0025 + 0.15 * 0.15), 1e-6);  // floored sigma
  EXPECT_NEAR(r[0].before, 0.0, 1e-9);  // a common shift does not change relative poses

  std::vector<PixelMatch> matches;
  for (int k = 0; k < 30; ++k) matches.push_back({0, 10.0, 5.0, 1, 20.0, 6.0, 0.1});
  for (int k = 0; k < 25; ++k) matches.push_back({1, 10.0, 5.0, 2, 20.0, 6.0, 0.1});  // pair 1-2: no closure
  RunCheckOptions options;
  options.dr_min_sigma_m = 0.1;  // so that the 0.5 m correction is beyond 3 sigma at the start
  const std::vector<RunWarning> w = FindRunWarnings(problems, r, matches, dr, slam, options);
  auto has = [&](const std::string& kind, const std::string& text) {
    return std::any_of(w.begin(), w.end(), [&](const RunWarning& x) {
      return x.kind == kind && x.text.find(text) != std::string::npos;
    });
  };
  EXPECT_TRUE(has("closure_not_satisfied", "pair 0-1: the closure between pings 50 and 49"));
  EXPECT_EQ(std::count_if(w.begin(), w.end(), [](const RunWarning& x) { return x.kind == "closure_not_satisfied"; }), 1);
  EXPECT_TRUE(has("no_closure_for_pair", "pair 1-2: 25 matches but no accepted loop closure"));
  EXPECT_TRUE(has("correction_too_large", "0.50 m"));
  EXPECT_FALSE(has("swath_unmatched", ""));
  // Without the matches of swath 2 it is matched to nothing; with the default DR model 0.5 m is fine.
  matches.resize(30);
  const std::vector<RunWarning> w2 = FindRunWarnings(problems, r, matches, dr, slam, {});
  EXPECT_TRUE(std::any_of(w2.begin(), w2.end(), [](const RunWarning& x) {
    return x.kind == "swath_unmatched" && x.text.find("swath 2 ") != std::string::npos;
  }));
  EXPECT_FALSE(std::any_of(w2.begin(), w2.end(), [](const RunWarning& x) { return x.kind == "correction_too_large"; }));
}

}  // namespace
}  // namespace sss::eval
