#include "sss/xtf/xtf_writer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <numbers>
#include <stdexcept>

#include "sss/core/error.h"
#include "sss/core/pose.h"
#include "sss/geo/local_frame.h"
#include "sss/io/atomic_file.h"
#include "sss/xtf/civil_time.h"
#include "sss/xtf/xtf_reader.h"

namespace sss::xtf {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the XTF writer assumes a little-endian host");

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kMpsToKnots = 3600.0 / 1852.0;
constexpr double kYear2020 = 1577836800.0;  // 2020-01-01T00:00:00Z
constexpr std::size_t kFileHeaderBytes = 1024;
constexpr std::size_t kPingHeaderBytes = 256;
constexpr std::size_t kChannelHeaderBytes = 64;
// Byte offsets of the navigation fields in the sonar ping header.
constexpr std::size_t kSensorY = 160;
constexpr std::size_t kSensorX = 168;
constexpr std::size_t kSensorDepth = 192;
constexpr std::size_t kSensorPitch = 204;
constexpr std::size_t kSensorRoll = 208;
constexpr std::size_t kSensorHeading = 212;

using Bytes = std::vector<std::uint8_t>;

template <typename T>
void Put(Bytes* bytes, std::size_t offset, T value) {
  std::memcpy(bytes->data() + offset, &value, sizeof(T));
}

void PutString(Bytes* bytes, std::size_t offset, std::size_t size, const std::string& text) {
  std::memcpy(bytes->data() + offset, text.data(), std::min(size, text.size()));  // NUL optional
}

// Writes the ping timestamp fields (offsets 14..23) for UNIX time `time_s`, rounded to 10 ms.
void PutTime(Bytes* packet, double time_s) {
  const auto hundredths = static_cast<std::int64_t>(std::llround(time_s * 100.0));
  const std::int64_t seconds = hundredths / 100;
  const std::int64_t days = seconds / 86400;
  const int second_of_day = static_cast<int>(seconds - days * 86400);
  int year = 0, month = 0, day = 0;
  CivilFromDays(days, &year, &month, &day);
  const std::int64_t january_first = DaysFromCivil(year, 1, 1);
  Put<std::uint16_t>(packet, 14, static_cast<std::uint16_t>(year));
  Put<std::uint8_t>(packet, 16, static_cast<std::uint8_t>(month));
  Put<std::uint8_t>(packet, 17, static_cast<std::uint8_t>(day));
  Put<std::uint8_t>(packet, 18, static_cast<std::uint8_t>(second_of_day / 3600));
  Put<std::uint8_t>(packet, 19, static_cast<std::uint8_t>(second_of_day / 60 % 60));
  Put<std::uint8_t>(packet, 20, static_cast<std::uint8_t>(second_of_day % 60));
  Put<std::uint8_t>(packet, 21, static_cast<std::uint8_t>(hundredths % 100));
  Put<std::uint16_t>(packet, 22, static_cast<std::uint16_t>(days - january_first + 1));
}

double HeadingDeg(double yaw_rad) {
  const double deg = std::fmod(yaw_rad * kRadToDeg, 360.0);
  return deg < 0.0 ? deg + 360.0 : deg;
}

Bytes FileHeader(const Survey& survey) {
  Bytes h(kFileHeaderBytes, 0);
  Put<std::uint8_t>(&h, 0, 0x7B);
  Put<std::uint8_t>(&h, 1, 1);
  PutString(&h, 2, 8, "sss-slam");
  PutString(&h, 10, 8, "0.1.0");
  PutString(&h, 18, 16, survey.sonar.model);
  PutString(&h, 36, 64, "written by sss-slam from survey " + survey.name);
  Put<std::uint16_t>(&h, 164, 3);  // NavUnits: degrees
  Put<std::uint16_t>(&h, 166, 2);  // sonar channels
  const char* names[] = {"PORT", "STARBOARD"};
  for (int c = 0; c < 2; ++c) {
    const std::size_t base = 256 + 128 * c;
    Put<std::uint8_t>(&h, base + 0, static_cast<std::uint8_t>(c + 1));  // 1 port, 2 starboard
    Put<std::uint16_t>(&h, base + 2, 1);                                // slant range
    Put<std::uint16_t>(&h, base + 4, 0);                                // signed (float)
    Put<std::uint16_t>(&h, base + 6, 4);
    PutString(&h, base + 12, 16, names[c]);
    Put<float>(&h, base + 28, 1.0f);
    Put<float>(&h, base + 32, static_cast<float>(survey.sonar.frequency_hz / 1e3));
    Put<float>(&h, base + 36,
               static_cast<float>(survey.sonar.horizontal_beam_width_rad * kRadToDeg));
    Put<float>(&h, base + 40, static_cast<float>(survey.sonar.depression_angle_rad * kRadToDeg));
    Put<float>(&h, base + 44, static_cast<float>(survey.sonar.vertical_beam_width_rad * kRadToDeg));
    Put<std::uint8_t>(&h, base + 74, 5);  // IEEE float
  }
  return h;
}

Bytes SonarPacket(const Survey& survey, const PingNav& nav, const cv::Mat_<float>& waterfall,
                  int row, std::uint32_t ping_number, double epoch_s,
                  const geo::LocalFrame& frame) {
  const int n = survey.sonar.bins_per_side;
  const std::size_t channel_bytes = kChannelHeaderBytes + 4 * static_cast<std::size_t>(n);
  const std::size_t size = (kPingHeaderBytes + 2 * channel_bytes + 63) / 64 * 64;
  Bytes p(size, 0);
  Put<std::uint16_t>(&p, 0, 0xFACE);
  Put<std::uint8_t>(&p, 2, 0);
  Put<std::uint16_t>(&p, 4, 2);
  Put<std::uint32_t>(&p, 10, static_cast<std::uint32_t>(size));
  PutTime(&p, nav.time_s + epoch_s);
  Put<std::uint32_t>(&p, 28, ping_number);
  const float half_speed = static_cast<float>(survey.sonar.sound_speed_mps / 2.0);
  Put<float>(&p, 32, half_speed);
  Put<float>(&p, 72, static_cast<float>(survey.sonar.sound_speed_mps));
  const GeodeticOrigin geodetic = frame.ToGeodetic({nav.position_m.x(), nav.position_m.y(), 0.0});
  Put<double>(&p, 128, geodetic.latitude_deg);  // ship = sensor: no layback
  Put<double>(&p, 136, geodetic.longitude_deg);
  Put<float>(&p, 152, static_cast<float>(nav.speed_mps * kMpsToKnots));
  Put<double>(&p, kSensorY, geodetic.latitude_deg);
  Put<double>(&p, kSensorX, geodetic.longitude_deg);
  Put<float>(&p, kSensorDepth, static_cast<float>(nav.position_m.z() - frame.origin().height_m));
  Put<float>(&p, 196, static_cast<float>(nav.altitude_m));
  Put<float>(&p, kSensorPitch, static_cast<float>(nav.rpy_rad.y() * kRadToDeg));
  Put<float>(&p, kSensorRoll, static_cast<float>(nav.rpy_rad.x() * kRadToDeg));
  Put<float>(&p, kSensorHeading, static_cast<float>(HeadingDeg(nav.rpy_rad.z())));
  for (int c = 0; c < 2; ++c) {
    const std::size_t base = kPingHeaderBytes + c * channel_bytes;
    Put<std::uint16_t>(&p, base + 0, static_cast<std::uint16_t>(c));
    Put<float>(&p, base + 4, static_cast<float>(survey.sonar.max_range_m));
    Put<float>(&p, base + 16, static_cast<float>(survey.sonar.max_range_m / half_speed));
    Put<float>(&p, base + 20, static_cast<float>(1.0 / survey.sonar.ping_rate_hz));
    Put<std::uint16_t>(&p, base + 26,
                       static_cast<std::uint16_t>(std::lround(survey.sonar.frequency_hz / 1e3)));
    Put<std::uint32_t>(&p, base + 42, static_cast<std::uint32_t>(n));
    // Port is stored far range first, which is the waterfall's column order; starboard near
    // range first, also the column order.
    std::memcpy(p.data() + base + kChannelHeaderBytes, &waterfall(row, c * n), 4 * n);
  }
  return p;
}

// The navigation fields of one ping header.
struct NavFields {
  double latitude_deg;
  double longitude_deg;
  float depth_m;
  float pitch_deg;
  float roll_deg;
  float heading_deg;
};

// The trajectory pose at `time_s` when a swath's span contains it.
std::optional<PingNav> PoseAt(const std::vector<Trajectory>& trajectories, double time_s) {
  for (const Trajectory& nav : trajectories) {
    if (nav.empty() || time_s < nav.front().time_s || time_s > nav.back().time_s) continue;
    const auto next = std::lower_bound(nav.begin(), nav.end(), time_s,
                                       [](const PingNav& p, double t) { return p.time_s < t; });
    if (next->time_s == time_s || next == nav.begin()) return *next;
    const PingNav& a = *(next - 1);
    const PingNav& b = *next;
    const double t = (time_s - a.time_s) / (b.time_s - a.time_s);
    PingNav out = a;
    out.time_s = time_s;
    out.position_m = a.position_m + t * (b.position_m - a.position_m);
    for (int k = 0; k < 3; ++k) {
      out.rpy_rad[k] = a.rpy_rad[k] + t * WrapAngle(b.rpy_rad[k] - a.rpy_rad[k]);
    }
    return out;
  }
  return std::nullopt;
}

}  // namespace

