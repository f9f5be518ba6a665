#include "sss/slam/correction_through_gaps.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "sss/core/pose.h"
#include "sss/geo/local_frame.h"
#include "sss/sim/simulator.h"
#include "sss/xtf/xtf_reader.h"
#include "sss/xtf/xtf_survey.h"
#include "sss/xtf/xtf_writer.h"

namespace sss::slam {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegToRad = kPi / 180.0;

// The recorded navigation of a 2-line survey with a U-turn: a 20-ping run-in, line 1 north along
// east = 0 (400 pings), a right-hand semicircle of radius 25 m (157 pings), line 2 south along
// east = 50 (400 pings), a 20-ping run-out; 0.5 m and 0.25 s per ping.
struct UTurnSurvey {
  Trajectory recorded;
  int line1_begin = 20, line1_end = 420;  // [begin, end) into recorded
  int line2_begin = 0, line2_end = 0;
};

UTurnSurvey MakeUTurnSurvey() {
  UTurnSurvey s;
  const double step_m = 0.5;
  auto add = [&](const Eigen::Vector2d& ne, double yaw) {
    PingNav p;
    p.time_s = 1000.0 + 0.25 * static_cast<double>(s.recorded.size());
    p.position_m << ne, 30.0 + 0.01 * static_cast<double>(s.recorded.size() % 7);
    p.rpy_rad = {0.01, -0.02, WrapAngle(yaw)};
    p.altitude_m = 18.0;
    p.speed_mps = 2.0;
    s.recorded.push_back(p);
  };
  for (int i = 0; i < 420; ++i) add({-10.0 + step_m * i, 0.0}, 0.0);  // run-in + line 1
  const double radius_m = 25.0;
  const int turn_pings = static_cast<int>(kPi * radius_m / step_m);
  const Eigen::Vector2d centre(s.recorded.back().position_m.x(), radius_m);
  for (int i = 1; i <= turn_pings; ++i) {
    const double a = kPi * i / (turn_pings + 1);  // 0 .. pi: from heading north to south
    add(centre + radius_m * Eigen::Vector2d(std::sin(a), -std::cos(a)), a);
  }
  s.line2_begin = static_cast<int>(s.recorded.size());
  const double north_m = s.recorded.back().position_m.x();
  for (int i = 0; i < 420; ++i) add({north_m - step_m * i, 2.0 * radius_m}, kPi);
  s.line2_end = s.line2_begin + 400;  // the last 20: run-out
  return s;
}

// `nav` moved rigidly: rotated by `yaw_rad` about `pivot_ne`, then shifted by `shift_ne`.
Trajectory Moved(Trajectory nav, const Eigen::Vector2d& shift_ne, double yaw_rad,
                 const Eigen::Vector2d& pivot_ne) {
  for (PingNav& p : nav) {
    p.position_m.head<2>() =
        pivot_ne + Eigen::Rotation2Dd(yaw_rad) * (p.position_m.head<2>() - pivot_ne) + shift_ne;
    p.rpy_rad.z() = WrapAngle(p.rpy_rad.z() + yaw_rad);
  }
  return nav;
}

Trajectory Slice(const Trajectory& nav, int begin, int end) {
  return Trajectory(nav.begin() + begin, nav.begin() + end);
}

// The graph's trajectories: line 1 and line 2, each moved as a pose graph might (different
// shifts and rotations; line 2 also with a small depth and attitude change).
std::vector<Trajectory> CorrectedLines(const UTurnSurvey& s) {
  Trajectory line1 = Moved(Slice(s.recorded, s.line1_begin, s.line1_end), {2.0, -1.0},
                           1.0 * kDegToRad, {0.0, 0.0});
  Trajectory line2 = Moved(Slice(s.recorded, s.line2_begin, s.line2_end), {-2.5, 3.0},
                           -2.0 * kDegToRad, {100.0, 50.0});
  for (PingNav& p : line2) {
    p.position_m.z() += 0.4;
    p.rpy_rad.x() += 0.003;
  }
  return {line1, line2};
}

// The recorded navigation with the graph's poses where it has them (export-xtf before this
// correction): turn pings keep their recorded pose.
Trajectory GraphPosesOnly(const UTurnSurvey& s, const std::vector<Trajectory>& lines) {
  Trajectory nav = s.recorded;
  for (int i = 0; i < s.line1_end - s.line1_begin; ++i) nav[s.line1_begin + i] = lines[0][i];
  for (int i = 0; i < s.line2_end - s.line2_begin; ++i) nav[s.line2_begin + i] = lines[1][i];
  return nav;
}

TEST(CorrectionThroughGapsTest, UTurnHasNoStepLargerThanRecordedPlusTenCentimetres) {
  const UTurnSurvey s = MakeUTurnSurvey();
  const std::vector<Trajectory> lines = CorrectedLines(s);
  const EveryPingNavigation every = CorrectedNavigationForEveryPing(s.recorded, lines);
  ASSERT_EQ(every.nav.size(), s.recorded.size());
  const double recorded_step = MaxHorizontalStep(s.recorded);
  EXPECT_NEAR(recorded_step, 0.5, 0.01);
  // Before: the turn keeps its recorded pose, so the track jumps by the correction (~3 m).
  EXPECT_GT(MaxHorizontalStep(GraphPosesOnly(s, lines)), 2.5);
  EXPECT_LE(MaxHorizontalStep(every.nav), recorded_step + 0.1);
  EXPECT_EQ(every.in_graph, 800);
  EXPECT_EQ(every.interpolated, s.line2_begin - s.line1_end);
  EXPECT_EQ(every.held, 40);
  EXPECT_EQ(every.corrected_unmatched, 0);
}

TEST(CorrectionThroughGapsTest, PingsInTheGraphKeepTheirCorrectedPoseExactly) {
  const UTurnSurvey s = MakeUTurnSurvey();
  const std::vector<Trajectory> lines = CorrectedLines(s);
  const EveryPingNavigation every = CorrectedNavigationForEveryPing(s.recorded, lines);
  for (int swath = 0; swath < 2; ++swath) {
    const int begin = swath == 0 ? s.line1_begin : s.line2_begin;
    for (int p = 0; p < static_cast<int>(lines[swath].size()); ++p) {
      const std::size_t i = static_cast<std::size_t>(begin + p);
      ASSERT_EQ(every.how[i], PingCorrection::kInGraph) << i;
      EXPECT_EQ(every.graph_ping[i].swath, swath);
      EXPECT_EQ(every.graph_ping[i].ping, p);
      EXPECT_EQ(every.nav[i].position_m, lines[swath][p].position_m) << i;
      EXPECT_EQ(every.nav[i].rpy_rad, lines[swath][p].rpy_rad) << i;
      EXPECT_EQ(every.nav[i].time_s, s.recorded[i].time_s);
    }
  }
  EXPECT_FALSE(every.graph_ping[s.line1_end].Valid());
  EXPECT_EQ(every.how[s.line1_end], PingCorrection::kInterpolated);
}

TEST(CorrectionThroughGapsTest, CorrectionChangesContinuouslyThroughTheTurn) {
  const UTurnSurvey s = MakeUTurnSurvey();
  const EveryPingNavigation every = CorrectedNavigationForEveryPing(s.recorded, CorrectedLines(s));
  double worst_shift_step = 0.0, worst_yaw_step = 0.0, worst_depth_step = 0.0;
  for (std::size_t i = 1; i < s.recorded.size(); ++i) {
    const Eigen::Vector3d shift = every.nav[i].position_m - s.recorded[i].position_m;
    const Eigen::Vector3d before = every.nav[i - 1].position_m - s.recorded[i - 1].position_m;
    worst_shift_step = std::max(worst_shift_step, (shift - before).head<2>().norm());
    worst_depth_step = std::max(worst_depth_step, std::abs(shift.z() - before.z()));
    const double yaw = WrapAngle(every.nav[i].rpy_rad.z() - s.recorded[i].rpy_rad.z());
    const double yaw_before =
        WrapAngle(every.nav[i - 1].rpy_rad.z() - s.recorded[i - 1].rpy_rad.z());
    worst_yaw_step = std::max(worst_yaw_step, std::abs(WrapAngle(yaw - yaw_before)));
  }
  // The turn has 157 pings: 3 deg of yaw, ~6 m of shift and 0.4 m of depth spread over them.
  // (Within a line a 1-2 deg rotation moves the shift by ~0.5 m * 0.035 per ping.)
  EXPECT_LT(worst_shift_step, 0.06);
  EXPECT_LT(worst_yaw_step, 0.03 * kDegToRad);
  EXPECT_LT(worst_depth_step, 0.4 / 150.0);
}

TEST(CorrectionThroughGapsTest, OneRigidMotionOfBothLinesMovesTheTurnRigidly) {
  const UTurnSurvey s = MakeUTurnSurvey();
  const Eigen::Vector2d shift(-4.0, 7.0), pivot(300.0, -80.0);
  const double yaw = 5.0 * kDegToRad;
  const std::vector<Trajectory> lines = {
      Moved(Slice(s.recorded, s.line1_begin, s.line1_end), shift, yaw, pivot),
      Moved(Slice(s.recorded, s.line2_begin, s.line2_end), shift, yaw, pivot)};
  const EveryPingNavigation every = CorrectedNavigationForEveryPing(s.recorded, lines);
  const Trajectory want = Moved(s.recorded, shift, yaw, pivot);
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_LT((every.nav[i].position_m - want[i].position_m).norm(), 1e-9) << i;
    EXPECT_NEAR(WrapAngle(every.nav[i].rpy_rad.z() - want[i].rpy_rad.z()), 0.0, 1e-12) << i;
  }
}

