#include "sss/jsf/jsf_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

#include "sss/core/error.h"

namespace sss::jsf {
namespace {

static_assert(std::endian::native == std::endian::little,
              "the JSF reader assumes a little-endian host");

constexpr std::uint16_t kMarker = 0x1601;
constexpr std::uint64_t kHeaderBytes = 16;
constexpr std::uint64_t kSonarHeaderBytes = 240;
constexpr int kSonarData = 80;
constexpr int kPitchRoll = 2020;
constexpr int kSituation = 2091;
constexpr int kPosition = 3004;
constexpr int kCoordinateMinutes = 2;  // minutes of arc x 1e4
constexpr double kAngle16 = 180.0 / 32768.0;

using Bytes = std::vector<std::uint8_t>;

template <typename T>
T Get(const Bytes& b, std::uint64_t offset) {
  if (offset > b.size() || b.size() - offset < sizeof(T)) {
    throw std::out_of_range("jsf: field read past the end of its buffer");
  }
  T value;
  std::memcpy(&value, b.data() + offset, sizeof(T));
  return value;
}

struct Header {
  std::uint16_t marker = 0;
  int type = 0;
  int subsystem = 0;
  int channel = 0;
  std::int32_t size = 0;
};

Header ParseHeader(const Bytes& b) {
  return {Get<std::uint16_t>(b, 0), Get<std::uint16_t>(b, 4), Get<std::uint8_t>(b, 7),
          Get<std::uint8_t>(b, 8), Get<std::int32_t>(b, 12)};
}

class Reader {
 public:
  Reader(const std::filesystem::path& path, const JsfReadOptions& options)
      : options_(options), stream_(path, std::ios::binary) {
    std::error_code error;
    size_ = std::filesystem::file_size(path, error);
    if (!stream_ || error) throw InputError(path.string(), "", "cannot open the file for reading");
    result_.path = path;
  }

  JsfFile Run() {
    std::uint64_t offset = 0;
    std::int64_t messages = 0;
    Bytes header_bytes, body;
    while (size_ - offset >= kHeaderBytes) {
      Read(offset, kHeaderBytes, &header_bytes);
      const Header header = ParseHeader(header_bytes);
      if (const std::string problem = Problem(header, offset); !problem.empty()) {
        const std::optional<std::uint64_t> next = Resync(offset + 1);
        Warn(fmt::format("byte {}: {}; {}", offset, problem,
                         next ? fmt::format("resynced at byte {}", *next)
                              : std::string("no further message found; stopped reading")));
        if (!next) break;
        offset = *next;
        continue;
      }
      ++messages;
      ++result_.message_counts[header.type];
      const std::uint64_t body_offset = offset + kHeaderBytes;
      Read(body_offset, static_cast<std::uint64_t>(header.size), &body);
      Decode(header, body, offset);
      offset = body_offset + static_cast<std::uint64_t>(header.size);
    }
    if (messages == 0) {
      throw InputError(result_.path.string(), "",
                       "no JSF message found (expected 16-byte headers starting with 01 16)");
    }
    for (const auto& [key, partial] : pending_) {
      result_.unpaired_messages += (partial.has_port ? 1 : 0) + (partial.has_starboard ? 1 : 0);
    }
    std::stable_sort(
        result_.pings.begin(), result_.pings.end(),
        [](const JsfPing& a, const JsfPing& b) { return a.file_offset < b.file_offset; });
    return std::move(result_);
  }

 private:
  struct Partial {
    JsfPing ping;
    bool has_port = false;
    bool has_starboard = false;
  };

  void Read(std::uint64_t offset, std::uint64_t count, Bytes* out) {
    out->resize(count);
    stream_.clear();
    stream_.seekg(static_cast<std::streamoff>(offset));
    stream_.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(count));
  }

