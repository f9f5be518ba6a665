#include "sss/input/recording.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <fstream>
#include <numbers>
#include <utility>

#include "sss/jsf/jsf_reader.h"

namespace sss::input {
namespace {

constexpr unsigned char kXtfFileFormat = 0x7B;
constexpr std::array<unsigned char, 2> kJsfMarker = {0x01, 0x16};

std::string LowerExtension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

Recording ReadJsfRecording(const std::filesystem::path& path, const RecordingOptions& args) {
  jsf::JsfReadOptions options;
  options.ping_position = args.navigation == "header" ? jsf::JsfPingPosition::kAlways
                                                      : jsf::JsfPingPosition::kAtPingTime;
  const jsf::JsfFile jsf_file = jsf::ReadJsf(path, options);
  Recording recording;
  recording.format = RecordingFormat::kJsf;
  recording.jsf.message_counts = jsf_file.message_counts;
  recording.jsf.unpaired_messages = jsf_file.unpaired_messages;
  for (const jsf::JsfPing& ping : jsf_file.pings) ++recording.jsf.pings_per_subsystem[ping.subsystem];
  if (!recording.jsf.pings_per_subsystem.empty()) {
    recording.jsf.subsystem = args.frequency == "high"
                                  ? recording.jsf.pings_per_subsystem.rbegin()->first
                                  : recording.jsf.pings_per_subsystem.begin()->first;
  }
  recording.file = jsf::JsfAsXtf(jsf_file, recording.jsf.subsystem, options);
  for (std::size_t i = 0, p = 0; i < jsf_file.pings.size(); ++i) {
    if (jsf_file.pings[i].subsystem != recording.jsf.subsystem) continue;
    const xtf::XtfSonarPing& converted = recording.file.pings[p++];
    const bool cleared = converted.sensor_y == 0.0 && converted.sensor_x == 0.0 &&
                         !(jsf_file.pings[i].latitude_deg == 0.0 && jsf_file.pings[i].longitude_deg == 0.0);
    recording.jsf.pings_position_cleared += cleared ? 1 : 0;
  }
  return recording;
}

}  // namespace

xtf::XtfSurveyOptions ResolveXtfOptions(const RecordingOptions& args) {
  xtf::XtfSurveyOptions options = args.options;
  options.waterfall.frequency_pair =
      args.frequency == "high" ? xtf::XtfFrequencyPair::kHigh : xtf::XtfFrequencyPair::kLow;
  options.navigation_source = args.navigation == "header"    ? xtf::XtfNavigationSource::kPingHeaders
                              : args.navigation == "packets" ? xtf::XtfNavigationSource::kPackets
                                                             : xtf::XtfNavigationSource::kAuto;
  options.altitude_source = args.altitude == "file"           ? xtf::XtfAltitudeSource::kFile
                            : args.altitude == "bottom-track" ? xtf::XtfAltitudeSource::kBottomTrack
                                                              : xtf::XtfAltitudeSource::kAuto;
  options.line_split.mode =
      args.split == "none" ? xtf::LineSplitMode::kNone : xtf::LineSplitMode::kTurnsAndGaps;
  options.line_split.max_heading_change_rad = args.max_turn_deg * std::numbers::pi / 180.0;
  return options;
}

const char* ToString(RecordingFormat format) {
  return format == RecordingFormat::kJsf ? "JSF (EdgeTech)" : "XTF";
}

RecordingFormat DetectRecordingFormat(const std::filesystem::path& path) {
  std::array<unsigned char, 2> head = {0, 0};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(head.data()), head.size());
  if (in.gcount() >= 1 && head[0] == kXtfFileFormat) return RecordingFormat::kXtf;
  if (in.gcount() == 2 && head == kJsfMarker) return RecordingFormat::kJsf;
  return LowerExtension(path) == ".jsf" ? RecordingFormat::kJsf : RecordingFormat::kXtf;
}

Recording ReadRecording(const std::filesystem::path& path, const RecordingOptions& args) {
  if (DetectRecordingFormat(path) == RecordingFormat::kJsf) return ReadJsfRecording(path, args);
  Recording recording;
  recording.file = xtf::ReadXtf(path);
  if (!args.crs.empty()) xtf::ConvertProjectedNavigation(&recording.file, args.crs);
  return recording;
}

Survey SurveyFromRecordings(const std::vector<std::filesystem::path>& paths, const RecordingOptions& args,
                            std::vector<xtf::XtfFileImport>* imports) {
  std::vector<xtf::XtfFile> files;
  for (const std::filesystem::path& path : paths) files.push_back(ReadRecording(path, args).file);
  return xtf::SurveyFromXtfFiles(std::move(files), ResolveXtfOptions(args), imports);
}

}  // namespace sss::input
