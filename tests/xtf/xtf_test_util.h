#pragma once
// Builds small synthetic XTF files byte by byte for the reader and waterfall tests. Offsets are
// those of the XTF Rev. 41 layout; every field is written little-endian at an explicit offset.

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace sss::xtf::testing {

// The real files in tests/data/real (see its README).
inline const std::filesystem::path kScotsman =
    std::filesystem::path(SSS_TEST_DATA_DIR) / "real/opensidescan/scotsman-iver2.xtf";
inline const std::filesystem::path kR2Sonic =
    std::filesystem::path(SSS_TEST_DATA_DIR) / "real/mbes-lib/r2sonic-qinsy-bathy.xtf";

using ByteVector = std::vector<std::uint8_t>;

template <typename T>
void Put(ByteVector* bytes, std::size_t offset, T value) {
  if (bytes->size() < offset + sizeof(T)) bytes->resize(offset + sizeof(T));
  std::memcpy(bytes->data() + offset, &value, sizeof(T));
}

// Little-endian bytes of `values`.
template <typename T>
ByteVector Encode(const std::vector<T>& values) {
  ByteVector bytes(values.size() * sizeof(T));
  if (!values.empty()) std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

// One ChanInfo entry of the file header.
struct ChannelSpec {
  std::uint8_t type_of_channel = 1;  // 1 port, 2 starboard, 3 bathymetry
  std::uint16_t unipolar = 1;
  std::uint16_t bytes_per_sample = 2;
  std::uint8_t sample_format = 0;
  std::uint32_t reserved_samples = 0;
  float frequency_khz = 400.0f;
};

// A file header with `channels` (sonar then bathymetry), sized as the format requires.
inline ByteVector FileHeader(const std::vector<ChannelSpec>& channels, int num_sonar,
                             std::uint8_t file_format = 0x7B) {
  const int extra_channels = static_cast<int>(channels.size()) - 6;
  const std::size_t size =
      1024 + (extra_channels > 0 ? (extra_channels * 128 + 1023) / 1024 * 1024 : 0);
  ByteVector bytes(size, 0);
  Put<std::uint8_t>(&bytes, 0, file_format);
  Put<std::uint8_t>(&bytes, 1, 1);
  std::memcpy(bytes.data() + 2, "SYNTH", 5);
  Put<std::uint16_t>(&bytes, 164, 3);
  Put<std::uint16_t>(&bytes, 166, static_cast<std::uint16_t>(num_sonar));
  Put<std::uint16_t>(&bytes, 168, static_cast<std::uint16_t>(channels.size() - num_sonar));
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const std::size_t base = 256 + 128 * i;
    Put<std::uint8_t>(&bytes, base + 0, channels[i].type_of_channel);
    Put<std::uint16_t>(&bytes, base + 4, channels[i].unipolar);
    Put<std::uint16_t>(&bytes, base + 6, channels[i].bytes_per_sample);
    Put<std::uint32_t>(&bytes, base + 8, channels[i].reserved_samples);
    Put<float>(&bytes, base + 32, channels[i].frequency_khz);
    Put<std::uint8_t>(&bytes, base + 74, channels[i].sample_format);
  }
  return bytes;
}

// One channel of a synthetic ping: `samples` are the raw stored bytes.
struct PingChannelSpec {
  std::uint16_t channel_number = 0;
  std::uint32_t num_samples = 0;
  ByteVector samples;
  float slant_range_m = 8.0f;
  std::int16_t weight = 0;
};

// A HeaderType 0 packet (2013-09-10 21:13:08.00, ping `ping_number`), padded to 64 bytes.
inline ByteVector SonarPacket(const std::vector<PingChannelSpec>& channels,
                              std::uint32_t ping_number = 0) {
  ByteVector bytes(256, 0);
  Put<std::uint16_t>(&bytes, 0, 0xFACE);
  Put<std::uint8_t>(&bytes, 2, 0);
  Put<std::uint16_t>(&bytes, 4, static_cast<std::uint16_t>(channels.size()));
  Put<std::uint16_t>(&bytes, 14, 2013);
  const std::uint8_t time[] = {9, 10, 21, 13, 8, 0};
  std::memcpy(bytes.data() + 16, time, sizeof(time));
  Put<std::uint32_t>(&bytes, 28, ping_number);
  Put<float>(&bytes, 32, 750.0f);
  Put<double>(&bytes, 160, 48.4455);
  Put<double>(&bytes, 168, -68.828);
  Put<float>(&bytes, 196, 5.0f);
  Put<float>(&bytes, 212, 345.0f);
  for (const PingChannelSpec& channel : channels) {
    const std::size_t base = bytes.size();
    bytes.resize(base + 64, 0);
    Put<std::uint16_t>(&bytes, base + 0, channel.channel_number);
    Put<float>(&bytes, base + 4, channel.slant_range_m);
    Put<float>(&bytes, base + 16, channel.slant_range_m / 750.0f);
    Put<std::uint32_t>(&bytes, base + 42, channel.num_samples);
    Put<std::int16_t>(&bytes, base + 58, channel.weight);
    bytes.insert(bytes.end(), channel.samples.begin(), channel.samples.end());
  }
  bytes.resize((bytes.size() + 63) / 64 * 64, 0);
  Put<std::uint32_t>(&bytes, 10, static_cast<std::uint32_t>(bytes.size()));
  return bytes;
}

// A packet of a type the reader does not decode, `size` bytes long.
inline ByteVector OtherPacket(std::uint8_t header_type, std::uint32_t size = 64) {
  ByteVector bytes(size, 0);
  Put<std::uint16_t>(&bytes, 0, 0xFACE);
  Put<std::uint8_t>(&bytes, 2, header_type);
  Put<std::uint32_t>(&bytes, 10, size);
  return bytes;
}

// A HeaderType 42 navigation packet at 2013-09-10 21:13:SS plus `microseconds`.
inline ByteVector NavigationPacket(std::uint8_t second, std::uint32_t microseconds, double y,
                                   double x) {
  ByteVector bytes(64, 0);
  Put<std::uint16_t>(&bytes, 0, 0xFACE);
  Put<std::uint8_t>(&bytes, 2, 42);
  Put<std::uint32_t>(&bytes, 10, 64);
  Put<std::uint16_t>(&bytes, 14, 2013);
  const std::uint8_t time[] = {9, 10, 21, 13, second};
  std::memcpy(bytes.data() + 16, time, sizeof(time));
  Put<std::uint32_t>(&bytes, 21, microseconds);
  Put<double>(&bytes, 33, y);
  Put<double>(&bytes, 41, x);
  return bytes;
}

// A HeaderType 3 attitude packet at 2013-09-10 21:13:SS plus `milliseconds`.
inline ByteVector AttitudePacket(std::uint8_t second, std::uint16_t milliseconds, float pitch_deg,
                                 float roll_deg, float heading_deg) {
  ByteVector bytes(64, 0);
  Put<std::uint16_t>(&bytes, 0, 0xFACE);
  Put<std::uint8_t>(&bytes, 2, 3);
  Put<std::uint32_t>(&bytes, 10, 64);
  Put<float>(&bytes, 30, pitch_deg);
  Put<float>(&bytes, 34, roll_deg);
  Put<float>(&bytes, 50, heading_deg);
  Put<std::uint16_t>(&bytes, 54, 2013);
  const std::uint8_t time[] = {9, 10, 21, 13, second};
  std::memcpy(bytes.data() + 56, time, sizeof(time));
  Put<std::uint16_t>(&bytes, 61, milliseconds);
  return bytes;
}

inline void Append(ByteVector* bytes, const ByteVector& more) {
  bytes->insert(bytes->end(), more.begin(), more.end());
}

// Writes `bytes` to a file named after the running test in the temp directory.
inline std::filesystem::path WriteTemp(const ByteVector& bytes, const std::string& suffix = "") {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("sss_xtf_" + std::string(info->test_suite_name()) + "_" + info->name() + suffix + ".xtf");
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  return path;
}

}  // namespace sss::xtf::testing
