#include "sss/xtf/xtf_reader.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <fstream>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>

#include "sss/core/error.h"
#include "sss/xtf/civil_time.h"

namespace sss::xtf {
namespace {

// memcpy of little-endian fields is only a decode on a little-endian host.
static_assert(std::endian::native == std::endian::little,
              "the XTF reader assumes a little-endian host");

constexpr int kFileFormat = 0x7B;
constexpr std::uint16_t kMagic = 0xFACE;
constexpr std::uint64_t kHeaderBlockBytes = 1024;
constexpr std::uint64_t kChanInfoOffset = 256;
constexpr std::uint64_t kChanInfoBytes = 128;
constexpr int kChanInfoInFirstBlock = 6;
constexpr std::uint64_t kPrefixBytes = 14;
constexpr std::uint64_t kPingHeaderBytes = 256;
constexpr std::uint64_t kPingChannelHeaderBytes = 64;
constexpr int kTypeSonar = 0;
constexpr int kTypeHiddenSonar = 8;
constexpr int kTypeAttitude = 3;
constexpr int kTypeNavigation = 42;
constexpr int kTypePosRaw = 107;
// Smallest packets that hold every field decoded from them.
constexpr std::uint64_t kAttitudeBytes = 63;
constexpr std::uint64_t kNavigationBytes = 58;
constexpr std::uint64_t kPosRawBytes = 63;
constexpr int kTypeOfChannelPort = 1;
constexpr std::size_t kScanChunkBytes = 64 * 1024;

using Bytes = std::span<const std::uint8_t>;

// Reads a little-endian field at `offset`; an out-of-range read is a bug in this file (callers
// check packet sizes first), so it throws std::out_of_range rather than reading past the buffer.
template <typename T>
T Get(Bytes bytes, std::uint64_t offset) {
  if (offset > bytes.size() || bytes.size() - offset < sizeof(T)) {
    throw std::out_of_range("xtf: field read past the end of its buffer");
  }
  T value;
  std::memcpy(&value, bytes.data() + offset, sizeof(T));
  return value;
}

// A fixed-size char field, cut at the first NUL.
std::string GetString(Bytes bytes, std::uint64_t offset, std::size_t size) {
  if (offset > bytes.size() || bytes.size() - offset < size) {
    throw std::out_of_range("xtf: string read past the end of its buffer");
  }
  const char* begin = reinterpret_cast<const char*>(bytes.data() + offset);
  return std::string(begin, strnlen(begin, size));
}

std::string Hex(unsigned value) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string out;
  do {
    out.insert(out.begin(), kDigits[value % 16]);
    value /= 16;
  } while (value != 0);
  return "0x" + out;
}

std::string ByteWhere(std::uint64_t offset) { return "byte " + std::to_string(offset); }

double EpochSeconds(int year, int month, int day, int hour, int minute, int second, int hseconds) {
  if (month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 || minute > 59 || second > 60 ||
      hseconds > 99) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return static_cast<double>(DaysFromCivil(year, month, day)) * 86400.0 + hour * 3600.0 +
         minute * 60.0 + second + hseconds / 100.0;
}

// The date and time fields at `offset` (u16 year, u8 month, day, hour, minute, second) plus
// `fraction_s`, as UNIX epoch seconds; NaN when invalid.
double PacketTime(Bytes b, std::uint64_t offset, double fraction_s) {
  const double whole =
      EpochSeconds(Get<std::uint16_t>(b, offset), Get<std::uint8_t>(b, offset + 2),
                   Get<std::uint8_t>(b, offset + 3), Get<std::uint8_t>(b, offset + 4),
                   Get<std::uint8_t>(b, offset + 5), Get<std::uint8_t>(b, offset + 6), 0);
  return fraction_s >= 0.0 && fraction_s < 1.0 ? whole + fraction_s
                                               : std::numeric_limits<double>::quiet_NaN();
}

// A packet's time from its date fields, else from its SourceEpoch seconds (+ microseconds).
double TimeOrEpoch(double date_time_s, std::uint32_t epoch_s, std::uint32_t epoch_us) {
  if (std::isfinite(date_time_s)) return date_time_s;
  if (epoch_s == 0 || epoch_us >= 1000000) return std::numeric_limits<double>::quiet_NaN();
  return epoch_s + epoch_us * 1e-6;
}

// Random access to the file, one bounded read at a time.
class FileBytes {
 public:
  explicit FileBytes(const std::filesystem::path& path) : stream_(path, std::ios::binary) {
    std::error_code error;
    size_ = std::filesystem::file_size(path, error);
    if (!stream_ || error) {
      throw InputError(path.string(), "", "cannot open the file for reading");
    }
  }
  std::uint64_t size() const { return size_; }