TEST(CorrectionThroughGapsTest, PingsOutsideTheGraphHoldTheNearestCorrection) {
  const UTurnSurvey s = MakeUTurnSurvey();
  const std::vector<Trajectory> lines = CorrectedLines(s);
  const EveryPingNavigation every = CorrectedNavigationForEveryPing(s.recorded, lines);
  // The run-in moves as line 1 does (rotated about its first corrected ping), the run-out as
  // line 2.
  const Trajectory run_in =
      Moved(Slice(s.recorded, 0, s.line1_begin), {2.0, -1.0}, 1.0 * kDegToRad, {0.0, 0.0});
  for (int i = 0; i < s.line1_begin; ++i) {
    EXPECT_EQ(every.how[i], PingCorrection::kHeld);
    EXPECT_LT((every.nav[i].position_m - run_in[i].position_m).norm(), 1e-9) << i;
  }
  const PingNav& last_corrected = lines[1].back();
  const PingNav& last_recorded = s.recorded[s.line2_end - 1];
  for (std::size_t i = s.line2_end; i < s.recorded.size(); ++i) {
    EXPECT_EQ(every.how[i], PingCorrection::kHeld);
    // Straight on: the same along-track distance from the last corrected ping.
    EXPECT_NEAR((every.nav[i].position_m - last_corrected.position_m).head<2>().norm(),
                (s.recorded[i].position_m - last_recorded.position_m).head<2>().norm(), 1e-9);
    EXPECT_NEAR(every.nav[i].position_m.z() - s.recorded[i].position_m.z(), 0.4, 1e-9);
    EXPECT_NEAR(every.nav[i].altitude_m, s.recorded[i].altitude_m, 0.0);
  }
}

