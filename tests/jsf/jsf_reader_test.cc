// The JSF reader against files written here from the tables of shared/formats/JSF.md: no real
// JSF file with a clear licence is available to the project.
#include "sss/jsf/jsf_reader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "jsf/jsf_test_writer.h"
#include "sss/xtf/xtf_survey.h"

namespace sss::jsf {
namespace {

namespace fs = std::filesystem;
using test::Append;
using test::Bytes;
using test::kT0;
using test::Message;
using test::Put;
using test::Situation;
using test::Sonar;

fs::path WriteTemp(const Bytes& bytes) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path path = fs::temp_directory_path() / (std::string("sss_jsf_") + info->name() + "_" +
                                                     std::to_string(::getpid()) + ".jsf");
  std::ofstream(path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()),
             static_cast<std::streamsize>(bytes.size()));
  return path;
}

TEST(JsfReaderTest, PairsInterleavedDualFrequencyMessagesBySubsystemAndPing) {
  Bytes bytes;
  // Low (20) and high (21) frequency interleaved, starboard sometimes before port.
  for (std::uint32_t p = 0; p < 4; ++p) {
    Append(&bytes, Sonar({.subsystem = 21, .channel = 1, .ping = p}));
    Append(&bytes, Sonar({.subsystem = 20, .channel = 0, .ping = p}));
    Append(&bytes, Sonar({.subsystem = 21, .channel = 0, .ping = p}));
    Append(&bytes, Sonar({.subsystem = 20, .channel = 1, .ping = p}));
  }
  Append(&bytes, Message(82, 0, 0, Bytes(40, 0)));  // skipped
  const JsfFile file = ReadJsf(WriteTemp(bytes));
  EXPECT_TRUE(file.warnings.empty());
  ASSERT_EQ(file.pings.size(), 8u);
  EXPECT_EQ(file.message_counts.at(80), 16);
  EXPECT_EQ(file.message_counts.at(82), 1);
  EXPECT_EQ(file.unpaired_messages, 0);
  int low = 0;
  for (const JsfPing& ping : file.pings) {
    low += ping.subsystem == 20 ? 1 : 0;
    ASSERT_EQ(ping.port.samples.size(), 1000u);
    EXPECT_EQ(ping.port.samples[5], 105.0f);       // channel 0
    EXPECT_EQ(ping.starboard.samples[5], 115.0f);  // channel 1
  }
  EXPECT_EQ(low, 4);
  const JsfPing& ping = file.pings.back();
  EXPECT_EQ(ping.ping_number, 3u);
  EXPECT_DOUBLE_EQ(ping.time_s, kT0 + 0.75);
  EXPECT_NEAR(ping.latitude_deg, 58.25, 1e-6);
  EXPECT_NEAR(ping.longitude_deg, 11.45, 1e-6);
  EXPECT_EQ(ping.depth_m, 12.5);
  EXPECT_EQ(ping.altitude_m, 8.25);
  EXPECT_EQ(ping.sound_speed_mps, 1480.0);
  EXPECT_EQ(ping.heading_deg, 90.0);
  EXPECT_NEAR(ping.pitch_deg, 1.0, 0.01);
  EXPECT_NEAR(ping.roll_deg, -2.0, 0.01);
  EXPECT_EQ(ping.speed_knots, 4.0);
}

TEST(JsfReaderTest, DecodesIqMagnitudeWeightingAndLargeSampleCounts) {
  Bytes bytes;
  Append(&bytes, Sonar({.channel = 0, .samples = 70000, .format = 1, .weight = 2}));
  Append(&bytes, Sonar({.channel = 1, .samples = 70000, .format = 1, .weight = -1}));
  const JsfFile file = ReadJsf(WriteTemp(bytes));
  ASSERT_EQ(file.pings.size(), 1u);
  ASSERT_EQ(file.pings[0].port.samples.size(), 70000u);           // > 65535: MSB bits 8-11 used
  EXPECT_FLOAT_EQ(file.pings[0].port.samples[9], 5.0f * 10 / 4);  // |(30, -40)| x 2^-2
  EXPECT_FLOAT_EQ(file.pings[0].starboard.samples[9], 5.0f * 10 * 2);
}