  // Fills `out` with bytes [offset, offset + count); false when that range is not in the file.
  bool Read(std::uint64_t offset, std::uint64_t count, std::vector<std::uint8_t>* out) {
    if (offset > size_ || size_ - offset < count) return false;
    out->resize(count);
    stream_.clear();
    stream_.seekg(static_cast<std::streamoff>(offset));
    stream_.read(reinterpret_cast<char*>(out->data()), static_cast<std::streamsize>(count));
    return static_cast<std::uint64_t>(stream_.gcount()) == count;
  }

 private:
  std::ifstream stream_;
  std::uint64_t size_ = 0;
};

struct PacketPrefix {
  std::uint16_t magic = 0;
  int header_type = 0;
  int num_chans_to_follow = 0;
  std::uint32_t num_bytes = 0;  // NumBytesThisRecord: the whole packet
};

PacketPrefix ParsePrefix(Bytes bytes) {
  PacketPrefix prefix;
  prefix.magic = Get<std::uint16_t>(bytes, 0);
  prefix.header_type = Get<std::uint8_t>(bytes, 2);
  prefix.num_chans_to_follow = Get<std::uint16_t>(bytes, 4);
  prefix.num_bytes = Get<std::uint32_t>(bytes, 10);
  return prefix;
}

// Why a packet prefix at `offset` cannot be followed; empty when it can.
std::string PrefixProblem(const PacketPrefix& prefix, std::uint64_t offset,
                          std::uint64_t file_size) {
  if (prefix.magic != kMagic) {
    return "bad magic " + Hex(prefix.magic) + " (expected 0xFACE)";
  }
  const bool sonar = prefix.header_type == kTypeSonar || prefix.header_type == kTypeHiddenSonar;
  const std::uint64_t minimum = sonar ? kPingHeaderBytes : kPrefixBytes;
  if (prefix.num_bytes < minimum) {
    return "NumBytesThisRecord " + std::to_string(prefix.num_bytes) + " is below the " +
           std::to_string(minimum) + "-byte minimum of HeaderType " +
           std::to_string(prefix.header_type);
  }
  if (prefix.num_bytes > file_size - offset) {
    return "NumBytesThisRecord " + std::to_string(prefix.num_bytes) + " runs past the end of the " +
           std::to_string(file_size) + "-byte file (truncated?)";
  }
  return "";
}

enum class SampleEncoding { kSigned, kUnsigned, kFloat };

struct SampleType {
  SampleEncoding encoding = SampleEncoding::kUnsigned;
  int bytes = 2;
};

// SampleFormat fixes size and integer-vs-float; UniPolar gives integer signedness (real files
// declare SampleFormat 3 "int16" with UniPolar 1 for unsigned 16-bit samples).
SampleType SampleTypeOf(const XtfChannelInfo& info, int channel_number, const std::string& file,
                        const std::string& where) {
  const std::string channel = "channel " + std::to_string(channel_number) + ": ";
  const SampleEncoding integer =
      info.unipolar == 0 ? SampleEncoding::kSigned : SampleEncoding::kUnsigned;
  switch (info.sample_format) {
    case 0:
      if (info.bytes_per_sample == 1 || info.bytes_per_sample == 2 || info.bytes_per_sample == 4) {
        return {integer, info.bytes_per_sample};
      }
      throw InputError(file, where,
                       channel + "BytesPerSample " + std::to_string(info.bytes_per_sample) +
                           " with legacy SampleFormat 0; "
                           "expected 1, 2 or 4");
    case 1:
      throw InputError(file, where,
                       channel +
                           "IBM float samples (SampleFormat 1) are not supported; expected an "
                           "integer or IEEE float SampleFormat (0, 2, 3, 5, 8)");
    case 2:
      return {integer, 4};
    case 3:
      return {integer, 2};
    case 5:
      return {SampleEncoding::kFloat, 4};
    case 8:
      return {integer, 1};
    default:
      throw InputError(file, where,
                       channel + "unknown SampleFormat " + std::to_string(info.sample_format) +
                           "; expected 0, 2, 3, 5 or 8");
  }
}

// One bounds check for the whole channel, then a loop the compiler vectorises (the per-sample
// checked Get<T> kept the reader below disk speed on 40k-sample pings).
template <typename T>
void DecodeAs(Bytes bytes, std::uint64_t offset, float scale, std::vector<float>* samples) {
  const std::size_t n = samples->size();
  if (offset > bytes.size() || (bytes.size() - offset) / sizeof(T) < n) {
    throw std::out_of_range("xtf: samples read past the end of their buffer");
  }
  const std::uint8_t* source = bytes.data() + offset;
  float* out = samples->data();
  if constexpr (std::is_same_v<T, float>) {
    std::memcpy(out, source, n * sizeof(float));
    if (scale != 1.0f)
      for (std::size_t i = 0; i < n; ++i) out[i] *= scale;
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      T value;
      std::memcpy(&value, source + i * sizeof(T), sizeof(T));
      out[i] = static_cast<float>(value) * scale;
    }
  }
}

