#pragma once
// Side-scan recordings as the CLI reads them: XTF or EdgeTech JSF, told apart by content (an
// XTF file starts with FileFormat 0x7B, a JSF file with the message marker bytes 01 16), else by
// the extension (.jsf in any case = JSF, anything else = XTF, whose reader then names what is
// wrong). JSF recordings become the XTF structures (sss::jsf::JsfAsXtf), so every command and
// the conversion to a survey treat both alike.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "sss/xtf/xtf_reader.h"
#include "sss/xtf/xtf_survey.h"

namespace sss::input {

// How side-scan recordings are read and converted into a survey (the CLI's XTF/JSF flags).
struct RecordingOptions {
  std::string frequency = "low";     // low | high: side-scan channel pair (XTF) or subsystem (JSF)
  std::string navigation = "auto";   // auto | header | packets
  std::string altitude = "auto";     // auto | file | bottom-track
  std::string split = "turns";       // turns | none
  double max_turn_deg = 30.0;        // heading change over the turn window that marks a turn, deg
  std::string crs;                   // projected CRS of NavUnits 0 files (easting/northing); "" = none
  xtf::XtfSurveyOptions options;     // the rest, with the library's defaults
};

// The conversion options `options` chooses (bins_per_side 0: the file's own sample count).
xtf::XtfSurveyOptions ResolveXtfOptions(const RecordingOptions& options);

enum class RecordingFormat { kXtf, kJsf };

// "XTF" or "JSF (EdgeTech)".
const char* ToString(RecordingFormat format);

// The format of the file at `path` (content first, then extension). Does not validate the file.
RecordingFormat DetectRecordingFormat(const std::filesystem::path& path);

// What a JSF file held beyond the pings converted (for info).
struct JsfSummary {
  std::map<int, std::int64_t> message_counts;       // message type -> count
  std::map<int, std::int64_t> pings_per_subsystem;  // side-scan subsystem -> paired pings
  std::int64_t unpaired_messages = 0;
  int subsystem = -1;  // the subsystem converted; -1 when there is no side-scan ping
  int pings_position_cleared = 0;  // pings whose message-80 position was not at ping time
};

struct Recording {
  RecordingFormat format = RecordingFormat::kXtf;
  xtf::XtfFile file;  // the XTF file, or the JSF pings of one subsystem as XTF
  JsfSummary jsf;     // JSF only
};

// Reads `path` in its format. For JSF, --frequency picks the subsystem (low = the lowest
// side-scan subsystem, high = the highest) and --navigation header keeps every message-80
// position (otherwise only those valid at ping time, see sss::jsf::JsfPingPosition). Throws
// sss::InputError as the readers do.
Recording ReadRecording(const std::filesystem::path& path, const RecordingOptions& options);

// Reads and converts recordings of one survey (XTF and JSF, mixed) as
// sss::xtf::SurveyFromXtfFiles does.
Survey SurveyFromRecordings(const std::vector<std::filesystem::path>& paths, const RecordingOptions& options,
                            std::vector<xtf::XtfFileImport>* imports);

}  // namespace sss::input