TEST(JsfReaderTest, ConvertsToASurveyWithSlantRangeFromIntervalAndSoundSpeed) {
  Bytes bytes;
  for (std::uint32_t p = 0; p < 120; ++p) {
    const double lat = 58.25 + 1e-5 * p;
    Append(&bytes, Situation(kT0 + p / 4.0 - 0.1, lat, 11.45));
    Append(&bytes, Sonar({.channel = 0, .ping = p, .starting_depth = 100, .latitude_deg = 58.0}));
    Append(&bytes, Sonar({.channel = 1, .ping = p, .starting_depth = 100, .latitude_deg = 58.0}));
  }
  const JsfFile file = ReadJsf(WriteTemp(bytes));
  EXPECT_EQ(file.position_fixes.size(), 120u);
  const xtf::XtfFile as_xtf = JsfAsXtf(file);
  ASSERT_EQ(as_xtf.pings.size(), 120u);
  // (100 + 1000) samples x 20 us x 1480 / 2 m/s.
  EXPECT_NEAR(as_xtf.pings[0].channels[0].slant_range_m, 1100 * 20e-6 * 740.0, 1e-4);
  xtf::XtfSurveyOptions options;
  options.navigation_source = xtf::XtfNavigationSource::kPackets;  // JSF.md pitfall 4
  options.line_split.mode = xtf::LineSplitMode::kNone;
  options.waterfall.bins_per_side = 1100;  // one bin per sample over the whole range
  xtf::XtfSurveyReport report;
  const Survey survey = xtf::SurveyFromXtf(as_xtf, options, &report);
  EXPECT_EQ(report.pings_navigation_from_packets, 119);  // ping 119 is after the last fix
  ASSERT_EQ(survey.swaths.size(), 1u);
  EXPECT_NEAR(survey.sonar.max_range_m, 16.28, 1e-3);
  EXPECT_NEAR(survey.sonar.sound_speed_mps, 1480.0, 1e-3);
  // The packets, not the ping's own 58.0 deg, give the positions: ~1.114 m per ping north, the
  // fix 0.1 s before each ping => 0.4 of a step behind.
  const Trajectory& nav = survey.swaths[0].nav;
  EXPECT_NEAR(survey.origin->latitude_deg, 58.25 + 0.4e-5, 1e-9);
  EXPECT_NEAR(nav[100].position_m.x() - nav[0].position_m.x(), 100 * 1.1138, 0.01);
  EXPECT_NEAR(nav[0].rpy_rad.z(), 3.14159265 / 2, 1e-6);
  EXPECT_NEAR(nav[0].altitude_m, 8.25, 1e-6);
  // The first bin past the 100-sample window offset holds the first sample (starboard: 110).
  const int n = survey.sonar.bins_per_side;
  EXPECT_EQ(survey.swaths[0].waterfall(0, n + 99), 0.0f);
  EXPECT_NEAR(survey.swaths[0].waterfall(0, n + 100), 110.0f, 1e-3);
}