  std::string Problem(const Header& header, std::uint64_t offset) const {
    if (header.marker != kMarker)
      return fmt::format("bad marker 0x{:04X} (expected 0x1601)", header.marker);
    if (header.size < 0) return fmt::format("negative message size {}", header.size);
    if (static_cast<std::uint64_t>(header.size) > size_ - offset - kHeaderBytes) {
      return fmt::format("message size {} runs past the end of the {}-byte file (truncated?)",
                         header.size, size_);
    }
    return "";
  }

  std::optional<std::uint64_t> Resync(std::uint64_t from) {
    Bytes bytes;
    for (std::uint64_t offset = from; size_ - offset >= kHeaderBytes && offset < size_; ++offset) {
      Read(offset, 2, &bytes);
      if (Get<std::uint16_t>(bytes, 0) != kMarker) continue;
      Read(offset, kHeaderBytes, &bytes);
      if (Problem(ParseHeader(bytes), offset).empty()) return offset;
    }
    return std::nullopt;
  }

  void Warn(std::string message) {
    if (static_cast<std::int64_t>(result_.warnings.size()) < options_.max_warnings) {
      result_.warnings.push_back(std::move(message));
    }
  }

  void Decode(const Header& header, const Bytes& body, std::uint64_t offset) {
    if (header.type == kSonarData && header.subsystem >= 20 && header.subsystem <= 22 &&
        header.channel <= 1) {
      DecodeSonar(header, body, offset);
    } else if (header.type == kSituation && body.size() >= 44) {
      const double time_s = static_cast<double>(Get<std::uint64_t>(body, 20)) / 1e7;
      result_.position_fixes.push_back(
          {kSituation, offset, time_s, Get<double>(body, 28), Get<double>(body, 36), 0.0});
    } else if (header.type == kPosition && body.size() >= 44) {
      const double time_s = Get<std::uint32_t>(body, 0) + Get<std::uint32_t>(body, 4) * 1e-9;
      result_.position_fixes.push_back(
          {kPosition, offset, time_s, Get<double>(body, 28), Get<double>(body, 36), 0.0});
    } else if (header.type == kPitchRoll && body.size() >= 36) {
      xtf::XtfAttitudeSample sample;
      sample.header_type = kPitchRoll;
      sample.file_offset = offset;
      sample.time_s = Get<std::int32_t>(body, 0) + Get<std::int32_t>(body, 4) / 1000.0;
      sample.pitch_deg = static_cast<float>(Get<std::int16_t>(body, 24) * kAngle16);
      sample.roll_deg = static_cast<float>(Get<std::int16_t>(body, 26) * kAngle16);
      sample.heading_deg = static_cast<float>(Get<std::uint16_t>(body, 34) / 100.0);
      result_.attitude_samples.push_back(sample);
    } else if (header.type == kSituation || header.type == kPosition || header.type == kPitchRoll) {
      Warn(fmt::format("byte {}: message {} of {} bytes is too short; skipped", offset, header.type,
                       body.size()));
    }
  }

