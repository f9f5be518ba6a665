// The JSF reader against files written here from the tables of shared/formats/JSF.md: no real
// JSF file with a clear licence is available to the project.
#include "sss/jsf/jsf_reader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "common/input_error.h"
#include "sss/xtf/xtf_survey.h"

namespace sss::jsf {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

template <typename T>
void Put(Bytes* b, std::size_t offset, T value) {
  if (b->size() < offset + sizeof(T)) b->resize(offset + sizeof(T));
  std::memcpy(b->data() + offset, &value, sizeof(T));
}

// A message: 16-byte header + `body`.
Bytes Message(int type, int subsystem, int channel, const Bytes& body) {
  Bytes m(16, 0);
  Put<std::uint16_t>(&m, 0, 0x1601);
  Put<std::uint8_t>(&m, 2, 11);
  Put<std::uint16_t>(&m, 4, static_cast<std::uint16_t>(type));
  Put<std::uint8_t>(&m, 6, 2);
  Put<std::uint8_t>(&m, 7, static_cast<std::uint8_t>(subsystem));
  Put<std::uint8_t>(&m, 8, static_cast<std::uint8_t>(channel));
  Put<std::int32_t>(&m, 12, static_cast<std::int32_t>(body.size()));
  m.insert(m.end(), body.begin(), body.end());
  return m;
}

constexpr std::int32_t kT0 = 1700000000;  // 2023-11-14 22:13:20 UTC

struct SonarSpec {
  int subsystem = 20;
  int channel = 0;
  std::uint32_t ping = 0;
  int samples = 1000;
  std::int16_t format = 0;
  std::int16_t weight = 0;
  std::uint32_t starting_depth = 0;
  double latitude_deg = 58.25;
  double longitude_deg = 11.45;
};

// A message 80 at kT0 + ping / 4 s whose sample i is 100 + i + 10 * channel (envelope) or the
// I/Q pair (3 k, 4 k) with k = i + 1 (magnitude 5 k).
Bytes Sonar(const SonarSpec& s) {
  const int bytes_per_sample = s.format == 0 ? 2 : 4;
  Bytes body(240 + s.samples * bytes_per_sample, 0);
  const std::uint32_t ms = (s.ping % 4) * 250;
  Put<std::int32_t>(&body, 0, kT0 + static_cast<std::int32_t>(s.ping / 4));
  Put<std::uint32_t>(&body, 4, s.starting_depth);
  Put<std::uint32_t>(&body, 8, s.ping);
  Put<std::uint16_t>(&body, 16, static_cast<std::uint16_t>(((s.samples >> 16) & 0xF) << 8));
  Put<std::uint16_t>(&body, 30, static_cast<std::uint16_t>(1 | (1 << 14)));
  Put<std::int16_t>(&body, 34, s.format);
  Put<std::int32_t>(&body, 80, static_cast<std::int32_t>(std::lround(s.longitude_deg * 600000)));
  Put<std::int32_t>(&body, 84, static_cast<std::int32_t>(std::lround(s.latitude_deg * 600000)));
  Put<std::int16_t>(&body, 88, 2);
  Put<std::uint16_t>(&body, 114, static_cast<std::uint16_t>(s.samples & 0xFFFF));
  Put<std::uint32_t>(&body, 116, 20000);  // 20 us
  Put<std::int32_t>(&body, 136, 12500);   // 12.5 m
  Put<std::int32_t>(&body, 144, 8250);    // 8.25 m
  Put<float>(&body, 148, 1480.0f);
  Put<std::int16_t>(&body, 168, s.weight);
  Put<std::uint16_t>(&body, 172, 9000);                            // 90 deg
  Put<std::int16_t>(&body, 174, static_cast<std::int16_t>(182));   // ~1 deg
  Put<std::int16_t>(&body, 176, static_cast<std::int16_t>(-364));  // ~-2 deg
  Put<std::int16_t>(&body, 194, 40);                               // 4 kn
  Put<std::uint32_t>(&body, 200, 80000000 + ms);
  Put<std::uint16_t>(&body, 220, 1);
  for (int i = 0; i < s.samples; ++i) {
    if (s.format == 0) {
      Put<std::uint16_t>(&body, 240 + 2 * i, static_cast<std::uint16_t>(100 + i + 10 * s.channel));
    } else {
      Put<std::int16_t>(&body, 240 + 4 * i, static_cast<std::int16_t>(3 * (i + 1)));
      Put<std::int16_t>(&body, 242 + 4 * i, static_cast<std::int16_t>(-4 * (i + 1)));
    }
  }
  return Message(80, s.subsystem, s.channel, body);
}

// A 2091 situation message at `time_s` at lat/lon.
Bytes Situation(double time_s, double latitude_deg, double longitude_deg) {
  Bytes body(84, 0);
  Put<std::uint64_t>(&body, 20, static_cast<std::uint64_t>(std::llround(time_s * 1e7)));
  Put<double>(&body, 28, latitude_deg);
  Put<double>(&body, 36, longitude_deg);
  return Message(2091, 0, 0, body);
}

void Append(Bytes* a, const Bytes& b) { a->insert(a->end(), b.begin(), b.end()); }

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
