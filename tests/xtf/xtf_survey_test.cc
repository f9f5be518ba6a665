#include "sss/xtf/xtf_survey.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "sss/core/error.h"
#include "sss/geo/local_frame.h"
#include "sss/geo/projected_crs.h"
#include "sss/io/survey_io.h"
#include "xtf_test_util.h"

namespace sss::xtf {
namespace {

namespace fs = std::filesystem;
using testing::Append;
using testing::ByteVector;
using testing::ChannelSpec;
using testing::Encode;
using testing::FileHeader;
using testing::Put;
using testing::SonarPacket;
using testing::WriteTemp;

using testing::kR2Sonic;
using testing::kScotsman;

using sss::test::InputErrorMessage;

class ScotsmanTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    file_ = new XtfFile(ReadXtf(kScotsman));
    report_ = new XtfSurveyReport();
    survey_ = new Survey(SurveyFromXtf(*file_, XtfSurveyOptions{}, report_));
  }
  static void TearDownTestSuite() {
    delete survey_;
    delete report_;
    delete file_;
  }
  static const Trajectory& Nav() { return survey_->swaths.at(0).nav; }

  static XtfFile* file_;
  static XtfSurveyReport* report_;
  static Survey* survey_;
};
XtfFile* ScotsmanTest::file_ = nullptr;
XtfSurveyReport* ScotsmanTest::report_ = nullptr;
Survey* ScotsmanTest::survey_ = nullptr;

TEST_F(ScotsmanTest, UsesEveryPingWithNavigation) {
  EXPECT_EQ(report_->pings_read, 461);
  EXPECT_EQ(report_->pings_used, 460);  // ping 0 has all-zero navigation
  EXPECT_EQ(report_->pings_without_navigation, 1);
  EXPECT_EQ(report_->pings_interpolated, 0);
  EXPECT_EQ(report_->distinct_fixes, 219);
  ASSERT_EQ(survey_->swaths.size(), 1u);
  const Swath& swath = survey_->swaths[0];
  EXPECT_EQ(swath.name, "scotsman-iver2");
  EXPECT_EQ(swath.NumPings(), 460);
  EXPECT_EQ(swath.waterfall.rows, 460);
  EXPECT_EQ(swath.waterfall.cols, 2 * 1024);  // bins_per_side 0 = the 1024 samples per channel
}

TEST_F(ScotsmanTest, OriginIsTheFirstFix) {
  ASSERT_TRUE(survey_->origin.has_value());
  EXPECT_NEAR(survey_->origin->latitude_deg, 48.4455, 1e-3);
  EXPECT_NEAR(survey_->origin->longitude_deg, -68.828, 1e-3);
  EXPECT_EQ(survey_->origin->height_m, 0.0);
  EXPECT_EQ(survey_->origin->latitude_deg, file_->pings[1].sensor_y);
  EXPECT_NEAR(Nav().front().position_m.head<2>().norm(), 0.0, 1e-9);
}

TEST_F(ScotsmanTest, TrackIsOneSmoothLine) {
  const double length = (Nav().back().position_m - Nav().front().position_m).head<2>().norm();
  EXPECT_GT(length, 45.0);
  EXPECT_LT(length, 65.0);
  double largest_step = 0.0;
  for (std::size_t i = 1; i < Nav().size(); ++i) {
    const double step = (Nav()[i].position_m - Nav()[i - 1].position_m).head<2>().norm();
    largest_step = std::max(largest_step, step);
    EXPECT_LT(step, 1.0) << i;
    EXPECT_GT(Nav()[i].time_s, Nav()[i - 1].time_s) << i;
  }
  EXPECT_LT(largest_step, 0.3);  // measured 0.23 m: ~1 m/s at ~9 pings/s
}