  void DecodeSonar(const Header& header, const Bytes& body, std::uint64_t offset) {
    if (body.size() < kSonarHeaderBytes) {
      Warn(fmt::format("byte {}: sonar message of {} bytes, expected at least {}; skipped", offset,
                       body.size(), kSonarHeaderBytes));
      return;
    }
    JsfChannel channel;
    channel.starting_depth = Get<std::uint32_t>(body, 4);
    channel.data_format = Get<std::int16_t>(body, 34);
    channel.sample_interval_ns = Get<std::uint32_t>(body, 116);
    channel.weighting_factor = Get<std::int16_t>(body, 168);
    const std::uint64_t samples = Get<std::uint16_t>(body, 114) +
                                  (std::uint64_t{(Get<std::uint16_t>(body, 16) >> 8) & 0xFu} << 16);
    const bool iq = channel.data_format == 1 || channel.data_format == 9;
    if (channel.data_format != 0 && !iq) {
      Warn(
          fmt::format("byte {}: data format {} is not decoded (expected 0 envelope, 1 or 9 I/Q); "
                      "skipped",
                      offset, channel.data_format));
      return;
    }
    const std::uint64_t bytes_per_sample = iq ? 4 : 2;
    if ((body.size() - kSonarHeaderBytes) / bytes_per_sample < samples) {
      Warn(fmt::format("byte {}: {} samples need {} bytes, the message has {}; skipped", offset,
                       samples, samples * bytes_per_sample, body.size() - kSonarHeaderBytes));
      return;
    }
    const float scale = std::ldexp(1.0f, -channel.weighting_factor);
    channel.samples.resize(samples);
    for (std::uint64_t i = 0; i < samples; ++i) {
      const std::uint64_t at = kSonarHeaderBytes + i * bytes_per_sample;
      if (iq) {
        const double in_phase = Get<std::int16_t>(body, at);
        const double quadrature = Get<std::int16_t>(body, at + 2);
        channel.samples[i] = static_cast<float>(std::hypot(in_phase, quadrature)) * scale;
      } else {
        channel.samples[i] = static_cast<float>(Get<std::uint16_t>(body, at)) * scale;
      }
    }

    const std::uint32_t ping_number = Get<std::uint32_t>(body, 8);
    Partial& partial = pending_[{header.subsystem, ping_number}];
    JsfPing& ping = partial.ping;
    if (!partial.has_port && !partial.has_starboard) {
      ping.subsystem = header.subsystem;
      ping.ping_number = ping_number;
      ping.time_s = Get<std::int32_t>(body, 0) + (Get<std::uint32_t>(body, 200) % 1000) / 1000.0;
      ping.validity = Get<std::uint16_t>(body, 30);
      if (Get<std::int16_t>(body, 88) == kCoordinateMinutes) {
        ping.longitude_deg = Get<std::int32_t>(body, 80) / 600000.0;
        ping.latitude_deg = Get<std::int32_t>(body, 84) / 600000.0;
      }
      ping.depth_m = Get<std::int32_t>(body, 136) / 1000.0;
      ping.altitude_m = Get<std::int32_t>(body, 144) / 1000.0;
      const float sound_speed = Get<float>(body, 148);
      ping.sound_speed_mps =
          (ping.validity & (1 << 14)) && std::isfinite(sound_speed) ? sound_speed : 0.0;
      ping.heading_deg = Get<std::uint16_t>(body, 172) / 100.0;
      ping.pitch_deg = Get<std::int16_t>(body, 174) * kAngle16;
      ping.roll_deg = Get<std::int16_t>(body, 176) * kAngle16;
      ping.speed_knots = Get<std::int16_t>(body, 194) / 10.0;
    }
    const bool port = header.channel == 0;
    if (port ? partial.has_port : partial.has_starboard) {
      Warn(fmt::format("byte {}: second {} message for subsystem {} ping {}; ignored", offset,
                       port ? "port" : "starboard", header.subsystem, ping_number));
      return;
    }
    if (port) {
      ping.port = std::move(channel);
      ping.file_offset = offset;
      partial.has_port = true;
    } else {
      ping.starboard = std::move(channel);
      partial.has_starboard = true;
    }
    if (partial.has_port && partial.has_starboard) {
      result_.pings.push_back(std::move(ping));
      pending_.erase({header.subsystem, ping_number});
    }
  }

  JsfReadOptions options_;
  std::ifstream stream_;
  std::uint64_t size_ = 0;
  JsfFile result_;
  std::map<std::pair<int, std::uint32_t>, Partial> pending_;
};

xtf::XtfPingChannel AsXtfChannel(const JsfChannel& channel, int number, double sound_speed_mps) {
  xtf::XtfPingChannel out;
  out.channel_number = number;
  const double interval_s = channel.sample_interval_ns * 1e-9;
  out.time_delay_s = static_cast<float>(channel.starting_depth * interval_s);
  out.time_duration_s = static_cast<float>(channel.samples.size() * interval_s);
  out.slant_range_m = static_cast<float>((channel.starting_depth + channel.samples.size()) *
                                         interval_s * sound_speed_mps / 2.0);
  out.num_samples = static_cast<std::uint32_t>(channel.samples.size());
  out.weight = channel.weighting_factor;
  out.samples = channel.samples;
  return out;
}

}  // namespace