void DecodeSamples(Bytes bytes, std::uint64_t offset, SampleType type, float scale,
                   std::vector<float>* samples) {
  switch (type.encoding) {
    case SampleEncoding::kFloat:
      return DecodeAs<float>(bytes, offset, scale, samples);
    case SampleEncoding::kSigned:
      if (type.bytes == 1) return DecodeAs<std::int8_t>(bytes, offset, scale, samples);
      if (type.bytes == 2) return DecodeAs<std::int16_t>(bytes, offset, scale, samples);
      return DecodeAs<std::int32_t>(bytes, offset, scale, samples);
    case SampleEncoding::kUnsigned:
      if (type.bytes == 1) return DecodeAs<std::uint8_t>(bytes, offset, scale, samples);
      if (type.bytes == 2) return DecodeAs<std::uint16_t>(bytes, offset, scale, samples);
      return DecodeAs<std::uint32_t>(bytes, offset, scale, samples);
  }
}

XtfChannelInfo ParseChannelInfo(Bytes b) {
  XtfChannelInfo info;
  info.type_of_channel = Get<std::uint8_t>(b, 0);
  info.sub_channel_number = Get<std::uint8_t>(b, 1);
  info.correction_flags = Get<std::uint16_t>(b, 2);
  info.unipolar = Get<std::uint16_t>(b, 4);
  info.bytes_per_sample = Get<std::uint16_t>(b, 6);
  info.reserved_samples = Get<std::uint32_t>(b, 8);
  info.channel_name = GetString(b, 12, 16);
  info.volt_scale = Get<float>(b, 28);
  info.frequency_khz = Get<float>(b, 32);
  info.horiz_beam_angle_deg = Get<float>(b, 36);
  info.tilt_angle_deg = Get<float>(b, 40);
  info.beam_width_deg = Get<float>(b, 44);
  info.offset_x = Get<float>(b, 48);
  info.offset_y = Get<float>(b, 52);
  info.offset_z = Get<float>(b, 56);
  info.offset_yaw = Get<float>(b, 60);
  info.offset_pitch = Get<float>(b, 64);
  info.offset_roll = Get<float>(b, 68);
  info.beams_per_array = Get<std::uint16_t>(b, 72);
  info.sample_format = Get<std::uint8_t>(b, 74);
  return info;
}