TEST_F(ScotsmanTest, AttitudeDepthAltitudeAndSpeedAreConverted) {
  double min_depth = 1e9, max_depth = -1e9, min_alt = 1e9, max_alt = -1e9;
  double min_yaw = 1e9, max_yaw = -1e9, max_speed = 0.0;
  for (const PingNav& nav : Nav()) {
    min_depth = std::min(min_depth, nav.position_m.z());
    max_depth = std::max(max_depth, nav.position_m.z());
    min_alt = std::min(min_alt, nav.altitude_m);
    max_alt = std::max(max_alt, nav.altitude_m);
    min_yaw = std::min(min_yaw, nav.rpy_rad.z());
    max_yaw = std::max(max_yaw, nav.rpy_rad.z());
    max_speed = std::max(max_speed, nav.speed_mps);
  }
  EXPECT_GE(min_depth, 14.0 - 0.05);
  EXPECT_LE(max_depth, 23.4 + 0.05);
  EXPECT_GE(min_alt, 2.6 - 0.05);
  EXPECT_LE(max_alt, 11.4 + 0.1);  // measured 2.63..11.45 m
  EXPECT_GE(min_yaw, -0.42);
  EXPECT_LE(max_yaw, 0.0);
  EXPECT_GT(max_speed, 0.5);  // knots converted: the AUV moves at ~1 m/s
  EXPECT_LT(max_speed, 2.0);
  // One ping checked field by field.
  const XtfSonarPing& ping = file_->pings[1];
  const PingNav& nav = Nav().front();
  EXPECT_EQ(nav.time_s, ping.time_s);
  EXPECT_DOUBLE_EQ(nav.position_m.z(), ping.sensor_depth_m);
  EXPECT_DOUBLE_EQ(nav.altitude_m, ping.sensor_primary_altitude_m);
  EXPECT_NEAR(nav.rpy_rad.x(), ping.sensor_roll_deg * std::numbers::pi / 180.0, 1e-12);
  EXPECT_NEAR(nav.rpy_rad.y(), ping.sensor_pitch_deg * std::numbers::pi / 180.0, 1e-12);
  EXPECT_NEAR(nav.rpy_rad.z(), (ping.sensor_heading_deg - 360.0) * std::numbers::pi / 180.0, 1e-12);
  EXPECT_NEAR(nav.speed_mps, ping.sensor_speed_knots * 1852.0 / 3600.0, 1e-12);
}

TEST_F(ScotsmanTest, SonarDescriptionComesFromTheFile) {
  const SonarDescription& sonar = survey_->sonar;
  EXPECT_EQ(sonar.Check(), "");
  EXPECT_EQ(sonar.model, file_->header.sonar_name);
  EXPECT_EQ(sonar.frequency_hz, file_->header.channels[0].frequency_khz * 1e3);
  EXPECT_NEAR(sonar.max_range_m, 29.98, 0.01);
  EXPECT_EQ(sonar.bins_per_side, 1024);
  EXPECT_EQ(sonar.sound_speed_mps, 1500.0);
  EXPECT_NEAR(1.0 / sonar.ping_rate_hz, 0.11, 0.02);
  EXPECT_EQ(sonar.port_lever_arm_m, Eigen::Vector3d::Zero());
}

