#include "jsf/jsf_test_writer.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace sss::jsf::test {

void Append(Bytes* a, const Bytes& b) { a->insert(a->end(), b.begin(), b.end()); }

// A message: 16-byte header + `body`.
Bytes Message(int type, int subsystem, int channel, const Bytes& body) {
  Bytes m(16 + body.size(), 0);
  for (std::size_t i = 0; i < body.size(); ++i) m[16 + i] = body[i];
  Put<std::uint16_t>(&m, 0, 0x1601);
  Put<std::uint8_t>(&m, 2, 11);
  Put<std::uint16_t>(&m, 4, static_cast<std::uint16_t>(type));
  Put<std::uint8_t>(&m, 6, 2);
  Put<std::uint8_t>(&m, 7, static_cast<std::uint8_t>(subsystem));
  Put<std::uint8_t>(&m, 8, static_cast<std::uint8_t>(channel));
  Put<std::int32_t>(&m, 12, static_cast<std::int32_t>(body.size()));
  return m;
}

// A message 80 at kT0 + ping / 4 s whose sample i is 100 + i + 10 * channel (envelope, plus the
// texture when asked) or the I/Q pair (3 k, -4 k) with k = i + 1 (magnitude 5 k). Heading 90 deg,
// pitch ~1 deg, roll ~-2 deg, 4 kn, depth 12.5 m, altitude 8.25 m, 1480 m/s, 20 us interval.
Bytes Sonar(const SonarSpec& s) {
  const int bytes_per_sample = s.format == 0 ? 2 : 4;
  Bytes body(240 + s.samples * bytes_per_sample, 0);
  const std::uint32_t ms = (s.ping % 4) * 250;
  Put<std::int32_t>(&body, 0, kT0 + static_cast<std::int32_t>(s.ping / 4));
  Put<std::uint32_t>(&body, 4, s.starting_depth);
  Put<std::uint32_t>(&body, 8, s.ping);
  Put<std::uint16_t>(&body, 16, static_cast<std::uint16_t>(((s.samples >> 16) & 0xF) << 8));
  Put<std::uint16_t>(&body, 30, s.validity);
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
      std::uint32_t value = 100 + i + 10 * s.channel;
      if (s.textured) {
        std::uint32_t h = (s.ping * 2654435761u) ^ (static_cast<std::uint32_t>(i) * 40503u);
        h ^= h >> 13;
        value += (h * 2246822519u) >> 24;
      }
      Put<std::uint16_t>(&body, 240 + 2 * i, static_cast<std::uint16_t>(value));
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

// A straight line east at 58.25 N: per ping a 2091 fix 0.1 s before it (longitude 11.45 +
// 1e-5 deg per ping, ~0.586 m), then port and starboard of subsystem 20 and, when `dual`, of
// subsystem 21. The pings' own positions are 58.0 N, 11.0 E (not at ping time: bit 13 clear).
Bytes SurveyLine(int pings, int samples, bool dual) {
  Bytes bytes;
  for (int p = 0; p < pings; ++p) {
    const auto ping = static_cast<std::uint32_t>(p);
    Append(&bytes, Situation(kT0 + p / 4.0 - 0.1, 58.25, 11.45 + 1e-5 * p));
    for (const int subsystem : dual ? std::vector<int>{20, 21} : std::vector<int>{20}) {
      for (const int channel : {0, 1}) {
        Append(&bytes, Sonar({.subsystem = subsystem,
                              .channel = channel,
                              .ping = ping,
                              .samples = subsystem == 20 ? samples : samples / 2,
                              .latitude_deg = 58.0,
                              .longitude_deg = 11.0,
                              .textured = true}));
      }
    }
  }
  return bytes;
}

void WriteBytes(const std::filesystem::path& path, const Bytes& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

}  // namespace sss::jsf::test