XtfFileHeader ReadFileHeader(FileBytes& file, const std::string& path) {
  if (file.size() < kHeaderBlockBytes) {
    throw InputError(path, "file header",
                     "the file is " + std::to_string(file.size()) +
                         " bytes; an XTF file starts with a 1024-byte header");
  }
  std::vector<std::uint8_t> buffer;
  if (!file.Read(0, kHeaderBlockBytes, &buffer)) {
    throw InputError(path, "file header", "cannot read the first 1024 bytes");
  }
  const Bytes b(buffer);
  XtfFileHeader h;
  h.file_format = Get<std::uint8_t>(b, 0);
  if (h.file_format != kFileFormat) {
    throw InputError(path, "file header",
                     "FileFormat is " + Hex(static_cast<unsigned>(h.file_format)) +
                         "; expected 0x7B (not an XTF file)");
  }
  h.system_type = Get<std::uint8_t>(b, 1);
  h.recording_program_name = GetString(b, 2, 8);
  h.recording_program_version = GetString(b, 10, 8);
  h.sonar_name = GetString(b, 18, 16);
  h.sonar_type = Get<std::uint16_t>(b, 34);
  h.note = GetString(b, 36, 64);
  h.this_file_name = GetString(b, 100, 64);
  h.nav_units = Get<std::uint16_t>(b, 164);
  h.num_sonar_channels = Get<std::uint16_t>(b, 166);
  h.num_bathymetry_channels = Get<std::uint16_t>(b, 168);
  h.num_snippet_channels = Get<std::uint8_t>(b, 170);
  h.num_forward_look_arrays = Get<std::uint8_t>(b, 171);
  h.num_echo_strength_channels = Get<std::uint16_t>(b, 172);
  h.num_interferometry_channels = Get<std::uint8_t>(b, 174);
  h.reference_point_height_m = Get<float>(b, 178);
  h.navigation_latency_ms = Get<std::int32_t>(b, 204);
  float* const offsets[] = {&h.origin_y,       &h.origin_x,         &h.nav_offset_y,
                            &h.nav_offset_x,   &h.nav_offset_z,     &h.nav_offset_yaw,
                            &h.mru_offset_y,   &h.mru_offset_x,     &h.mru_offset_z,
                            &h.mru_offset_yaw, &h.mru_offset_pitch, &h.mru_offset_roll};
  for (std::size_t i = 0; i < std::size(offsets); ++i) *offsets[i] = Get<float>(b, 208 + 4 * i);

  // ChanInfo records run on contiguously past the first block, which grows in 1024-byte steps.
  const int num_channels = h.num_sonar_channels + h.num_bathymetry_channels;
  if (num_channels > kChanInfoInFirstBlock) {
    const std::uint64_t extra = (num_channels - kChanInfoInFirstBlock) * kChanInfoBytes;
    h.size_bytes += (extra + kHeaderBlockBytes - 1) / kHeaderBlockBytes * kHeaderBlockBytes;
    if (!file.Read(0, h.size_bytes, &buffer)) {
      throw InputError(path, "file header",
                       std::to_string(num_channels) + " channels need a " +
                           std::to_string(h.size_bytes) + "-byte header; the file is " +
                           std::to_string(file.size()) + " bytes");
    }
  }
  for (int i = 0; i < num_channels; ++i) {
    h.channels.push_back(ParseChannelInfo(
        Bytes(buffer).subspan(kChanInfoOffset + i * kChanInfoBytes, kChanInfoBytes)));
  }
  return h;
}

// Walks the packets of one file; holds the state shared by the packet decoders.
class Reader {
 public:
  Reader(const std::filesystem::path& path, const XtfReadOptions& options)
      : path_(path.string()), options_(options), file_(path) {
    result_.path = path;
  }

  XtfFile Run() {
    result_.header = ReadFileHeader(file_, path_);
    std::uint64_t offset = result_.header.size_bytes;
    std::vector<std::uint8_t> buffer;
    std::int64_t record_index = 0;
    while (file_.size() - offset >= kPrefixBytes) {
      file_.Read(offset, kPrefixBytes, &buffer);
      const PacketPrefix prefix = ParsePrefix(buffer);
      if (const std::string problem = PrefixProblem(prefix, offset, file_.size());
          !problem.empty()) {
        const std::optional<std::uint64_t> next = Resync(offset + 1);
        Warn(ByteWhere(offset) + ": " + problem + "; " +
             (next ? "resynced at byte " + std::to_string(*next) + " (skipped " +
                         std::to_string(*next - offset) + " bytes)"
                   : std::string("no further packet found; stopped reading")));
        if (!next) return std::move(result_);
        offset = *next;
        continue;
      }
      ++result_.packet_counts[prefix.header_type];
      if (IsNavigationType(prefix.header_type)) {
        file_.Read(offset, prefix.num_bytes, &buffer);
        DecodeNavigation(buffer, prefix, offset);
      } else if (prefix.header_type == kTypeSonar) {
        file_.Read(offset, prefix.num_bytes, &buffer);
        if (std::optional<XtfSonarPing> ping = DecodeSonar(buffer, prefix, offset, record_index)) {
          result_.pings.push_back(std::move(*ping));
        } else {
          ++result_.sonar_packets_dropped;
        }
        if (options_.max_pings > 0 &&
            static_cast<std::int64_t>(result_.pings.size()) >= options_.max_pings) {
          return std::move(result_);
        }
      }
      offset += prefix.num_bytes;
      ++record_index;
    }
    if (offset < file_.size()) {
      Warn(ByteWhere(offset) + ": " + std::to_string(file_.size() - offset) +
           " trailing bytes, too few for a packet; ignored");
    }
    return std::move(result_);
  }