std::string JsfReadOptions::Check() const {
  if (!(default_sound_speed_mps > 0.0) || !std::isfinite(default_sound_speed_mps)) {
    return "default_sound_speed_mps must be > 0";
  }
  if (max_warnings < 0) return "max_warnings must be >= 0";
  if (!(assumed_frequency_khz > 0.0) || !std::isfinite(assumed_frequency_khz)) {
    return "assumed_frequency_khz must be > 0";
  }
  return "";
}

JsfFile ReadJsf(const std::filesystem::path& path, const JsfReadOptions& options) {
  if (const std::string problem = options.Check(); !problem.empty()) {
    throw std::invalid_argument("JsfReadOptions: " + problem);
  }
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(path.string(), "", "no such file (expected a JSF file)");
  }
  return Reader(path, options).Run();
}

xtf::XtfFile JsfAsXtf(const JsfFile& file, int subsystem, const JsfReadOptions& options) {
  if (subsystem < 0) {
    for (const JsfPing& ping : file.pings) {
      subsystem = subsystem < 0 ? ping.subsystem : std::min(subsystem, ping.subsystem);
    }
  }
  xtf::XtfFile out;
  out.path = file.path;
  out.header.sonar_name = fmt::format("EdgeTech JSF subsystem {}", subsystem);
  out.header.nav_units = 3;
  out.header.num_sonar_channels = 2;
  for (int type : {1, 2}) {
    xtf::XtfChannelInfo info;
    info.type_of_channel = type;
    info.channel_name = type == 1 ? "PORT" : "STARBOARD";
    info.sample_format = 5;
    info.bytes_per_sample = 4;
    info.frequency_khz = static_cast<float>(options.assumed_frequency_khz);
    out.header.channels.push_back(info);
  }
  constexpr int kPositionAtPingTime = 1 << 13;  // message 80 validity bit 13
  for (const JsfPing& ping : file.pings) {
    if (ping.subsystem != subsystem) continue;
    const bool keep_position = options.ping_position == JsfPingPosition::kAlways ||
                               (ping.validity & kPositionAtPingTime) != 0 ||
                               file.position_fixes.empty();
    const double c =
        ping.sound_speed_mps > 0.0 ? ping.sound_speed_mps : options.default_sound_speed_mps;
    xtf::XtfSonarPing p;
    p.record_index = static_cast<std::int64_t>(out.pings.size());
    p.file_offset = ping.file_offset;
    p.time_s = ping.time_s;
    p.ping_number = ping.ping_number;
    p.sound_velocity_mps = static_cast<float>(c / 2.0);
    p.sensor_y = keep_position ? ping.latitude_deg : 0.0;
    p.sensor_x = keep_position ? ping.longitude_deg : 0.0;
    p.sensor_depth_m = static_cast<float>(ping.depth_m);
    p.sensor_primary_altitude_m = static_cast<float>(ping.altitude_m);
    p.sensor_pitch_deg = static_cast<float>(ping.pitch_deg);
    p.sensor_roll_deg = static_cast<float>(ping.roll_deg);  // port up = starboard down
    p.sensor_heading_deg = static_cast<float>(ping.heading_deg);
    p.sensor_speed_knots = static_cast<float>(ping.speed_knots);
    p.channels.push_back(AsXtfChannel(ping.port, 0, c));
    p.channels.push_back(AsXtfChannel(ping.starboard, 1, c));
    out.pings.push_back(std::move(p));
  }
  out.packet_counts[0] = static_cast<std::int64_t>(out.pings.size());
  out.position_fixes = file.position_fixes;
  out.attitude_samples = file.attitude_samples;
  out.warnings = file.warnings;
  return out;
}

}  // namespace sss::jsf
