#pragma once
// Decoder for XTF (eXtended Triton Format) files: the file header and side-scan sonar packets
// (HeaderType 0). Every other packet type is counted and skipped. Field meanings and byte offsets
// follow the public Triton XTF Rev. 41 specification; all fields are little-endian.
//
// Robustness contract: the reader never reads outside the file or a packet, never loops forever,
// and turns damaged packets into warnings (with the byte offset) rather than failures. Only
// problems that make the whole file unusable, or sample encodings it cannot decode, throw
// sss::InputError.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace sss::xtf {

// XTF ChanInfo (128 bytes in the file header): the static description of one channel.
struct XtfChannelInfo {
  int type_of_channel = 0;  // 0 subbottom, 1 port, 2 starboard, 3 bathymetry
  int sub_channel_number = 0;
  int correction_flags = 0;            // 1 slant range, 2 ground range (already corrected)
  int unipolar = 0;                    // 0 signed samples, 1 unsigned
  int bytes_per_sample = 0;            // 1, 2 or 4 (used when sample_format is 0)
  std::uint32_t reserved_samples = 0;  // legacy samples per channel: fallback for NumSamples 0
  std::string channel_name;
  float volt_scale = 0.0f;
  float frequency_khz = 0.0f;
  float horiz_beam_angle_deg = 0.0f;
  float tilt_angle_deg = 0.0f;
  float beam_width_deg = 0.0f;
  // Sensor lever arm and mounting angles as recorded (m, deg); frame as the vendor defines it.
  float offset_x = 0.0f;
  float offset_y = 0.0f;
  float offset_z = 0.0f;
  float offset_yaw = 0.0f;
  float offset_pitch = 0.0f;
  float offset_roll = 0.0f;
  int beams_per_array = 0;
  // 0 legacy (bytes_per_sample + unipolar), 1 IBM float, 2 int32, 3 int16, 5 IEEE float, 8 int8.
  int sample_format = 0;
};

// XTF file header (1024 bytes, more when there are more than 6 channels).
struct XtfFileHeader {
  int file_format = 0;  // always 0x7B in a valid file
  int system_type = 0;  // 1 in the spec; other values occur in real files
  std::string recording_program_name;
  std::string recording_program_version;
  std::string sonar_name;
  int sonar_type = 0;  // vendor enum
  std::string note;
  std::string this_file_name;
  int nav_units = 0;  // 0 metres (northing/easting), 3 degrees (latitude/longitude)
  int num_sonar_channels = 0;
  int num_bathymetry_channels = 0;
  int num_snippet_channels = 0;
  int num_forward_look_arrays = 0;
  int num_echo_strength_channels = 0;
  int num_interferometry_channels = 0;
  float reference_point_height_m = 0.0f;
  std::int32_t navigation_latency_ms = 0;
  float origin_y = 0.0f;
  float origin_x = 0.0f;
  float nav_offset_y = 0.0f;
  float nav_offset_x = 0.0f;
  float nav_offset_z = 0.0f;
  float nav_offset_yaw = 0.0f;
  float mru_offset_y = 0.0f;
  float mru_offset_x = 0.0f;
  float mru_offset_z = 0.0f;
  float mru_offset_yaw = 0.0f;
  float mru_offset_pitch = 0.0f;
  float mru_offset_roll = 0.0f;
  // num_sonar_channels sonar channels, then num_bathymetry_channels bathymetry channels; indexed
  // by XtfPingChannel::channel_number.
  std::vector<XtfChannelInfo> channels;
  // Bytes before the first packet: 1024, plus 1024-byte steps for channels beyond the sixth.
  std::uint64_t size_bytes = 1024;
};

// One channel of one sonar ping.
struct XtfPingChannel {
  int channel_number = 0;        // index into XtfFileHeader::channels
  float slant_range_m = 0.0f;    // slant range of the last sample, m
  float time_delay_s = 0.0f;     // time before the first sample, s
  float time_duration_s = 0.0f;  // time covered by the samples, s
  int frequency_khz = 0;
  int weight = 0;  // samples were scaled by 2^-weight (when non-zero)
  std::uint32_t num_samples = 0;
  // Linear amplitudes as stored (after Weight scaling), ordered NEAR RANGE FIRST on both sides:
  // port samples, stored far range first in the file, are reversed here.
  std::vector<float> samples;
};