 private:
  void Warn(std::string message) {
    if (static_cast<std::int64_t>(result_.warnings.size()) < options_.max_warnings) {
      result_.warnings.push_back(std::move(message));
    } else {
      ++result_.warnings_suppressed;
    }
  }

  // A candidate packet start after damage: a sound prefix whose packet ends at the end of the
  // file or where another magic number begins (one 0xFACE inside sample data is not enough).
  bool Plausible(std::uint64_t offset) {
    std::vector<std::uint8_t> bytes;
    if (!file_.Read(offset, kPrefixBytes, &bytes)) return false;
    const PacketPrefix prefix = ParsePrefix(bytes);
    if (!PrefixProblem(prefix, offset, file_.size()).empty()) return false;
    const std::uint64_t next = offset + prefix.num_bytes;
    if (file_.size() - next < kPrefixBytes) return true;
    return file_.Read(next, 2, &bytes) && Get<std::uint16_t>(bytes, 0) == kMagic;
  }

  // The first plausible packet start at or after `from`, scanning forward a chunk at a time.
  std::optional<std::uint64_t> Resync(std::uint64_t from) {
    const std::uint64_t end = options_.max_resync_bytes == 0
                                  ? file_.size()
                                  : std::min(file_.size(), from + options_.max_resync_bytes);
    std::vector<std::uint8_t> chunk;
    for (std::uint64_t start = from; start + 1 < end; start += kScanChunkBytes) {
      // Chunks overlap by one byte so a magic number split across two chunks is seen.
      const std::uint64_t count = std::min<std::uint64_t>(kScanChunkBytes + 1, end - start);
      if (!file_.Read(start, count, &chunk)) return std::nullopt;
      for (std::uint64_t i = 0; i + 1 < count; ++i) {
        if (chunk[i] == (kMagic & 0xFF) && chunk[i + 1] == (kMagic >> 8) && Plausible(start + i)) {
          return start + i;
        }
      }
    }
    return std::nullopt;
  }

  static bool IsNavigationType(int header_type) {
    return header_type == kTypeAttitude || header_type == kTypeNavigation ||
           header_type == kTypePosRaw;
  }