std::string XtfWriteOptions::Check() const {
  if (epoch_of_time_zero_s && !std::isfinite(*epoch_of_time_zero_s)) {
    return "epoch_of_time_zero_s must be finite";
  }
  return "";
}

void WriteXtf(const Survey& survey, const std::filesystem::path& path,
              const XtfWriteOptions& options) {
  if (const std::string problem = options.Check(); !problem.empty()) {
    throw std::invalid_argument("XtfWriteOptions: " + problem);
  }
  if (!survey.origin) throw std::invalid_argument("WriteXtf: the survey has no geodetic origin");
  if (survey.NumPings() == 0) throw std::invalid_argument("WriteXtf: the survey has no pings");
  const double first_time = survey.swaths.front().nav.front().time_s;
  const double epoch_s = options.epoch_of_time_zero_s.value_or(first_time > 1e9 ? 0.0 : kYear2020);
  const geo::LocalFrame frame(*survey.origin);
  io::WriteFileAtomicallyWith(path, [&](const std::filesystem::path& temp) {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    const Bytes header = FileHeader(survey);
    out.write(reinterpret_cast<const char*>(header.data()), header.size());
    std::uint32_t ping_number = 0;
    for (const Swath& swath : survey.swaths) {
      if (swath.waterfall.cols != survey.sonar.NumColumns() ||
          swath.waterfall.rows != swath.NumPings()) {
        throw std::invalid_argument("WriteXtf: swath '" + swath.name +
                                    "' waterfall size does not match its pings and the sonar");
      }
      for (int r = 0; r < swath.NumPings(); ++r) {
        const Bytes packet =
            SonarPacket(survey, swath.nav[r], swath.waterfall, r, ping_number++, epoch_s, frame);
        out.write(reinterpret_cast<const char*>(packet.data()), packet.size());
      }
    }
    out.flush();
    return static_cast<bool>(out);
  });
}