// One decoded side-scan ping (HeaderType 0 packet).
struct XtfSonarPing {
  std::int64_t record_index = 0;  // index of the packet among all packets of the file
  std::uint64_t file_offset = 0;  // byte offset of the packet in the file
  int year = 0;
  int month = 0;
  int day = 0;
  int hour = 0;
  int minute = 0;
  int second = 0;
  int hseconds = 0;  // 1/100 s
  // UNIX epoch seconds (UTC) of the timestamp above; NaN when the date is invalid.
  double time_s = 0.0;
  std::uint32_t ping_number = 0;
  float sound_velocity_mps = 0.0f;  // as recorded; often 750 (half the two-way speed)
  double sensor_y = 0.0;            // latitude, deg (nav_units 3) or northing, m (nav_units 0)
  double sensor_x = 0.0;            // longitude, deg (nav_units 3) or easting, m (nav_units 0)
  float sensor_depth_m = 0.0f;      // positive down
  float sensor_primary_altitude_m = 0.0f;  // above the seabed
  float sensor_pitch_deg = 0.0f;           // positive nose up
  float sensor_roll_deg = 0.0f;            // positive starboard down
  float sensor_heading_deg = 0.0f;         // from north
  float sensor_speed_knots = 0.0f;
  float layback_m = 0.0f;
  std::vector<XtfPingChannel> channels;
};

// A position fix from a navigation packet: HeaderType 42 (navigation) or 107 (POSRAW).
struct XtfPositionFix {
  int header_type = 0;
  std::uint64_t file_offset = 0;  // byte offset of the packet in the file
  // UNIX epoch seconds (UTC) of the fix (packet date and time, else its SourceEpoch); NaN when
  // neither is valid.
  double time_s = 0.0;
  double y = 0.0;           // latitude, deg (NavUnits 3) or northing, m (NavUnits 0)
  double x = 0.0;           // longitude, deg (NavUnits 3) or easting, m (NavUnits 0)
  double altitude_m = 0.0;  // RawAltitude as recorded (antenna height, not above the seabed)
};

// An attitude sample from an attitude packet: HeaderType 3, or 107 (POSRAW, which also carries a
// position).
struct XtfAttitudeSample {
  int header_type = 0;
  std::uint64_t file_offset = 0;  // byte offset of the packet in the file
  double time_s = 0.0;            // UNIX epoch seconds (UTC); NaN when invalid
  float pitch_deg = 0.0f;         // positive nose up
  float roll_deg = 0.0f;          // positive starboard down
  float heave_m = 0.0f;
  float heading_deg = 0.0f;  // from north
};

struct XtfFile {
  std::filesystem::path path;
  XtfFileHeader header;
  std::vector<XtfSonarPing> pings;  // in file order
  // Navigation and attitude from separate packets, in file order (the sonar pings may carry
  // their own navigation too; sss::xtf::SurveyFromXtf chooses).
  std::vector<XtfPositionFix> position_fixes;
  std::vector<XtfAttitudeSample> attitude_samples;
  // HeaderType -> number of packets with that type (decoded, skipped or damaged).
  std::map<int, std::int64_t> packet_counts;
  std::int64_t sonar_packets_dropped = 0;  // HeaderType 0 packets not decoded (damaged)
  // Damage found while reading, each naming a byte offset; at most
  // XtfReadOptions::max_warnings, the rest only counted.
  std::vector<std::string> warnings;
  std::int64_t warnings_suppressed = 0;
};

struct XtfReadOptions {
  std::int64_t max_pings = 0;       // stop after this many decoded sonar pings; 0 = all
  std::int64_t max_warnings = 100;  // warnings kept in XtfFile::warnings; the rest only counted
  // How far to scan for the next packet after damage, bytes; 0 = to the end of the file.
  std::uint64_t max_resync_bytes = 0;

  // Empty when valid, else a description of the first invalid field.
  std::string Check() const;
};

// The sample type of a channel for people: "uint16", "int8", "float32", "IBM float
// (unsupported)", "unknown SampleFormat 7", ...
std::string SampleFormatName(const XtfChannelInfo& info);

// What a packet HeaderType holds, e.g. "sonar", "attitude", "R2Sonic bathymetry"; "unknown" for
// types the spec does not name.
std::string PacketTypeName(int header_type);

// Reads `path`. Throws sss::InputError when the file is missing, shorter than its header, not
// XTF (FileFormat != 0x7B), or holds sonar samples in an encoding that is not decoded (IBM
// float, unknown SampleFormat). Throws std::invalid_argument when `options` is invalid.
XtfFile ReadXtf(const std::filesystem::path& path, const XtfReadOptions& options = {});

}  // namespace sss::xtf
