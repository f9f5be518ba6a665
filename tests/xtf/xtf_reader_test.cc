#include "sss/xtf/xtf_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "sss/core/error.h"
#include "xtf_test_util.h"

namespace sss::xtf {
namespace {

using testing::Append;
using testing::ByteVector;
using testing::ChannelSpec;
using testing::Encode;
using testing::FileHeader;
using testing::OtherPacket;
using testing::PingChannelSpec;
using testing::SonarPacket;
using testing::WriteTemp;

using testing::kR2Sonic;
using testing::kScotsman;

// A file header with one port and one starboard channel of `spec`, then `packets`.
ByteVector TwoChannelFile(const ChannelSpec& spec, const std::vector<ByteVector>& packets) {
  ChannelSpec port = spec, starboard = spec;
  port.type_of_channel = 1;
  starboard.type_of_channel = 2;
  ByteVector bytes = FileHeader({port, starboard}, 2);
  for (const ByteVector& packet : packets) Append(&bytes, packet);
  return bytes;
}

// A two-channel ping whose port and starboard channels each hold `n` uint16 samples.
ByteVector Uint16Ping(std::uint32_t ping_number, int n = 4) {
  std::vector<std::uint16_t> values(n);
  for (int i = 0; i < n; ++i) values[i] = static_cast<std::uint16_t>(100 * ping_number + i);
  return SonarPacket({{0, static_cast<std::uint32_t>(n), Encode(values)},
                      {1, static_cast<std::uint32_t>(n), Encode(values)}},
                     ping_number);
}

// Index of the first sample past the transmit pulse brighter than `threshold`.
int FirstBottomReturn(const std::vector<float>& samples, float threshold) {
  constexpr int kSkipTransmitPulse = 16;
  for (int i = kSkipTransmitPulse; i < static_cast<int>(samples.size()); ++i) {
    if (samples[i] > threshold) return i;
  }
  return -1;
}

double Median(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

TEST(XtfReaderTest, ReadsRealSideScanHeaderAndPings) {
  const XtfFile file = ReadXtf(kScotsman);
  EXPECT_TRUE(file.warnings.empty()) << file.warnings.front();
  EXPECT_EQ(file.header.file_format, 0x7B);
  EXPECT_EQ(file.header.recording_program_name, "SEASCAN");
  EXPECT_EQ(file.header.sonar_name, "HDS");
  EXPECT_EQ(file.header.nav_units, 3);
  EXPECT_EQ(file.header.num_sonar_channels, 2);
  EXPECT_EQ(file.header.num_bathymetry_channels, 0);
  ASSERT_EQ(file.header.channels.size(), 2u);
  EXPECT_EQ(file.header.channels[0].type_of_channel, 1);
  EXPECT_EQ(file.header.channels[0].channel_name, "PORT");
  EXPECT_EQ(file.header.channels[1].type_of_channel, 2);
  EXPECT_EQ(file.header.channels[1].channel_name, "STARBOARD");
  EXPECT_FLOAT_EQ(file.header.channels[0].frequency_khz, 600.0f);

  ASSERT_EQ(file.pings.size(), 461u);
  EXPECT_EQ(file.packet_counts.at(0), 461);
  EXPECT_EQ(file.packet_counts.size(), 1u);
  EXPECT_EQ(file.sonar_packets_dropped, 0);
  for (const XtfSonarPing& ping : file.pings) {
    ASSERT_EQ(ping.channels.size(), 2u);
    for (const XtfPingChannel& channel : ping.channels) {
      EXPECT_EQ(channel.num_samples, 1024u);
      EXPECT_EQ(channel.samples.size(), 1024u);
      EXPECT_NEAR(channel.slant_range_m, 29.98, 0.01);
      // uint16 samples: integers in [0, 65535].
      const auto [lo, hi] = std::minmax_element(channel.samples.begin(), channel.samples.end());
      EXPECT_GE(*lo, 0.0f);
      EXPECT_LE(*hi, 65535.0f);
    }
  }
  EXPECT_EQ(file.pings[0].year, 2013);
  EXPECT_EQ(file.pings[0].month, 9);
  EXPECT_EQ(file.pings[0].day, 10);
  EXPECT_DOUBLE_EQ(file.pings[0].time_s, 1378847588.0);  // 2013-09-10 21:13:08.00 UTC

  // Ping 0 carries no navigation; the others carry the survey's position and attitude.
  EXPECT_EQ(file.pings[0].sensor_y, 0.0);
  EXPECT_EQ(file.pings[0].sensor_x, 0.0);
  std::set<std::pair<double, double>> fixes;
  for (std::size_t p = 1; p < file.pings.size(); ++p) {
    const XtfSonarPing& ping = file.pings[p];
    EXPECT_NEAR(ping.sensor_y, 48.4455, 0.002);
    EXPECT_NEAR(ping.sensor_x, -68.828, 0.002);
    EXPECT_GE(ping.sensor_heading_deg, 336.0f);
    EXPECT_LE(ping.sensor_heading_deg, 359.5f);
    EXPECT_GE(ping.sensor_depth_m, 13.95f);
    EXPECT_LE(ping.sensor_depth_m, 23.45f);
    EXPECT_GE(ping.sensor_primary_altitude_m, 2.55f);
    EXPECT_LE(ping.sensor_primary_altitude_m, 11.45f);
    EXPECT_GE(ping.time_s, file.pings[p - 1].time_s);
    fixes.insert({ping.sensor_y, ping.sensor_x});
  }
  EXPECT_EQ(fixes.size(), 219u);
  const double duration = file.pings.back().time_s - file.pings[1].time_s;
  EXPECT_NEAR(duration / 459.0, 0.11, 0.02);
}

TEST(XtfReaderTest, OrdersRealPortSamplesNearRangeFirst) {
  const XtfFile file = ReadXtf(kScotsman);
  ASSERT_EQ(file.pings.size(), 461u);
  // The transmit pulse saturates the first (nearest) sample of both sides in every ping.
  for (const XtfSonarPing& ping : file.pings) {
    EXPECT_EQ(ping.channels[0].samples.front(), 32767.0f);
    EXPECT_EQ(ping.channels[1].samples.front(), 32767.0f);
  }
  // The first bottom return follows the altitude on both sides: dark water column first.
  std::vector<double> port_error, starboard_error;
  double water = 0.0, seabed = 0.0;
  for (std::size_t p = 1; p < file.pings.size(); ++p) {
    const XtfSonarPing& ping = file.pings[p];
    const double sample_m = ping.channels[0].slant_range_m / ping.channels[0].num_samples;
    const double altitude_samples = ping.sensor_primary_altitude_m / sample_m;
    port_error.push_back(FirstBottomReturn(ping.channels[0].samples, 3000.0f) - altitude_samples);
    starboard_error.push_back(FirstBottomReturn(ping.channels[1].samples, 3000.0f) -
                              altitude_samples);
    for (const XtfPingChannel& channel : ping.channels) {
      const auto& s = channel.samples;
      water += std::accumulate(s.begin() + 16, s.begin() + int(0.8 * altitude_samples), 0.0) /
               (int(0.8 * altitude_samples) - 16);
      seabed += std::accumulate(s.begin() + int(1.2 * altitude_samples),
                                s.begin() + int(2.0 * altitude_samples), 0.0) /
                (int(2.0 * altitude_samples) - int(1.2 * altitude_samples));
    }
  }
  // Measured: median 30 samples (0.9 m) beyond the altitude on both sides; reading port far
  // range first would put it 140 samples before.
  EXPECT_NEAR(Median(port_error), 30.0, 15.0);
  EXPECT_NEAR(Median(starboard_error), 30.0, 15.0);
  const double count = 2.0 * (file.pings.size() - 1);
  EXPECT_LT(water / count, 500.0);    // measured ~190
  EXPECT_GT(seabed / count, 5000.0);  // measured ~13600
}

TEST(XtfReaderTest, CountsAndSkipsUndecodedPacketsOfRealBathymetryFile) {
  const XtfFile file = ReadXtf(kR2Sonic);
  EXPECT_TRUE(file.warnings.empty()) << file.warnings.front();
  EXPECT_EQ(file.header.num_sonar_channels, 0);
  EXPECT_EQ(file.header.num_bathymetry_channels, 1);
  ASSERT_EQ(file.header.channels.size(), 1u);
  EXPECT_EQ(file.header.channels[0].type_of_channel, 3);
  EXPECT_EQ(file.header.system_type, 202);
  EXPECT_TRUE(file.pings.empty());
  EXPECT_EQ(file.packet_counts.at(107), 1204);
  EXPECT_EQ(file.packet_counts.at(3), 1203);
  EXPECT_EQ(file.packet_counts.at(65), 923);
  EXPECT_EQ(file.packet_counts.size(), 3u);
}

TEST(XtfReaderTest, DecodesNavigationAndAttitudePacketsOfRealBathymetryFile) {
  const XtfFile file = ReadXtf(kR2Sonic);
  // Every POSRAW (107) packet is a fix; its attitude fields are 0 here, so attitude comes only
  // from the 1203 HeaderType 3 packets.
  ASSERT_EQ(file.position_fixes.size(), 1204u);
  ASSERT_EQ(file.attitude_samples.size(), 1203u);
  const XtfPositionFix& fix = file.position_fixes.front();
  EXPECT_EQ(fix.header_type, 107);
  EXPECT_NEAR(fix.y, 37.756850, 1e-6);
  EXPECT_NEAR(fix.x, -122.377451, 1e-6);
  // 2015-07-08 23:52:15.908 UTC.
  EXPECT_NEAR(fix.time_s, 1436399535.908, 1e-6);
  const XtfAttitudeSample& attitude = file.attitude_samples.front();
  EXPECT_EQ(attitude.header_type, 3);
  EXPECT_NEAR(attitude.time_s, 1436399535.908, 1e-6);
  EXPECT_NEAR(attitude.pitch_deg, -0.7049, 1e-4);
  EXPECT_NEAR(attitude.roll_deg, 0.2171, 1e-4);
  EXPECT_NEAR(attitude.heading_deg, 250.880, 1e-3);
  // Fixes run forward in time at the packet rate (~25 Hz).
  const double span = file.position_fixes.back().time_s - fix.time_s;
  EXPECT_GT(span, 30.0);
  EXPECT_LT(span, 60.0);
}

TEST(XtfReaderTest, DecodesSyntheticNavigationPackets) {
  ByteVector bytes = TwoChannelFile({}, {testing::NavigationPacket(8, 250000, 48.5, -68.5),
                                         testing::AttitudePacket(8, 500, 1.5f, -2.5f, 90.0f),
                                         OtherPacket(42, 40)});  // too short: skipped
  const XtfFile file = ReadXtf(WriteTemp(bytes));
  ASSERT_EQ(file.position_fixes.size(), 1u);
  EXPECT_EQ(file.position_fixes[0].y, 48.5);
  EXPECT_EQ(file.position_fixes[0].x, -68.5);
  EXPECT_NEAR(file.position_fixes[0].time_s, 1378847588.25, 1e-6);  // 2013-09-10 21:13:08.25
  ASSERT_EQ(file.attitude_samples.size(), 1u);
  EXPECT_NEAR(file.attitude_samples[0].time_s, 1378847588.5, 1e-6);
  EXPECT_EQ(file.attitude_samples[0].roll_deg, -2.5f);
  ASSERT_EQ(file.warnings.size(), 1u);
  EXPECT_NE(file.warnings[0].find("expected at least 58"), std::string::npos) << file.warnings[0];
}

TEST(XtfReaderTest, StopsAfterMaxPings) {
  XtfReadOptions options;
  options.max_pings = 10;
  const XtfFile file = ReadXtf(kScotsman, options);
  EXPECT_EQ(file.pings.size(), 10u);
  EXPECT_EQ(file.pings[9].ping_number - file.pings[0].ping_number, 9u);
}

struct FormatCase {
  std::string name;
  ChannelSpec spec;
  ByteVector stored;
  std::vector<float> expected;  // starboard: stored order
};

TEST(XtfReaderTest, DecodesEverySampleFormat) {
  auto spec = [](std::uint8_t format, std::uint16_t unipolar, std::uint16_t bytes) {
    ChannelSpec s;
    s.sample_format = format;
    s.unipolar = unipolar;
    s.bytes_per_sample = bytes;
    return s;
  };
  const std::vector<FormatCase> cases = {
      {"int8", spec(8, 0, 1), Encode<std::int8_t>({-5, 7, -128}), {-5, 7, -128}},
      {"uint8", spec(8, 1, 1), Encode<std::uint8_t>({200, 7, 255}), {200, 7, 255}},
      {"int16", spec(3, 0, 2), Encode<std::int16_t>({-30000, 5, 32767}), {-30000, 5, 32767}},
      {"uint16", spec(3, 1, 2), Encode<std::uint16_t>({60000, 5, 1}), {60000, 5, 1}},
      {"int32", spec(2, 0, 4), Encode<std::int32_t>({-100000, 3, 9}), {-100000, 3, 9}},
      {"uint32", spec(2, 1, 4), Encode<std::uint32_t>({3000000000u, 3, 9}), {3e9f, 3, 9}},
      {"float", spec(5, 0, 4), Encode<float>({1.5f, -2.25f, 1e-3f}), {1.5f, -2.25f, 1e-3f}},
      {"legacy_int8", spec(0, 0, 1), Encode<std::int8_t>({-1, 2, 3}), {-1, 2, 3}},
      {"legacy_uint8", spec(0, 1, 1), Encode<std::uint8_t>({255, 2, 3}), {255, 2, 3}},
      {"legacy_int16", spec(0, 0, 2), Encode<std::int16_t>({-2, 2, 3}), {-2, 2, 3}},
      {"legacy_uint16", spec(0, 1, 2), Encode<std::uint16_t>({65535, 2, 3}), {65535, 2, 3}},
      {"legacy_int32", spec(0, 0, 4), Encode<std::int32_t>({-7, 2, 3}), {-7, 2, 3}},
      {"legacy_uint32", spec(0, 1, 4), Encode<std::uint32_t>({4000000000u, 2, 3}), {4e9f, 2, 3}},
  };
  for (const FormatCase& c : cases) {
    SCOPED_TRACE(c.name);
    const XtfFile file = ReadXtf(WriteTemp(
        TwoChannelFile(c.spec, {SonarPacket({{0, 3, c.stored}, {1, 3, c.stored}})}), c.name));
    ASSERT_EQ(file.pings.size(), 1u);
    ASSERT_EQ(file.pings[0].channels.size(), 2u);
    const std::vector<float> port_expected(c.expected.rbegin(), c.expected.rend());
    EXPECT_EQ(file.pings[0].channels[0].samples, port_expected);  // port: reversed
    EXPECT_EQ(file.pings[0].channels[1].samples, c.expected);     // starboard: as stored
  }
}

TEST(XtfReaderTest, AppliesWeightOnlyWhereSet) {
  const ByteVector stored = Encode<std::uint16_t>({4, 8, 12});
  PingChannelSpec port{0, 3, stored};
  PingChannelSpec starboard{1, 3, stored};
  port.weight = 2;        // x 1/4
  starboard.weight = -1;  // x 2
  const XtfFile file = ReadXtf(
      WriteTemp(TwoChannelFile(ChannelSpec{}, {SonarPacket({port, starboard}),
                                               SonarPacket({{0, 3, stored}, {1, 3, stored}})})));
  ASSERT_EQ(file.pings.size(), 2u);
  EXPECT_EQ(file.pings[0].channels[0].weight, 2);
  EXPECT_EQ(file.pings[0].channels[0].samples, (std::vector<float>{3, 2, 1}));
  EXPECT_EQ(file.pings[0].channels[1].samples, (std::vector<float>{8, 16, 24}));
  EXPECT_EQ(file.pings[1].channels[1].samples, (std::vector<float>{4, 8, 12}));
}

TEST(XtfReaderTest, FallsBackToChanInfoReservedWhenNumSamplesIsZero) {
  ChannelSpec spec;
  spec.reserved_samples = 3;
  const ByteVector stored = Encode<std::uint16_t>({1, 2, 3});
  const XtfFile file =
      ReadXtf(WriteTemp(TwoChannelFile(spec, {SonarPacket({{0, 0, stored}, {1, 0, stored}})})));
  ASSERT_EQ(file.pings.size(), 1u);
  EXPECT_EQ(file.pings[0].channels[1].num_samples, 3u);
  EXPECT_EQ(file.pings[0].channels[1].samples, (std::vector<float>{1, 2, 3}));
}

TEST(XtfReaderTest, KeepsCompletePingsOfTruncatedFile) {
  ByteVector bytes = TwoChannelFile(ChannelSpec{}, {Uint16Ping(0), Uint16Ping(1), Uint16Ping(2)});
  const std::size_t third = bytes.size() - Uint16Ping(2).size();
  bytes.resize(third + 300);  // cut inside the third packet's first channel
  const XtfFile file = ReadXtf(WriteTemp(bytes));
  ASSERT_EQ(file.pings.size(), 2u);
  EXPECT_EQ(file.pings[1].ping_number, 1u);
  ASSERT_EQ(file.warnings.size(), 1u);
  EXPECT_NE(file.warnings[0].find("byte " + std::to_string(third)), std::string::npos)
      << file.warnings[0];
}

TEST(XtfReaderTest, ResyncsAfterGarbageBetweenPackets) {
  ByteVector bytes = TwoChannelFile(ChannelSpec{}, {Uint16Ping(0)});
  const std::size_t garbage_at = bytes.size();
  // Garbage holding a lone magic number whose claimed length does not lead to another packet.
  ByteVector garbage(37, 0x5A);
  garbage[3] = 0xCE;
  garbage[4] = 0xFA;
  Append(&bytes, garbage);
  Append(&bytes, Uint16Ping(1));
  Append(&bytes, OtherPacket(42));
  Append(&bytes, Uint16Ping(2));
  const XtfFile file = ReadXtf(WriteTemp(bytes));
  ASSERT_EQ(file.pings.size(), 3u);
  EXPECT_EQ(file.pings[1].ping_number, 1u);
  EXPECT_EQ(file.pings[1].file_offset, garbage_at + 37);
  EXPECT_EQ(file.pings[1].channels[1].samples, (std::vector<float>{100, 101, 102, 103}));
  EXPECT_EQ(file.packet_counts.at(42), 1);
  ASSERT_EQ(file.warnings.size(), 1u);
  EXPECT_NE(file.warnings[0].find("byte " + std::to_string(garbage_at)), std::string::npos);
  EXPECT_NE(file.warnings[0].find("resynced at byte " + std::to_string(garbage_at + 37)),
            std::string::npos)
      << file.warnings[0];
}

TEST(XtfReaderTest, SurvivesZeroNumBytesThisRecord) {
  ByteVector zero = OtherPacket(3);
  testing::Put<std::uint32_t>(&zero, 10, 0);
  const XtfFile file =
      ReadXtf(WriteTemp(TwoChannelFile(ChannelSpec{}, {Uint16Ping(0), zero, Uint16Ping(1)})));
  ASSERT_EQ(file.pings.size(), 2u);
  EXPECT_EQ(file.warnings.size(), 1u);
  // A zero-length record as the very last packet: a warning, then the end.
  const XtfFile last =
      ReadXtf(WriteTemp(TwoChannelFile(ChannelSpec{}, {Uint16Ping(0), zero}), "_last"));
  EXPECT_EQ(last.pings.size(), 1u);
  ASSERT_EQ(last.warnings.size(), 1u);
  EXPECT_NE(last.warnings[0].find("stopped"), std::string::npos) << last.warnings[0];
}

TEST(XtfReaderTest, SkipsPacketWhoseChannelOverrunsIt) {
  // NumSamples claims 1000 samples but the packet holds 4.
  const ByteVector stored = Encode<std::uint16_t>({1, 2, 3, 4});
  const XtfFile file = ReadXtf(WriteTemp(TwoChannelFile(
      ChannelSpec{}, {SonarPacket({{0, 4, stored}, {1, 1000, stored}}), Uint16Ping(1)})));
  ASSERT_EQ(file.pings.size(), 1u);
  EXPECT_EQ(file.pings[0].ping_number, 1u);
  EXPECT_EQ(file.sonar_packets_dropped, 1);
  EXPECT_EQ(file.packet_counts.at(0), 2);
  ASSERT_EQ(file.warnings.size(), 1u);
  EXPECT_NE(file.warnings[0].find("packet skipped"), std::string::npos);
}

TEST(XtfReaderTest, SkipsHiddenSonarDuplicates) {
  ByteVector hidden = Uint16Ping(7);
  hidden[2] = 8;
  const XtfFile file =
      ReadXtf(WriteTemp(TwoChannelFile(ChannelSpec{}, {Uint16Ping(0), hidden, Uint16Ping(1)})));
  ASSERT_EQ(file.pings.size(), 2u);
  EXPECT_EQ(file.packet_counts.at(8), 1);
  EXPECT_EQ(file.pings[1].record_index, 2);
}

TEST(XtfReaderTest, SurvivesRandomCorruptionOfRealPackets) {
  std::ifstream in(kScotsman, std::ios::binary);
  const ByteVector original((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t size = 1024 + 40 * 4480;  // header and the first 40 pings
  ASSERT_GE(original.size(), size);
  std::mt19937 random(7);
  std::uniform_int_distribution<std::size_t> offset(1024, size - 1);
  std::uniform_int_distribution<int> value(0, 255);
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE(trial);
    ByteVector bytes(original.begin(), original.begin() + size);
    for (int k = 0; k < 200; ++k) bytes[offset(random)] = static_cast<std::uint8_t>(value(random));
    const XtfFile file = ReadXtf(WriteTemp(bytes, std::to_string(trial)));
    EXPECT_LE(file.pings.size(), 40u);
    EXPECT_GE(file.pings.size(), 10u);  // 200 hits in 40 packets leave most pings readable
    for (const XtfSonarPing& ping : file.pings) {
      for (const XtfPingChannel& channel : ping.channels) {
        EXPECT_EQ(channel.samples.size(), channel.num_samples);
      }
    }
  }
}

TEST(XtfReaderTest, RejectsIbmFloatSamples) {
  ChannelSpec spec;
  spec.sample_format = 1;
  spec.bytes_per_sample = 4;
  const ByteVector stored = Encode<std::uint32_t>({0x41100000u});
  const auto path =
      WriteTemp(TwoChannelFile(spec, {SonarPacket({{0, 1, stored}, {1, 1, stored}})}));
  try {
    ReadXtf(path);
    FAIL() << "IBM float samples were accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), path.string());
    EXPECT_NE(std::string(error.what()).find("IBM float"), std::string::npos) << error.what();
  }
}

TEST(XtfReaderTest, ReadsHeaderWithMoreThanSixChannels) {
  // 7 sonar channels and 1 bathymetry channel: 8 x 128 bytes of ChanInfo need a 2048-byte header.
  std::vector<ChannelSpec> channels(8);
  for (int i = 0; i < 8; ++i) channels[i].frequency_khz = 100.0f * (i + 1);
  channels[6].type_of_channel = 2;
  channels[6].sample_format = 8;
  channels[6].unipolar = 0;
  channels[7].type_of_channel = 3;
  ByteVector bytes = FileHeader(channels, 7);
  ASSERT_EQ(bytes.size(), 2048u);
  Append(&bytes, SonarPacket({{6, 3, Encode<std::int8_t>({-1, -2, -3})}}));
  const XtfFile file = ReadXtf(WriteTemp(bytes));
  EXPECT_TRUE(file.warnings.empty()) << file.warnings.front();
  EXPECT_EQ(file.header.size_bytes, 2048u);
  ASSERT_EQ(file.header.channels.size(), 8u);
  EXPECT_FLOAT_EQ(file.header.channels[7].frequency_khz, 800.0f);
  EXPECT_EQ(file.header.channels[7].type_of_channel, 3);
  ASSERT_EQ(file.pings.size(), 1u);
  EXPECT_EQ(file.pings[0].channels[0].samples, (std::vector<float>{-1, -2, -3}));
}

TEST(XtfReaderTest, RejectsUnusableFiles) {
  auto expect_error = [](const std::filesystem::path& path, const std::string& where,
                         const std::string& text) {
    try {
      ReadXtf(path);
      FAIL() << path << " was accepted";
    } catch (const InputError& error) {
      EXPECT_EQ(error.where(), where) << error.what();
      EXPECT_NE(std::string(error.what()).find(text), std::string::npos) << error.what();
    }
  };
  expect_error("/nonexistent/missing.xtf", "", "no such file");
  expect_error(WriteTemp(ByteVector(500, 0x7B), "_short"), "file header", "1024-byte header");
  ByteVector bad = TwoChannelFile(ChannelSpec{}, {Uint16Ping(0)});
  bad[0] = 0x7A;
  expect_error(WriteTemp(bad, "_format"), "file header", "expected 0x7B");
}

}  // namespace
}  // namespace sss::xtf