TEST_F(ScotsmanTest, SurveyFolderRoundTrips) {
  const fs::path dir =
      fs::temp_directory_path() / ("sss_xtf_survey_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  io::WriteSurvey(*survey_, dir);
  const Survey read = io::ReadSurvey(dir);
  fs::remove_all(dir);
  ASSERT_EQ(read.swaths.size(), 1u);
  EXPECT_EQ(read.name, survey_->name);
  EXPECT_EQ(read.origin->latitude_deg, survey_->origin->latitude_deg);
  EXPECT_EQ(read.origin->longitude_deg, survey_->origin->longitude_deg);
  EXPECT_EQ(read.sonar.bins_per_side, survey_->sonar.bins_per_side);
  EXPECT_EQ(read.sonar.ping_rate_hz, survey_->sonar.ping_rate_hz);
  const Swath& a = survey_->swaths[0];
  const Swath& b = read.swaths[0];
  ASSERT_EQ(b.NumPings(), a.NumPings());
  EXPECT_EQ(cv::norm(a.waterfall, b.waterfall, cv::NORM_INF), 0.0);
  for (int i = 0; i < a.NumPings(); ++i) {
    EXPECT_EQ(b.nav[i].time_s, a.nav[i].time_s);
    EXPECT_EQ(b.nav[i].position_m, a.nav[i].position_m);
    EXPECT_EQ(b.nav[i].rpy_rad, a.nav[i].rpy_rad);
  }
}

TEST(XtfSurveyTest, MultibeamFileHasNoSideScanChannels) {
  const XtfFile file = ReadXtf(kR2Sonic);
  const std::string message = InputErrorMessage([&] { SurveyFromXtf(file, {}); });
  EXPECT_NE(message.find("no side-scan channels"), std::string::npos) << message;
}

ChannelSpec Channel(std::uint8_t type_of_channel) {
  ChannelSpec spec;
  spec.type_of_channel = type_of_channel;
  return spec;
}

// A ping with 4 samples per side at `seconds` past 21:13:00 at lat/lon (0, 0 = no fix).
ByteVector Ping(double seconds, double latitude_deg, double longitude_deg, float depth_m = 10.0f) {
  const std::vector<std::uint16_t> samples = {1, 2, 3, 4};
  ByteVector packet = SonarPacket({{0, 4, Encode(samples)}, {1, 4, Encode(samples)}});
  Put<std::uint8_t>(&packet, 20, static_cast<std::uint8_t>(seconds));
  Put<std::uint8_t>(
      &packet, 21, static_cast<std::uint8_t>(std::lround((seconds - std::floor(seconds)) * 100.0)));
  Put<double>(&packet, 160, latitude_deg);
  Put<double>(&packet, 168, longitude_deg);
  Put<float>(&packet, 192, depth_m);
  return packet;
}

XtfFile SyntheticFile(const std::vector<ByteVector>& pings, std::uint16_t nav_units = 3) {
  ByteVector bytes = FileHeader({Channel(1), Channel(2)}, 2);
  Put<std::uint16_t>(&bytes, 164, nav_units);
  for (const ByteVector& ping : pings) Append(&bytes, ping);
  return ReadXtf(WriteTemp(bytes));
}

TEST(XtfSurveyTest, EastingNorthingNavigationIsRejected) {
  const XtfFile file = SyntheticFile({Ping(1.0, 5e6, 4e5), Ping(2.0, 5e6, 4e5 + 1)}, 0);
  const std::string message = InputErrorMessage([&] { SurveyFromXtf(file, {}); });
  EXPECT_NE(message.find("NavUnits 0"), std::string::npos) << message;
}

TEST(XtfSurveyTest, InterpolatesMissingAndRepeatedFixesInTime) {
  const double lat0 = 48.0;
  const double dlat = 1e-4;  // ~11.1 m per fix
  const XtfFile file = SyntheticFile({
      Ping(1.0, 0.0, 0.0),                   // no fix at the start: dropped
      Ping(2.0, lat0, -68.0, 10.0f),         // fix A
      Ping(3.0, lat0, -68.0, 12.0f),         // A repeated
      Ping(4.0, 0.0, 0.0, 0.0f),             // no fix in between: interpolated
      Ping(6.0, lat0 + dlat, -68.0, 14.0f),  // fix B (4 s after A)
      Ping(6.0, lat0 + dlat, -68.0),         // same timestamp: dropped
      Ping(7.0, lat0 + dlat, -68.0, 16.0f),  // B repeated: keeps B
      Ping(8.0, 0.0, 0.0),                   // no fix at the end: dropped
  });
  XtfSurveyReport report;
  XtfSurveyOptions options;
  options.line_split.mode = LineSplitMode::kNone;  // 5 pings: too short for a line
  const Survey survey = SurveyFromXtf(file, options, &report);
  EXPECT_EQ(report.pings_read, 8);
  EXPECT_EQ(report.pings_used, 5);
  EXPECT_EQ(report.pings_without_navigation, 3);
  EXPECT_EQ(report.pings_interpolated, 1);
  EXPECT_EQ(report.distinct_fixes, 2);
  const Trajectory& nav = survey.swaths.at(0).nav;
  ASSERT_EQ(nav.size(), 5u);
  const double b_north = nav[3].position_m.x();
  EXPECT_NEAR(b_north, 11.12, 0.05);  // 1e-4 deg of latitude at 48 deg
  EXPECT_NEAR(nav[0].position_m.x(), 0.0, 1e-9);
  EXPECT_NEAR(nav[1].position_m.x(), 0.25 * b_north, 1e-9);    // t = 3 s of 2..6
  EXPECT_NEAR(nav[2].position_m.x(), 0.50 * b_north, 1e-9);    // t = 4 s
  EXPECT_NEAR(nav[4].position_m.x(), b_north, 1e-9);           // after the last fix change
  EXPECT_NEAR(nav[2].position_m.z(), 12.0 + 2.0 / 3.0, 1e-6);  // depth: 12 at 3 s, 14 at 6 s
  EXPECT_EQ(survey.swaths[0].waterfall.rows, 5);
  EXPECT_EQ(survey.sonar.bins_per_side, 4);
  EXPECT_NEAR(survey.sonar.ping_rate_hz, 1.0, 1e-9);  // median of 1, 1, 2, 1 s
  EXPECT_GE(report.notes.size(), 3u);
}

TEST_F(ScotsmanTest, IsOneLineWithTheFileAltitude) {
  ASSERT_EQ(report_->lines.size(), 1u);
  EXPECT_EQ(report_->lines[0].first_ping, 1);
  EXPECT_EQ(report_->lines[0].last_ping, 460);
  EXPECT_EQ(report_->lines[0].pings, 460);
  EXPECT_NEAR(report_->lines[0].length_m, 55.0, 10.0);
  EXPECT_EQ(report_->pings_in_turns, 0);
  EXPECT_EQ(report_->pings_altitude_from_file, 460);
  EXPECT_EQ(report_->pings_altitude_bottom_tracked, 0);
  EXPECT_EQ(report_->pings_navigation_from_packets, 0);
}

TEST_F(ScotsmanTest, BottomTrackFollowsTheFileAltitude) {
  XtfSurveyOptions options;
  options.altitude_source = XtfAltitudeSource::kBottomTrack;
  XtfSurveyReport report;
  const Survey tracked = SurveyFromXtf(*file_, options, &report);
  EXPECT_EQ(report.pings_altitude_bottom_tracked, 460);
  const Trajectory& a = Nav();
  const Trajectory& b = tracked.swaths.at(0).nav;
  ASSERT_EQ(a.size(), b.size());
  std::vector<double> ratio;
  for (std::size_t i = 0; i < a.size(); ++i) ratio.push_back(b[i].altitude_m / a[i].altitude_m);
  std::sort(ratio.begin(), ratio.end());
  // The first return sits ~19 % beyond the logged altitude (measured median ratio 1.19, also
  // seen by eye in the raw samples: the altimeter and the sonar do not see the same seabed
  // point, or the file's altitude has another reference); the track follows the logged altitude
  // from 11 m down to 2.6 m within that factor.
  RecordProperty("ratio_p5", std::to_string(ratio[ratio.size() / 20]));
  RecordProperty("ratio_p95", std::to_string(ratio[ratio.size() * 19 / 20]));
  EXPECT_NEAR(ratio[ratio.size() / 2], 1.19, 0.04);
  EXPECT_GT(ratio[ratio.size() / 20], 1.05);
  EXPECT_LT(ratio[ratio.size() * 19 / 20], 1.32);
}

TEST_F(ScotsmanTest, BottomTrackReplacesMissingAltitude) {
  XtfFile file = *file_;
  for (std::size_t p = 100; p < 200; ++p) file.pings[p].sensor_primary_altitude_m = 0.0f;
  XtfSurveyReport report;
  const Survey survey = SurveyFromXtf(file, {}, &report);
  EXPECT_EQ(report.pings_altitude_bottom_tracked, 100);
  EXPECT_EQ(report.pings_altitude_from_file, 360);
  const XtfLineReport& line = report.lines.at(0);
  // Swath ping i is file ping i + 1 (ping 0 has no navigation).
  EXPECT_EQ(line.altitude_origin[98], AltitudeOrigin::kFile);
  EXPECT_EQ(line.altitude_origin[99], AltitudeOrigin::kBottomTrack);
  EXPECT_EQ(line.altitude_origin[198], AltitudeOrigin::kBottomTrack);
  EXPECT_EQ(line.altitude_origin[199], AltitudeOrigin::kFile);
  const double tracked = survey.swaths[0].nav[150].altitude_m;
  EXPECT_NEAR(tracked, 1.19 * file_->pings[151].sensor_primary_altitude_m, 1.0);
  bool noted = false;
  for (const std::string& note : report.notes)
    noted |= note.find("pings 99-198") != std::string::npos;
  EXPECT_TRUE(noted);
}

// A ping at `seconds` after 21:00:00 with `heading_deg`, at lat/lon (0, 0 = no fix).
ByteVector TimedPing(double seconds, double latitude_deg, double longitude_deg, float heading_deg) {
  const std::vector<std::uint16_t> samples = {1, 2, 3, 4};
  ByteVector packet = SonarPacket({{0, 4, Encode(samples)}, {1, 4, Encode(samples)}});
  const int whole = static_cast<int>(seconds);
  Put<std::uint8_t>(&packet, 18, static_cast<std::uint8_t>(21 + whole / 3600));
  Put<std::uint8_t>(&packet, 19, static_cast<std::uint8_t>(whole / 60 % 60));
  Put<std::uint8_t>(&packet, 20, static_cast<std::uint8_t>(whole % 60));
  Put<std::uint8_t>(&packet, 21, static_cast<std::uint8_t>(std::lround((seconds - whole) * 100)));
  Put<double>(&packet, 160, latitude_deg);
  Put<double>(&packet, 168, longitude_deg);
  Put<float>(&packet, 212, heading_deg);
  return packet;
}

TEST(XtfSurveyTest, SplitsARecordingAtTurnsAndGaps) {
  // 60 s north, a 180-degree turn in 30 s, 60 s south, a 20 s pause, 60 s south again, then a
  // 5 s stub after another pause. One ping per second; ~1.1 m/s.
  std::vector<ByteVector> pings;
  double t = 0.0, lat = 48.0;
  auto run = [&](int seconds, double heading_start, double heading_end) {
    for (int i = 0; i < seconds; ++i, t += 1.0) {
      const double heading = heading_start + (heading_end - heading_start) * i / seconds;
      lat += 1e-5 * std::cos(heading * std::numbers::pi / 180.0);
      pings.push_back(TimedPing(t, lat, -68.0, static_cast<float>(heading)));
    }
  };
  run(60, 0.0, 0.0);
  run(30, 0.0, 180.0);
  run(60, 180.0, 180.0);
  t += 20.0;
  run(60, 180.0, 180.0);
  t += 20.0;
  run(5, 180.0, 180.0);
  const XtfFile file = SyntheticFile(pings);
  XtfSurveyReport report;
  const Survey survey = SurveyFromXtf(file, {}, &report);
  ASSERT_EQ(survey.swaths.size(), 3u);
  EXPECT_EQ(survey.swaths[0].name, file.path.stem().string() + "_01");
  EXPECT_EQ(survey.swaths[2].name, file.path.stem().string() + "_03");
  // The turn (6 deg/s) is flagged while the 20 s window sees more than 30 degrees of it: from
  // ~5 s before it starts to ~5 s after it ends.
  EXPECT_NEAR(survey.swaths[0].NumPings(), 55, 2);
  EXPECT_NEAR(survey.swaths[1].NumPings(), 55, 2);
  EXPECT_EQ(survey.swaths[2].NumPings(), 60);
  EXPECT_NEAR(report.pings_in_turns, 40, 3);
  EXPECT_EQ(report.pings_in_short_lines, 5);
  EXPECT_EQ(report.lines.at(2).first_ping, 150);
  EXPECT_NEAR(report.lines[2].length_m, 59 * 1.112, 0.1);
  for (const Swath& swath : survey.swaths) {
    for (const PingNav& nav : swath.nav) {
      EXPECT_LT(std::abs(std::remainder(nav.rpy_rad.z(), std::numbers::pi)), 0.3);
    }
  }
}

TEST(XtfSurveyTest, TakesPositionsFromNavigationPacketsWhenPingsHaveNone) {
  // Pings at 1..4 s without a fix in their header; fixes at 0.5 s and 4.5 s, attitude at 0 s
  // and 5 s.
  ByteVector bytes = FileHeader({Channel(1), Channel(2)}, 2);
  Append(&bytes, testing::NavigationPacket(0, 500000, 48.0, -68.0));
  Append(&bytes, testing::AttitudePacket(0, 0, 0.0f, 0.0f, 350.0f));
  for (int s = 1; s <= 4; ++s) Append(&bytes, Ping(s, 0.0, 0.0));
  Append(&bytes, testing::NavigationPacket(4, 500000, 48.0 + 4e-4, -68.0));
  Append(&bytes, testing::AttitudePacket(5, 0, 5.0f, 0.0f, 10.0f));
  // The synthetic pings start at 21:13:00 + s; the packets at 21:13:SS too.
  const XtfFile file = ReadXtf(WriteTemp(bytes));
  XtfSurveyOptions options;
  options.line_split.mode = LineSplitMode::kNone;
  options.max_packet_gap_s = 10.0;
  XtfSurveyReport report;
  const Survey survey = SurveyFromXtf(file, options, &report);
  EXPECT_EQ(report.pings_navigation_from_packets, 4);
  const Trajectory& nav = survey.swaths.at(0).nav;
  ASSERT_EQ(nav.size(), 4u);
  EXPECT_NEAR(survey.origin->latitude_deg, 48.0 + 0.5e-4, 1e-12);  // the fix at 1 s
  const double step = nav[1].position_m.x() - nav[0].position_m.x();
  EXPECT_NEAR(step, 11.12, 0.05);  // 1e-4 deg per second
  EXPECT_NEAR(nav[3].position_m.x() - nav[0].position_m.x(), 3.0 * step, 1e-6);
  EXPECT_NEAR(nav[0].rpy_rad.z(), -6.0 * std::numbers::pi / 180.0, 1e-6);  // 350 -> 10 deg
  EXPECT_NEAR(nav[3].rpy_rad.z(), 6.0 * std::numbers::pi / 180.0, 1e-6);
  EXPECT_NEAR(nav[2].rpy_rad.y(), 3.0 * std::numbers::pi / 180.0, 1e-6);
  // With packets too far apart the pings have no navigation at all.
  options.max_packet_gap_s = 2.0;
  EXPECT_NE(InputErrorMessage([&] { SurveyFromXtf(file, options); }).find("at least 2"),
            std::string::npos);
}

TEST(XtfSurveyTest, RejectsInvalidOptions) {
  XtfSurveyOptions options;
  EXPECT_EQ(options.Check(), "");
  options.waterfall.bins_per_side = -1;
  EXPECT_NE(options.Check(), "");
  options = {};
  options.default_sound_speed_mps = 0.0;
  EXPECT_NE(options.Check(), "");
  EXPECT_THROW(SurveyFromXtf(ReadXtf(kScotsman, {.max_pings = 3}), options), std::invalid_argument);
}

// Easting/northing files (NavUnits 0): the real file's fixes turned into UTM zone 19N metres are
// refused without a CRS (the message says what to give) and read back, with --crs, to the same
// latitude/longitude within 1e-8 deg and the same world positions within 1 mm.
TEST(XtfSurveyTest, EastingNorthingFilesNeedTheirCrsAndConvertBack) {
  const XtfFile original = ReadXtf(testing::kScotsman);
  const std::string crs = "EPSG:" + std::to_string(geo::UtmEpsg(48.4455, -68.828));
  ASSERT_EQ(crs, "EPSG:32619");
  const geo::ProjectedToGeodetic utm(crs);
  XtfFile projected = original;
  for (XtfSonarPing& ping : projected.pings) {
    if (ping.sensor_x == 0.0 && ping.sensor_y == 0.0) continue;
    const Eigen::Vector2d en = utm.EastingNorthing(ping.sensor_y, ping.sensor_x);
    ping.sensor_x = en.x();
    ping.sensor_y = en.y();
  }
  projected.header.nav_units = 0;
  EXPECT_NE(InputErrorMessage([&] { SurveyFromXtf(projected, {}); }).find("--crs"), std::string::npos);
  EXPECT_NE(InputErrorMessage([&] { ConvertProjectedNavigation(&projected, "EPSG:4326"); })
                .find("not a projected CRS"),
            std::string::npos);
  EXPECT_EQ(ConvertProjectedNavigation(&projected, crs), 460);
  EXPECT_EQ(projected.header.nav_units, 3);
  for (size_t i = 0; i < original.pings.size(); ++i) {
    EXPECT_NEAR(projected.pings[i].sensor_y, original.pings[i].sensor_y, 1e-8);
    EXPECT_NEAR(projected.pings[i].sensor_x, original.pings[i].sensor_x, 1e-8);
  }
  const Survey a = SurveyFromXtf(original, {}), b = SurveyFromXtf(projected, {});
  ASSERT_EQ(a.swaths.size(), b.swaths.size());
  for (size_t s = 0; s < a.swaths.size(); ++s)
    for (size_t p = 0; p < a.swaths[s].nav.size(); ++p)
      EXPECT_LT((a.swaths[s].nav[p].position_m - b.swaths[s].nav[p].position_m).norm(), 1e-3);
}

}  // namespace
}  // namespace sss::xtf
