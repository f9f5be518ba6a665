#pragma once
// Decoder for EdgeTech JSF files (shared/formats/JSF.md, after EdgeTech doc 0023492 Rev R): sonar
// data messages (type 80) of the side-scan subsystems, paired into port/starboard pings by
// (subsystem, ping number), and the time-stamped navigation and attitude messages (2091, 3004,
// 2020). No real JSF file with a clear licence is available to this project: the reader is
// tested only against files written from those tables by the tests' own writer.
//
// Robustness contract as for XTF: never reads outside the file or a message, never loops;
// damaged messages become warnings with their byte offset; a file with no valid message is an
// sss::InputError.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sss/xtf/xtf_reader.h"

namespace sss::jsf {

// One side of one ping (message 80), samples near range first.
struct JsfChannel {
  std::uint32_t starting_depth = 0;  // window offset, samples
  std::uint32_t sample_interval_ns = 0;
  int data_format = 0;         // 0 envelope, 1 I/Q, 9 I/Q before matched filter
  int weighting_factor = 0;    // samples were scaled by 2^-N
  std::vector<float> samples;  // envelope, or I/Q magnitude; scaled by 2^-N
};

struct JsfPing {
  int subsystem = 0;  // 20 low-frequency side-scan, 21 high, 22 very high
  std::uint32_t ping_number = 0;
  std::uint64_t file_offset = 0;  // of the port message
  double time_s = 0.0;            // UNIX epoch seconds: ping time + (ms today % 1000) / 1000
  int validity = 0;               // message 80 validity bits
  double latitude_deg = 0.0;      // 0 when the coordinate units are not geographic
  double longitude_deg = 0.0;
  double depth_m = 0.0;
  double altitude_m = 0.0;       // 0 = not filled
  double sound_speed_mps = 0.0;  // 0 when not valid (bit 14)
  double heading_deg = 0.0;
  double pitch_deg = 0.0;  // bow up positive
  double roll_deg = 0.0;   // port up positive
  double speed_knots = 0.0;
  JsfChannel port;
  JsfChannel starboard;
};

struct JsfFile {
  std::filesystem::path path;
  std::vector<JsfPing> pings;  // pings with both sides, in the order their port message came
  std::vector<xtf::XtfPositionFix> position_fixes;       // from 2091 and 3004 (type = message)
  std::vector<xtf::XtfAttitudeSample> attitude_samples;  // from 2091 and 2020
  std::map<int, std::int64_t> message_counts;            // message type -> count
  std::int64_t unpaired_messages = 0;  // side-scan messages without their other side
  std::vector<std::string> warnings;
};

// Which message-80 positions JsfAsXtf keeps in the ping headers.
enum class JsfPingPosition {
  // Only positions valid at the ping time (validity bit 13) or in files without navigation
  // messages; the others are cleared, so that XtfNavigationSource::kAuto interpolates the
  // time-stamped navigation messages to those pings (JSF.md pitfall 4: without bit 13 the ping's
  // position is the last fix before it, with no layback).
  kAtPingTime,
  kAlways  // every position as recorded
};

struct JsfReadOptions {
  double default_sound_speed_mps = 1500.0;  // when the ping has no valid sound speed, m/s
  // Message 80 carries no centre frequency in the fields decoded here; the sonar description
  // takes this one, kHz.
  double assumed_frequency_khz = 400.0;
  std::int64_t max_warnings = 100;
  JsfPingPosition ping_position = JsfPingPosition::kAtPingTime;  // JsfAsXtf only

  // Empty when valid, else a description of the first invalid field.
  std::string Check() const;
};

// Reads `path`. Throws sss::InputError when it is missing or holds no JSF message.
JsfFile ReadJsf(const std::filesystem::path& path, const JsfReadOptions& options = {});

// The side-scan pings of one subsystem as an XtfFile (two channels: 0 port, 1 starboard; slant
// range from the sample interval and the sound speed; navigation packets copied; ping positions
// as options.ping_position says), so that sss::xtf::SurveyFromXtf converts JSF like XTF.
// `subsystem` -1 = the lowest side-scan subsystem present.
xtf::XtfFile JsfAsXtf(const JsfFile& file, int subsystem = -1, const JsfReadOptions& options = {});

}  // namespace sss::jsf