XtfNavigationExportReport WriteXtfWithNavigation(const std::filesystem::path& source,
                                                 const std::filesystem::path& destination,
                                                 const std::vector<Trajectory>& trajectories,
                                                 const GeodeticOrigin& origin) {
  // Only the headers are needed: the reader still decodes samples, which also validates them.
  const XtfFile file = ReadXtf(source);
  if (file.header.nav_units != 3) {
    throw InputError(source.string(), "file header",
                     "NavUnits " + std::to_string(file.header.nav_units) +
                         ": expected 3 (latitude/longitude) to write corrected navigation");
  }
  XtfNavigationExportReport report;
  report.warnings = file.warnings;
  report.pings_in_file = static_cast<int>(file.pings.size());
  const geo::LocalFrame frame(origin);
  std::map<std::uint64_t, NavFields> patches;  // ping packet offset -> new fields
  for (const XtfSonarPing& ping : file.pings) {
    const std::optional<PingNav> pose = PoseAt(trajectories, ping.time_s);
    if (!pose) {
      ++report.pings_unchanged;
      continue;
    }
    const GeodeticOrigin geodetic =
        frame.ToGeodetic({pose->position_m.x(), pose->position_m.y(), 0.0});
    patches[ping.file_offset] = {geodetic.latitude_deg,
                                 geodetic.longitude_deg,
                                 static_cast<float>(pose->position_m.z() - origin.height_m),
                                 static_cast<float>(pose->rpy_rad.y() * kRadToDeg),
                                 static_cast<float>(pose->rpy_rad.x() * kRadToDeg),
                                 static_cast<float>(HeadingDeg(pose->rpy_rad.z()))};
    ++report.pings_updated;
  }

  io::WriteFileAtomicallyWith(destination, [&](const std::filesystem::path& temp) {
    std::ifstream in(source, std::ios::binary);
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!in || !out) return false;
    // Copy in chunks that end at each patched ping header, then patch that header.
    Bytes buffer(1 << 20);
    std::uint64_t position = 0;
    auto copy_until = [&](std::uint64_t end) {
      while (position < end) {
        const std::size_t count =
            static_cast<std::size_t>(std::min<std::uint64_t>(buffer.size(), end - position));
        in.read(reinterpret_cast<char*>(buffer.data()), static_cast<std::streamsize>(count));
        if (static_cast<std::size_t>(in.gcount()) != count) return false;
        out.write(reinterpret_cast<const char*>(buffer.data()),
                  static_cast<std::streamsize>(count));
        position += count;
      }
      return true;
    };
    for (const auto& [offset, fields] : patches) {
      if (!copy_until(offset)) return false;
      Bytes header(kPingHeaderBytes);
      in.read(reinterpret_cast<char*>(header.data()), kPingHeaderBytes);
      if (static_cast<std::size_t>(in.gcount()) != kPingHeaderBytes) return false;
      Put<double>(&header, kSensorY, fields.latitude_deg);
      Put<double>(&header, kSensorX, fields.longitude_deg);
      Put<float>(&header, kSensorDepth, fields.depth_m);
      Put<float>(&header, kSensorPitch, fields.pitch_deg);
      Put<float>(&header, kSensorRoll, fields.roll_deg);
      Put<float>(&header, kSensorHeading, fields.heading_deg);
      out.write(reinterpret_cast<const char*>(header.data()), kPingHeaderBytes);
      position += kPingHeaderBytes;
    }
    if (!copy_until(std::filesystem::file_size(source))) return false;
    out.flush();
    return static_cast<bool>(out);
  });
  return report;
}

}  // namespace sss::xtf