TEST(CorrectionThroughGapsTest, PairsPosesByTimeWithinTheTolerance) {
  const UTurnSurvey s = MakeUTurnSurvey();
  std::vector<Trajectory> lines = CorrectedLines(s);
  for (PingNav& p : lines[1]) p.time_s += 4e-4;  // written and read back with rounding
  PingNav stranger = lines[0].back();
  stranger.time_s = 1e6;  // another recording's pose
  lines[0].push_back(stranger);
  const EveryPingNavigation every = CorrectedNavigationForEveryPing(s.recorded, lines);
  EXPECT_EQ(every.in_graph, 800);
  EXPECT_EQ(every.corrected_unmatched, 1);
  EXPECT_EQ(every.nav[s.line2_begin].time_s, s.recorded[s.line2_begin].time_s);

  CorrectionThroughGapsOptions strict;
  strict.time_tolerance_s = 1e-4;
  EXPECT_EQ(CorrectedNavigationForEveryPing(s.recorded, lines, strict).in_graph, 400);
}

TEST(CorrectionThroughGapsTest, NoMatchingPoseKeepsTheRecordedNavigation) {
  const UTurnSurvey s = MakeUTurnSurvey();
  const EveryPingNavigation none = CorrectedNavigationForEveryPing(s.recorded, {});
  EXPECT_EQ(none.recorded, static_cast<int>(s.recorded.size()));
  EXPECT_EQ(none.nav[100].position_m, s.recorded[100].position_m);
}