TEST(JsfReaderTest, PingPositionsNotAtPingTimeYieldToNavigationMessages) {
  // 60 pings whose message-80 position (58.0, 11.0) is not valid at ping time (bit 13 clear),
  // with 2091 fixes moving east 1e-5 deg of longitude per ping.
  const fs::path path = WriteTemp(test::SurveyLine(60, 200, /*dual=*/false));
  const JsfFile file = ReadJsf(path);
  const xtf::XtfFile cleared = JsfAsXtf(file);
  ASSERT_EQ(cleared.pings.size(), 60u);
  EXPECT_EQ(cleared.pings[5].sensor_y, 0.0);
  EXPECT_EQ(cleared.pings[5].sensor_x, 0.0);
  JsfReadOptions always;
  always.ping_position = JsfPingPosition::kAlways;
  EXPECT_NEAR(JsfAsXtf(file, -1, always).pings[5].sensor_y, 58.0, 1e-6);

  // The default (kAuto) conversion now takes every position from the 2091 messages: the
  // origin is the fix interpolated 0.1 s (0.4 ping) past the first one, and the track runs
  // east at 1e-5 deg x N cos(58.25 deg) pi / 180 = 0.5872 m per ping (N: the WGS84 prime
  // vertical radius of curvature, 6393675 m there).
  xtf::XtfSurveyOptions options;
  options.line_split.mode = xtf::LineSplitMode::kNone;
  xtf::XtfSurveyReport report;
  const Survey survey = xtf::SurveyFromXtf(cleared, options, &report);
  EXPECT_EQ(report.pings_navigation_from_packets, 59);  // the last ping is after the last fix
  EXPECT_NEAR(survey.origin->latitude_deg, 58.25, 1e-9);
  EXPECT_NEAR(survey.origin->longitude_deg, 11.45 + 0.4e-5, 1e-9);
  const Trajectory& nav = survey.swaths.at(0).nav;
  EXPECT_NEAR(nav[40].position_m.y() - nav[0].position_m.y(), 40 * 0.5872, 0.004);
  EXPECT_NEAR(nav[40].position_m.x() - nav[0].position_m.x(), 0.0, 1e-3);

  // A ping whose position is valid at ping time (bit 13) keeps it.
  Bytes bytes;
  for (const int channel : {0, 1}) {
    Append(&bytes, Situation(kT0 - 0.1, 58.25, 11.45));
    Append(&bytes, Sonar({.channel = channel, .samples = 10, .latitude_deg = 58.5,
                          .validity = 1 | (1 << 13) | (1 << 14)}));
  }
  EXPECT_NEAR(JsfAsXtf(ReadJsf(WriteTemp(bytes))).pings.at(0).sensor_y, 58.5, 1e-6);
}

TEST(JsfReaderTest, SurvivesTruncationGarbageAndRandomBytes) {
  Bytes good;
  for (std::uint32_t p = 0; p < 3; ++p) {
    Append(&good, Sonar({.channel = 0, .ping = p, .samples = 50}));
    Append(&good, Sonar({.channel = 1, .ping = p, .samples = 50}));
  }
  // Garbage between messages, then a truncated last message.
  Bytes bytes(good.begin(), good.begin() + good.size() / 3);
  Append(&bytes, Bytes(37, 0xAB));
  bytes.insert(bytes.end(), good.begin() + good.size() / 3, good.end() - 10);
  const JsfFile file = ReadJsf(WriteTemp(bytes));
  EXPECT_EQ(file.pings.size(), 2u);
  EXPECT_EQ(file.unpaired_messages, 1);
  EXPECT_GE(file.warnings.size(), 2u);
  // A sonar message whose sample count overruns it is skipped with a warning.
  Bytes overrun = Sonar({.channel = 0, .samples = 50});
  Put<std::uint16_t>(&overrun, 16 + 114, 60000);
  EXPECT_EQ(ReadJsf(WriteTemp(overrun)).warnings.size(), 1u);
  // Random bytes: an error or warnings, never a crash.
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    Bytes noise = good;
    for (int k = 0; k < 20; ++k) noise[rng() % noise.size()] = static_cast<std::uint8_t>(rng());
    const fs::path path = WriteTemp(noise);
    try {
      ReadJsf(path);
    } catch (const InputError&) {
    }
  }
  const std::string message =
      sss::test::InputErrorMessage([&] { ReadJsf(WriteTemp(Bytes(100, 0x55))); });
  EXPECT_NE(message.find("no JSF message"), std::string::npos) << message;
}

}  // namespace
}  // namespace sss::jsf
