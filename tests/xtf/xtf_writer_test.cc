#include "sss/xtf/xtf_writer.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "sss/core/pose.h"
#include "sss/geo/local_frame.h"
#include "sss/sim/simulator.h"
#include "sss/xtf/xtf_reader.h"
#include "sss/xtf/xtf_survey.h"
#include "xtf_test_util.h"

namespace sss::xtf {
namespace {

namespace fs = std::filesystem;
using testing::kScotsman;

fs::path TempPath(const std::string& name) {
  return fs::temp_directory_path() / ("sss_xtf_writer_" + std::to_string(::getpid()) + "_" + name);
}

std::vector<char> FileBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class SimulatedXtfTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim::SimulatorOptions options = sim::PresetOptions("small");
    options.seed = 1;
    survey_ = new Survey(sim::Simulate(options).survey);
    path_ = new fs::path(TempPath("small.xtf"));
    WriteXtf(*survey_, *path_);
  }
  static void TearDownTestSuite() {
    fs::remove(*path_);
    delete path_;
    delete survey_;
  }
  static Survey* survey_;
  static fs::path* path_;
};
Survey* SimulatedXtfTest::survey_ = nullptr;
fs::path* SimulatedXtfTest::path_ = nullptr;

TEST_F(SimulatedXtfTest, RoundTripPreservesImagesAndNavigation) {
  const XtfFile file = ReadXtf(*path_);
  EXPECT_TRUE(file.warnings.empty());
  ASSERT_EQ(static_cast<int>(file.pings.size()), survey_->NumPings());
  EXPECT_EQ(file.header.channels.at(0).sample_format, 5);
  XtfSurveyOptions options;
  options.origin = survey_->origin;
  options.line_split.mode = LineSplitMode::kNone;
  options.altitude_source = XtfAltitudeSource::kFile;
  XtfSurveyReport report;
  const Survey read = SurveyFromXtf(file, options, &report);
  ASSERT_EQ(read.swaths.size(), 1u);
  EXPECT_EQ(read.NumPings(), survey_->NumPings());
  EXPECT_EQ(read.sonar.bins_per_side, survey_->sonar.bins_per_side);
  EXPECT_NEAR(read.sonar.max_range_m, survey_->sonar.max_range_m, 1e-5);
  EXPECT_EQ(read.sonar.frequency_hz, survey_->sonar.frequency_hz);
  EXPECT_NEAR(read.sonar.vertical_beam_width_rad, survey_->sonar.vertical_beam_width_rad, 1e-6);
  EXPECT_NEAR(read.sonar.sound_speed_mps, survey_->sonar.sound_speed_mps, 1e-9);

  const double epoch_s = 1577836800.0;  // 2020-01-01, the writer's default for time 0
  const Swath& got = read.swaths[0];
  int row = 0;
  double worst_sample = 0.0, worst_position = 0.0, worst_depth = 0.0, worst_angle = 0.0,
         worst_time = 0.0;
  for (const Swath& swath : survey_->swaths) {
    for (int p = 0; p < swath.NumPings(); ++p, ++row) {
      for (int c = 0; c < swath.waterfall.cols; ++c) {
        const double expected = swath.waterfall(p, c);
        worst_sample = std::max(worst_sample, std::abs(got.waterfall(row, c) - expected) /
                                                  std::max(1e-3, std::abs(expected)));
      }
      const PingNav& a = swath.nav[p];
      const PingNav& b = got.nav[row];
      worst_time = std::max(worst_time, std::abs(b.time_s - (a.time_s + epoch_s)));
      worst_position = std::max(worst_position, (b.position_m - a.position_m).head<2>().norm());
      worst_depth = std::max(worst_depth, std::abs(b.position_m.z() - a.position_m.z()));
      for (int k = 0; k < 3; ++k) {
        worst_angle = std::max(worst_angle, std::abs(WrapAngle(b.rpy_rad[k] - a.rpy_rad[k])));
      }
      EXPECT_NEAR(b.altitude_m, a.altitude_m, 1e-5 * a.altitude_m);
      EXPECT_NEAR(b.speed_mps, a.speed_mps, 1e-6);
    }
  }
  // Samples are float32 in XTF as in the survey; resampling 1:1 bins leaves rounding only.
  EXPECT_LT(worst_sample, 1e-5);
  EXPECT_LT(worst_position, 1e-6);  // lat/lon are doubles
  EXPECT_LT(worst_depth, 1e-5);     // float32 m
  EXPECT_LT(worst_angle, 1e-6);     // float32 deg
  EXPECT_LT(worst_time, 1e-6);      // the simulator's 0.2 s steps fit the 10 ms clock
}

TEST_F(SimulatedXtfTest, LineSplittingRecoversTheSimulatedLines) {
  XtfSurveyOptions options;
  options.origin = survey_->origin;
  XtfSurveyReport report;
  const Survey read = SurveyFromXtf(ReadXtf(*path_), options, &report);
  // The simulated swaths include half of each turn; the splitter cuts the turns out (the
  // 20 s window also takes ~10 s of straight track on each side of a turn).
  EXPECT_EQ(read.swaths.size(), survey_->swaths.size());
  EXPECT_GT(report.pings_in_turns, 200);
  for (const XtfLineReport& line : report.lines) EXPECT_GT(line.pings, 200) << line.name;
}