  // Decodes a HeaderType 3, 42 or 107 packet held whole in `packet` into position fixes and
  // attitude samples; a packet too short for its fields is skipped with a warning.
  void DecodeNavigation(Bytes packet, const PacketPrefix& prefix, std::uint64_t offset) {
    const int type = prefix.header_type;
    const std::uint64_t needed = type == kTypeAttitude     ? kAttitudeBytes
                                 : type == kTypeNavigation ? kNavigationBytes
                                                           : kPosRawBytes;
    if (packet.size() < needed) {
      Warn(ByteWhere(offset) + ": HeaderType " + std::to_string(type) + " packet of " +
           std::to_string(packet.size()) + " bytes; expected at least " + std::to_string(needed) +
           "; packet skipped");
      return;
    }
    if (type == kTypeAttitude) {
      XtfAttitudeSample sample;
      sample.header_type = type;
      sample.file_offset = offset;
      sample.time_s = TimeOrEpoch(PacketTime(packet, 54, Get<std::uint16_t>(packet, 61) / 1000.0),
                                  Get<std::uint32_t>(packet, 26), Get<std::uint32_t>(packet, 22));
      sample.pitch_deg = Get<float>(packet, 30);
      sample.roll_deg = Get<float>(packet, 34);
      sample.heave_m = Get<float>(packet, 38);
      sample.heading_deg = Get<float>(packet, 50);
      result_.attitude_samples.push_back(sample);
      return;
    }
    XtfPositionFix fix;
    fix.header_type = type;
    fix.file_offset = offset;
    if (type == kTypeNavigation) {
      fix.time_s = TimeOrEpoch(PacketTime(packet, 14, Get<std::uint32_t>(packet, 21) * 1e-6),
                               Get<std::uint32_t>(packet, 25), 0);
      fix.y = Get<double>(packet, 33);
      fix.x = Get<double>(packet, 41);
      fix.altitude_m = Get<double>(packet, 49);
      result_.position_fixes.push_back(fix);
      return;
    }
    // POSRAW: the time's fraction is in tenths of milliseconds.
    fix.time_s = PacketTime(packet, 14, Get<std::uint16_t>(packet, 21) * 1e-4);
    fix.y = Get<double>(packet, 23);
    fix.x = Get<double>(packet, 31);
    fix.altitude_m = Get<double>(packet, 39);
    result_.position_fixes.push_back(fix);
    XtfAttitudeSample sample;
    sample.header_type = type;
    sample.file_offset = offset;
    sample.time_s = fix.time_s;
    sample.pitch_deg = Get<float>(packet, 47);
    sample.roll_deg = Get<float>(packet, 51);
    sample.heave_m = Get<float>(packet, 55);
    sample.heading_deg = Get<float>(packet, 59);
    // Writers that log attitude in HeaderType 3 leave POSRAW's attitude fields at 0.
    if (sample.pitch_deg != 0.0f || sample.roll_deg != 0.0f || sample.heave_m != 0.0f ||
        sample.heading_deg != 0.0f) {
      result_.attitude_samples.push_back(sample);
    }
  }

  // Decodes a HeaderType 0 packet held whole in `packet`; nullopt (with a warning) when damaged.
  std::optional<XtfSonarPing> DecodeSonar(Bytes packet, const PacketPrefix& prefix,
                                          std::uint64_t offset, std::int64_t record_index) {
    XtfSonarPing ping;
    ping.record_index = record_index;
    ping.file_offset = offset;
    ping.year = Get<std::uint16_t>(packet, 14);
    ping.month = Get<std::uint8_t>(packet, 16);
    ping.day = Get<std::uint8_t>(packet, 17);
    ping.hour = Get<std::uint8_t>(packet, 18);
    ping.minute = Get<std::uint8_t>(packet, 19);
    ping.second = Get<std::uint8_t>(packet, 20);
    ping.hseconds = Get<std::uint8_t>(packet, 21);
    ping.time_s = EpochSeconds(ping.year, ping.month, ping.day, ping.hour, ping.minute, ping.second,
                               ping.hseconds);
    ping.ping_number = Get<std::uint32_t>(packet, 28);
    ping.sound_velocity_mps = Get<float>(packet, 32);
    ping.sensor_speed_knots = Get<float>(packet, 152);
    ping.sensor_y = Get<double>(packet, 160);
    ping.sensor_x = Get<double>(packet, 168);
    ping.layback_m = Get<float>(packet, 184);
    ping.sensor_depth_m = Get<float>(packet, 192);
    ping.sensor_primary_altitude_m = Get<float>(packet, 196);
    ping.sensor_pitch_deg = Get<float>(packet, 204);
    ping.sensor_roll_deg = Get<float>(packet, 208);
    ping.sensor_heading_deg = Get<float>(packet, 212);

    std::uint64_t position = kPingHeaderBytes;
    for (int k = 0; k < prefix.num_chans_to_follow; ++k) {
      const std::string where = ByteWhere(offset + position);
      if (packet.size() - position < kPingChannelHeaderBytes) {
        Warn(where + ": channel header " + std::to_string(k) + " of the sonar packet at byte " +
             std::to_string(offset) + " overruns the packet; packet skipped");
        return std::nullopt;
      }
      const Bytes header = packet.subspan(position, kPingChannelHeaderBytes);
      XtfPingChannel channel;
      channel.channel_number = Get<std::uint16_t>(header, 0);
      channel.slant_range_m = Get<float>(header, 4);
      channel.time_delay_s = Get<float>(header, 12);
      channel.time_duration_s = Get<float>(header, 16);
      channel.frequency_khz = Get<std::uint16_t>(header, 26);
      channel.num_samples = Get<std::uint32_t>(header, 42);
      channel.weight = Get<std::int16_t>(header, 58);
      const auto& infos = result_.header.channels;
      if (channel.channel_number >= static_cast<int>(infos.size())) {
        Warn(where + ": ChannelNumber " + std::to_string(channel.channel_number) +
             " has no ChanInfo (the header describes " + std::to_string(infos.size()) +
             " channels); packet skipped");
        return std::nullopt;
      }
      const XtfChannelInfo& info = infos[channel.channel_number];
      if (channel.num_samples == 0) channel.num_samples = info.reserved_samples;
      const SampleType type = SampleTypeOf(info, channel.channel_number, path_, where);
      position += kPingChannelHeaderBytes;
      const std::uint64_t sample_bytes = std::uint64_t{channel.num_samples} * type.bytes;
      if (packet.size() - position < sample_bytes) {
        Warn(where + ": channel " + std::to_string(channel.channel_number) + " needs " +
             std::to_string(sample_bytes) + " sample bytes but its packet (at byte " +
             std::to_string(offset) + ", NumBytesThisRecord " + std::to_string(packet.size()) +
             ") has " + std::to_string(packet.size() - position) + " left; packet skipped");
        return std::nullopt;
      }
      const float scale = channel.weight != 0 ? std::ldexp(1.0f, -channel.weight) : 1.0f;
      channel.samples.resize(channel.num_samples);
      DecodeSamples(packet, position, type, scale, &channel.samples);
      if (info.type_of_channel == kTypeOfChannelPort) {
        std::reverse(channel.samples.begin(), channel.samples.end());
      }
      position += sample_bytes;
      ping.channels.push_back(std::move(channel));
    }
    return ping;
  }

