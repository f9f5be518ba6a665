#pragma once
// A small JSF writer for the tests, from the tables of shared/formats/JSF.md (no real JSF file
// with a clear licence is available to the project). Used by jsf_reader_test.cc and by the
// write_test_jsf program that makes the CLI tests' fixture at test time.

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <vector>

namespace sss::jsf::test {

using Bytes = std::vector<std::uint8_t>;

template <typename T>
void Put(Bytes* b, std::size_t offset, T value) {
  if (b->size() < offset + sizeof(T)) b->resize(offset + sizeof(T));
  std::memcpy(b->data() + offset, &value, sizeof(T));
}

void Append(Bytes* a, const Bytes& b);

// A message: 16-byte header + `body`.
Bytes Message(int type, int subsystem, int channel, const Bytes& body);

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
  std::uint16_t validity = 1 | (1 << 14);  // bit 14: sound speed valid
  // Adds a deterministic pseudo-random texture of 0..255 to the envelope ramp.
  bool textured = false;
};

// A message 80 at kT0 + ping / 4 s whose sample i is 100 + i + 10 * channel (envelope, plus the
// texture when asked) or the I/Q pair (3 k, -4 k) with k = i + 1 (magnitude 5 k). Heading 90 deg,
// pitch ~1 deg, roll ~-2 deg, 4 kn, depth 12.5 m, altitude 8.25 m, 1480 m/s, 20 us interval.
Bytes Sonar(const SonarSpec& s);

// A 2091 situation message at `time_s` at lat/lon.
Bytes Situation(double time_s, double latitude_deg, double longitude_deg);

// A straight line east at 58.25 N: per ping a 2091 fix 0.1 s before it (longitude 11.45 +
// 1e-5 deg per ping, 0.5872 m), then port and starboard of subsystem 20 (`samples` samples) and,
// when `dual`, of subsystem 21 (samples / 2). The pings' own positions are 58.0 N, 11.0 E, not
// valid at ping time (validity bit 13 clear).
Bytes SurveyLine(int pings, int samples, bool dual);

void WriteBytes(const std::filesystem::path& path, const Bytes& bytes);

}  // namespace sss::jsf::test