TEST(CorrectionThroughGapsTest, RejectsUnorderedRecordedTimeAndBadOptions) {
  UTurnSurvey s = MakeUTurnSurvey();
  CorrectionThroughGapsOptions bad;
  bad.time_tolerance_s = -1.0;
  EXPECT_THROW(CorrectedNavigationForEveryPing(s.recorded, {}, bad), std::invalid_argument);
  s.recorded[5].time_s = s.recorded[4].time_s;
  EXPECT_THROW(CorrectedNavigationForEveryPing(s.recorded, {}), std::invalid_argument);
}

// export-xtf's path end to end: a simulated 3-line survey written as one continuous XTF
// recording with its turns, its lines read back (turns cut out), each line moved differently
// (as a run's corrected trajectory would be), the corrected copy written and read back.
class ExportThroughTurnsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim::SimulatorOptions options = sim::PresetOptions("small");
    options.seed = 2;
    const Survey simulated = sim::Simulate(options).survey;
    source_ = new std::filesystem::path(TempPath("source.xtf"));
    xtf::WriteXtf(simulated, *source_);
  }
  static void TearDownTestSuite() {
    std::filesystem::remove(*source_);
    delete source_;
  }
  static std::filesystem::path TempPath(const std::string& name) {
    return std::filesystem::temp_directory_path() /
           ("sss_through_gaps_" + std::to_string(::getpid()) + "_" + name);
  }
  // Every sonar ping's horizontal position in `frame`, in file order.
  static Trajectory PingPositions(const std::filesystem::path& path, const geo::LocalFrame& frame) {
    Trajectory nav;
    for (const xtf::XtfSonarPing& ping : xtf::ReadXtf(path).pings) {
      PingNav p;
      p.time_s = ping.time_s;
      p.position_m = frame.ToWorld(ping.sensor_y, ping.sensor_x, 0.0);
      nav.push_back(p);
    }
    return nav;
  }
  static std::filesystem::path* source_;
};
std::filesystem::path* ExportThroughTurnsTest::source_ = nullptr;

TEST_F(ExportThroughTurnsTest, CorrectedFileHasNoStepLargerThanRecordedPlusTenCentimetres) {
  xtf::XtfSurveyReport report;
  const Survey survey = xtf::SurveyFromXtf(xtf::ReadXtf(*source_), {}, &report);
  ASSERT_EQ(survey.swaths.size(), 3u);
  ASSERT_GT(report.pings_in_turns, 200);
  std::vector<Trajectory> corrected;  // the lines moved by 2-4 m and rotated by 0.5-1.5 deg
  for (std::size_t k = 0; k < survey.swaths.size(); ++k) {
    const double d = static_cast<double>(k);
    corrected.push_back(Moved(survey.swaths[k].nav, {3.0 - 2.0 * d, -1.0 + 1.5 * d},
                              (0.5 + 0.5 * d) * (k % 2 ? -1.0 : 1.0) * kDegToRad,
                              survey.swaths[k].nav.front().position_m.head<2>()));
  }
  const EveryPingNavigation every = CorrectedNavigationForEveryPing(report.navigation, corrected);
  EXPECT_EQ(every.in_graph, survey.NumPings());
  EXPECT_EQ(every.interpolated + every.held, report.pings_in_turns + report.pings_in_short_lines);

  const geo::LocalFrame frame(*survey.origin);
  const double recorded_step = MaxHorizontalStep(PingPositions(*source_, frame));
  const std::filesystem::path before = TempPath("lines_only.xtf");
  const std::filesystem::path after = TempPath("every_ping.xtf");
  xtf::WriteXtfWithNavigation(*source_, before, corrected, *survey.origin);
  const xtf::XtfNavigationExportReport written =
      xtf::WriteXtfWithNavigation(*source_, after, {every.nav}, *survey.origin);
  EXPECT_EQ(written.pings_updated, written.pings_in_file);
  const double lines_only_step = MaxHorizontalStep(PingPositions(before, frame));
  const double every_ping_step = MaxHorizontalStep(PingPositions(after, frame));
  std::filesystem::remove(before);
  std::filesystem::remove(after);
  EXPECT_GT(lines_only_step, recorded_step + 1.0);  // the jump at the line ends, before
  EXPECT_LE(every_ping_step, recorded_step + 0.1);
}

}  // namespace
}  // namespace sss::slam