TEST_F(SimulatedXtfTest, ReportKeepsTheNavigationOfTheTurnsCutOut) {
  XtfSurveyOptions options;
  options.origin = survey_->origin;
  XtfSurveyReport report;
  const XtfFile file = ReadXtf(*path_);
  const Survey read = SurveyFromXtf(file, options, &report);
  // Every ping of the recording (each has navigation), lines and turns, in time order.
  ASSERT_EQ(static_cast<int>(report.navigation.size()), survey_->NumPings());
  EXPECT_EQ(report.pings_used + report.pings_in_turns + report.pings_in_short_lines,
            survey_->NumPings());
  for (std::size_t i = 0; i < report.navigation.size(); ++i) {
    ASSERT_EQ(report.navigation[i].time_s, file.pings[i].time_s) << i;
  }
  // Each swath is the part of it from its line's first ping on, exactly.
  for (std::size_t k = 0; k < read.swaths.size(); ++k) {
    const Trajectory& nav = read.swaths[k].nav;
    const std::int64_t first = report.lines[k].first_ping;
    for (std::size_t p = 0; p < nav.size(); ++p) {
      const PingNav& all = report.navigation[first + p];
      ASSERT_EQ(nav[p].time_s, all.time_s);
      ASSERT_EQ(nav[p].position_m, all.position_m);
      ASSERT_EQ(nav[p].rpy_rad, all.rpy_rad);
      ASSERT_EQ(nav[p].altitude_m, all.altitude_m);
    }
  }
  // Several files: one after the other.
  std::vector<XtfFileImport> imports(2);
  imports[0].report.navigation.assign(report.navigation.begin(), report.navigation.begin() + 10);
  imports[1].report.navigation.assign(report.navigation.begin() + 10, report.navigation.end());
  const Trajectory joined = RecordedNavigation(imports);
  ASSERT_EQ(joined.size(), report.navigation.size());
  EXPECT_EQ(joined[10].time_s, report.navigation[10].time_s);
}

TEST(XtfWriterTest, RefusesSurveyWithoutOrigin) {
  Survey survey;
  EXPECT_THROW(WriteXtf(survey, TempPath("none.xtf")), std::invalid_argument);
}

TEST(XtfExportTest, ReplacesOnlyTheNavigationFields) {
  XtfSurveyOptions options;
  const XtfFile file = ReadXtf(kScotsman);
  const Survey survey = SurveyFromXtf(file, options);
  std::vector<Trajectory> corrected;
  for (const Swath& swath : survey.swaths) {
    Trajectory nav = swath.nav;
    for (PingNav& p : nav) {
      p.position_m += Eigen::Vector3d(5.0, -2.0, 1.0);
      p.rpy_rad += Eigen::Vector3d(0.01, -0.02, 0.1);
    }
    corrected.push_back(nav);
  }
  const fs::path out = TempPath("corrected.xtf");
  const XtfNavigationExportReport report =
      WriteXtfWithNavigation(kScotsman, out, corrected, *survey.origin);
  EXPECT_EQ(report.pings_in_file, 461);
  EXPECT_EQ(report.pings_updated, 460);
  EXPECT_EQ(report.pings_unchanged, 1);  // ping 0: no navigation, not in the survey

  const std::vector<char> before = FileBytes(kScotsman);
  const std::vector<char> after = FileBytes(out);
  ASSERT_EQ(before.size(), after.size());
  // The bytes each updated ping may change: SensorY/X (160..175), depth (192..195), pitch,
  // roll, heading (204..215).
  std::set<std::size_t> allowed;
  for (std::size_t p = 1; p < file.pings.size(); ++p) {
    const std::size_t base = file.pings[p].file_offset;
    for (std::size_t k = 160; k < 176; ++k) allowed.insert(base + k);
    for (std::size_t k = 192; k < 196; ++k) allowed.insert(base + k);
    for (std::size_t k = 204; k < 216; ++k) allowed.insert(base + k);
  }
  std::size_t changed = 0, outside = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (before[i] == after[i]) continue;
    ++changed;
    if (allowed.count(i) == 0) ++outside;
  }
  EXPECT_EQ(outside, 0u);
  EXPECT_GT(changed, 460u * 20u);

  // The new navigation reads back as the corrected trajectory.
  const XtfFile written = ReadXtf(out);
  const geo::LocalFrame frame(*survey.origin);
  for (int i : {0, 200, 459}) {
    const XtfSonarPing& ping = written.pings[i + 1];
    const PingNav& want = corrected[0][i];
    const Eigen::Vector3d world = frame.ToWorld(ping.sensor_y, ping.sensor_x, 0.0);
    EXPECT_NEAR(world.x(), want.position_m.x(), 1e-6) << i;
    EXPECT_NEAR(world.y(), want.position_m.y(), 1e-6) << i;
    EXPECT_NEAR(ping.sensor_depth_m, want.position_m.z(), 1e-5) << i;
    EXPECT_NEAR(WrapAngle(ping.sensor_heading_deg * std::numbers::pi / 180.0 - want.rpy_rad.z()),
                0.0, 1e-6)
        << i;
    EXPECT_NEAR(ping.sensor_roll_deg * std::numbers::pi / 180.0, want.rpy_rad.x(), 1e-6) << i;
    EXPECT_NEAR(ping.sensor_pitch_deg * std::numbers::pi / 180.0, want.rpy_rad.y(), 1e-6) << i;
  }
  EXPECT_EQ(written.pings[0].sensor_y, 0.0);  // untouched
  fs::remove(out);
}

}  // namespace
}  // namespace sss::xtf