  std::string path_;
  XtfReadOptions options_;
  FileBytes file_;
  XtfFile result_;
};

}  // namespace

std::string SampleFormatName(const XtfChannelInfo& info) {
  const std::string sign = info.unipolar == 0 ? "int" : "uint";
  switch (info.sample_format) {
    case 0:
      if (info.bytes_per_sample == 1 || info.bytes_per_sample == 2 || info.bytes_per_sample == 4) {
        return sign + std::to_string(8 * info.bytes_per_sample);
      }
      return "BytesPerSample " + std::to_string(info.bytes_per_sample) + " (unsupported)";
    case 1:
      return "IBM float (unsupported)";
    case 2:
      return sign + "32";
    case 3:
      return sign + "16";
    case 5:
      return "float32";
    case 8:
      return sign + "8";
    default:
      return "unknown SampleFormat " + std::to_string(info.sample_format);
  }
}

std::string PacketTypeName(int header_type) {
  switch (header_type) {
    case 0:
      return "sonar";
    case 1:
      return "notes";
    case 2:
      return "bathymetry";
    case 3:
      return "attitude";
    case 4:
      return "forward-look";
    case 7:
      return "embedded header";
    case 8:
      return "hidden sonar (duplicate)";
    case 20:
      return "GPS";
    case 23:
      return "gyro";
    case 42:
      return "navigation";
    case 65:
      return "R2Sonic bathymetry";
    case 66:
      return "R2Sonic FTS";
    case 67:
      return "R2Sonic snippets";
    case 68:
      return "R2Sonic water column";
    case 69:
      return "R2Sonic raw";
    case 84:
      return "source-time gyro";
    case 107:
      return "POSRAW navigation";
    case 199:
    case 200:
      return "custom";
    default:
      return "unknown";
  }
}

std::string XtfReadOptions::Check() const {
  if (max_pings < 0) return "max_pings must be >= 0 (0 = all)";
  if (max_warnings < 0) return "max_warnings must be >= 0";
  return "";
}

XtfFile ReadXtf(const std::filesystem::path& path, const XtfReadOptions& options) {
  if (const std::string problem = options.Check(); !problem.empty()) {
    throw std::invalid_argument("XtfReadOptions: " + problem);
  }
  if (!std::filesystem::is_regular_file(path)) {
    throw InputError(path.string(), "", "no such file (expected an XTF file)");
  }
  return Reader(path, options).Run();
}

}  // namespace sss::xtf
