// sss-slam info FILE...: a summary of each XTF or JSF file a person can read — sonar, channels
// and sample formats, packets (messages), pings, time span, range, navigation bounds, altitude
// source, the lines the conversion finds, and the problems met on the way.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <fmt/chrono.h>
#include <fmt/format.h>

#include "commands.h"
#include "sss/core/error.h"
#include "sss/xtf/xtf_reader.h"
#include "sss/xtf/xtf_survey.h"
#include "sss/input/recording.h"
#include "xtf_args.h"

namespace sss::app {
namespace {

struct InfoArgs {
  std::vector<std::string> inputs;
  XtfArgs xtf;
};

const char* JsfMessageName(int type) {
  switch (type) {
    case 80: return "sonar data";
    case 82: return "side-scan status";
    case 86: return "4400-SAS processed";
    case 2002: return "NMEA string";
    case 2020: return "pitch/roll";
    case 2060: return "pressure";
    case 2080: return "DVL";
    case 2091: return "situation";
    case 3001: return "attitude";
    case 3003: return "altitude";
    case 3004: return "position";
    default: return "not decoded";
  }
}

void PrintJsfHeader(const input::JsfSummary& jsf) {
  std::printf("  format: JSF (EdgeTech); side-scan messages paired by subsystem and ping number\n");
  std::string messages;
  for (const auto& [type, count] : jsf.message_counts) {
    messages += fmt::format("{}{} x type {} ({})", messages.empty() ? "" : ", ", count, type,
                            JsfMessageName(type));
  }
  std::printf("  messages: %s\n", messages.empty() ? "none" : messages.c_str());
  std::string subsystems;
  for (const auto& [subsystem, pings] : jsf.pings_per_subsystem) {
    subsystems += fmt::format("{}{} ({} pings{})", subsystems.empty() ? "" : ", ", subsystem, pings,
                              subsystem == jsf.subsystem ? ", converted" : "");
  }
  std::printf("  side-scan subsystems: %s; %lld unpaired message(s)\n",
              subsystems.empty() ? "none" : subsystems.c_str(),
              static_cast<long long>(jsf.unpaired_messages));
  if (jsf.pings_position_cleared > 0) {
    std::printf("  %d ping(s) carry a position that is not at ping time (validity bit 13 clear): "
                "their positions come from the navigation messages (--navigation header keeps them)\n",
                jsf.pings_position_cleared);
  }
}

// Smallest and largest of the values added.
struct Bounds {
  double min = std::numeric_limits<double>::infinity();
  double max = -std::numeric_limits<double>::infinity();
  int count = 0;
  void Add(double v) {
    if (!std::isfinite(v)) return;
    min = std::min(min, v);
    max = std::max(max, v);
    ++count;
  }
  std::string Format(const char* spec) const {
    if (count == 0) return "none";
    const std::string a = fmt::format(fmt::runtime(spec), min);
    const std::string b = fmt::format(fmt::runtime(spec), max);
    return a == b ? a : a + " .. " + b;
  }
};

std::string Utc(double time_s) {
  if (!std::isfinite(time_s)) return "invalid";
  const auto whole = static_cast<std::time_t>(std::floor(time_s));
  const int hundredths = static_cast<int>(std::lround((time_s - whole) * 100.0)) % 100;
  return fmt::format("{:%Y-%m-%d %H:%M:%S}.{:02d}", fmt::gmtime(whole), hundredths);
}

const char* ChannelType(int type_of_channel) {
  switch (type_of_channel) {
    case 0: return "subbottom";
    case 1: return "port";
    case 2: return "starboard";
    case 3: return "bathymetry";
    default: return "unknown type";
  }
}

void PrintFileHeader(const xtf::XtfFile& file) {
  const xtf::XtfFileHeader& h = file.header;
  std::printf("  sonar: '%s' (SonarType %d, SystemType %d), recorded by '%s' %s\n", h.sonar_name.c_str(),
              h.sonar_type, h.system_type, h.recording_program_name.c_str(),
              h.recording_program_version.c_str());
  std::printf("  channels: %d sonar, %d bathymetry; navigation units: %s\n", h.num_sonar_channels,
              h.num_bathymetry_channels,
              h.nav_units == 3 ? "degrees (lat/lon)" : h.nav_units == 0 ? "metres (easting/northing)" : "unknown");
  for (std::size_t c = 0; c < h.channels.size(); ++c) {
    const xtf::XtfChannelInfo& info = h.channels[c];
    std::printf("    %zu: %s '%s', %g kHz, %s samples\n", c, ChannelType(info.type_of_channel),
                info.channel_name.c_str(), info.frequency_khz, xtf::SampleFormatName(info).c_str());
  }
  std::string packets;
  for (const auto& [type, count] : file.packet_counts) {
    packets += fmt::format("{}{} x type {} ({})", packets.empty() ? "" : ", ", count, type,
                           xtf::PacketTypeName(type));
  }
  std::printf("  packets: %s\n", packets.empty() ? "none" : packets.c_str());
}

void PrintPings(const xtf::XtfFile& file) {
  if (file.pings.empty()) {
    std::printf("  pings: 0\n");
    return;
  }
  Bounds time, samples, range, latitude, longitude, altitude;
  int without_navigation = 0;
  for (const xtf::XtfSonarPing& ping : file.pings) {
    time.Add(ping.time_s);
    for (const xtf::XtfPingChannel& channel : ping.channels) {
      samples.Add(channel.num_samples);
      range.Add(channel.slant_range_m);
    }
    const bool fix = std::isfinite(ping.sensor_y) && std::isfinite(ping.sensor_x) &&
                     !(ping.sensor_y == 0.0 && ping.sensor_x == 0.0);
    if (fix) {
      latitude.Add(ping.sensor_y);
      longitude.Add(ping.sensor_x);
    } else {
      ++without_navigation;
    }
    altitude.Add(ping.sensor_primary_altitude_m);
  }
  std::printf("  pings: %zu, %s .. %s UTC (%.2f s)\n", file.pings.size(), Utc(time.min).c_str(),
              Utc(time.max).c_str(), time.count > 0 ? time.max - time.min : 0.0);
  std::printf("  samples per channel: %s; slant range: %s m\n", samples.Format("{:.0f}").c_str(),
              range.Format("{:.2f}").c_str());
  const bool degrees = file.header.nav_units == 3;
  std::printf("  ping navigation: %s %s, %s %s; %d ping(s) without a fix\n", degrees ? "lat" : "northing",
              latitude.Format(degrees ? "{:.6f}" : "{:.1f}").c_str(), degrees ? "lon" : "easting",
              longitude.Format(degrees ? "{:.6f}" : "{:.1f}").c_str(), without_navigation);
  std::printf("  file altitude: %s m\n", altitude.Format("{:.2f}").c_str());
}

void PrintPackets(const xtf::XtfFile& file) {
  if (file.position_fixes.empty() && file.attitude_samples.empty()) return;
  Bounds latitude, longitude, time;
  for (const xtf::XtfPositionFix& fix : file.position_fixes) {
    latitude.Add(fix.y);
    longitude.Add(fix.x);
    time.Add(fix.time_s);
  }
  std::printf("  navigation packets: %zu fixes (lat %s, lon %s; %s .. %s UTC), %zu attitude samples\n",
              file.position_fixes.size(), latitude.Format("{:.6f}").c_str(),
              longitude.Format("{:.6f}").c_str(), Utc(time.min).c_str(), Utc(time.max).c_str(),
              file.attitude_samples.size());
}

void PrintConversion(const xtf::XtfSurveyReport& report) {
  std::printf("  altitude: from the file for %d ping(s), bottom tracking for %d\n",
              report.pings_altitude_from_file, report.pings_altitude_bottom_tracked);
  std::printf("  lines: %zu (%d ping(s) in turns, %d in lines too short)\n", report.lines.size(),
              report.pings_in_turns, report.pings_in_short_lines);
  for (const xtf::XtfLineReport& line : report.lines) {
    std::printf("    %s: pings %lld-%lld (%d), %.1f s, %.1f m\n", line.name.c_str(),
                static_cast<long long>(line.first_ping), static_cast<long long>(line.last_ping),
                line.pings, line.duration_s, line.length_m);
  }
}

// Prints one file; the reader's error when it could not be read at all.
std::optional<InputError> PrintInfo(const std::string& input, const XtfArgs& args) {
  std::printf("%s\n", input.c_str());
  input::Recording recording;
  try {
    recording = input::ReadRecording(input, args);
  } catch (const InputError& error) {
    std::printf("  problems:\n    %s\n", error.what());
    return error;
  }
  const xtf::XtfFile& file = recording.file;
  const xtf::XtfSurveyOptions options = ResolveXtfOptions(args);
  if (recording.format == input::RecordingFormat::kJsf) {
    PrintJsfHeader(recording.jsf);
  } else {
    PrintFileHeader(file);
  }
  PrintPings(file);
  PrintPackets(file);
  std::vector<std::string> problems = file.warnings;
  if (file.warnings_suppressed > 0) {
    problems.push_back(fmt::format("... and {} more reader warning(s)", file.warnings_suppressed));
  }
  std::vector<std::string> notes;
  try {
    xtf::XtfSurveyReport report;
    xtf::SurveyFromXtf(file, options, &report);
    PrintConversion(report);
    notes = report.notes;
  } catch (const InputError& error) {
    problems.push_back(error.what());
  }
  std::printf("  problems:%s\n", problems.empty() ? " none" : "");
  for (const std::string& problem : problems) std::printf("    %s\n", problem.c_str());
  for (const std::string& note : notes) std::printf("  note: %s\n", note.c_str());
  return std::nullopt;
}

}  // namespace

CommandRunner RegisterInfo(CLI::App& app) {
  auto args = std::make_shared<InfoArgs>();
  app.add_option("files", args->inputs, "XTF or JSF recordings")->required()->check(CLI::ExistingFile);
  AddXtfOptions(app, args->xtf);
  return [args] {
    std::vector<InputError> errors;
    for (const std::string& input : args->inputs) {
      if (std::optional<InputError> error = PrintInfo(input, args->xtf)) errors.push_back(*error);
    }
    if (errors.size() == 1) throw errors.front();
    if (errors.size() > 1) {
      throw InputError("", "", fmt::format("{} of {} files could not be read as XTF or JSF, the first: {}",
                                           errors.size(), args->inputs.size(), errors.front().what()));
    }
    return 0;
  };
}

}  // namespace sss::app
