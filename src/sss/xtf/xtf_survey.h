#pragma once
// An sss::Survey from a decoded XTF file: one swath per straight survey line (line_split.h), each
// with its waterfall and per-ping navigation in the world frame of sss::geo::LocalFrame (origin =
// the first valid fix, or the one given in the options).
//
// Navigation rules (each counted or noted in XtfSurveyReport):
//   - NavUnits 3 (latitude/longitude, deg); NavUnits 0 (projected metres in an unstated CRS) is
//     an sss::InputError unless ConvertProjectedNavigation converted it first.
//   - Pings must have strictly increasing time: a ping whose timestamp is not after the last
//     kept ping's (or is invalid) is dropped with a note. Ties are dropped rather than spread,
//     because spreading would invent timing the 10 ms XTF clock never recorded.
//   - A ping "has navigation" when its latitude and longitude are not both 0, are in range, and
//     its depth, altitude, attitude and speed are finite. With XtfNavigationSource::kAuto a ping
//     without navigation in its header takes its position (and, when there are attitude packets,
//     its attitude) from the navigation packets (HeaderType 42, 107; attitude 3, 107)
//     interpolated linearly to its time, when packets no more than max_packet_gap_s apart
//     bracket it; kPackets does so for every ping. Pings without navigation before the
//     first / after the last such ping are dropped; those in between are interpolated linearly
//     in time (heading along the shorter arc).
//   - Positions: real files repeat the last fix for several pings. A fix is taken to be valid at
//     the first ping that carries it; positions are interpolated linearly in time between those
//     pings, and pings after the last fix change keep the last fix.
//   - Position z = SensorDepth (positive down), i.e. the sea surface is taken at ellipsoidal
//     height 0 (the origin's height). Attitude: roll, pitch, heading (deg) -> (roll, pitch, yaw)
//     rad, same signs; yaw wrapped to (-pi, pi]. Speed = SensorSpeed (knots) in m/s; time = the
//     ping timestamp (UNIX epoch seconds, UTC).
//   - Altitude: SensorPrimaryAltitude when it is plausible (finite, > 0 and below the slant range
//     of the last bin), else the bottom-tracked altitude (bottom_track.h); which pings used which
//     is in the report.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sss/core/survey.h"
#include "sss/xtf/bottom_track.h"
#include "sss/xtf/line_split.h"
#include "sss/xtf/xtf_reader.h"
#include "sss/xtf/xtf_waterfall.h"

namespace sss::xtf {

// Where ping positions and attitude come from.
enum class XtfNavigationSource {
  kAuto,         // the ping header; navigation packets for pings whose header has no fix
  kPingHeaders,  // the ping header only
  kPackets       // navigation/attitude packets wherever they bracket the ping
};

// Where the altitude above the seabed comes from.
enum class XtfAltitudeSource {
  kAuto,        // the file's SensorPrimaryAltitude when plausible, else bottom tracking
  kFile,        // the file's SensorPrimaryAltitude always
  kBottomTrack  // bottom tracking always (the file's value where tracking finds nothing)
};

// What a ping's altitude was taken from.
enum class AltitudeOrigin { kFile, kBottomTrack };

struct XtfSurveyOptions {
  // Waterfall resampling. bins_per_side 0 (the default here) = the largest sample count of the
  // drawn port/starboard channels over all pings, so no sample is averaged with its neighbour.
  XtfWaterfallOptions waterfall{.bins_per_side = 0};
  // Fallbacks for sonar metadata the file leaves at 0 (ChanInfo fields are often unset).
  double default_vertical_beam_width_rad = 0.87;      // when ChanInfo BeamWidth <= 0 (~50 deg)
  double default_horizontal_beam_width_rad = 0.0035;  // when HorizBeamAngle <= 0 (~0.2 deg)
  double default_depression_angle_rad = 0.35;  // when ChanInfo TiltAngle is not in (0, 90) deg
  // Used when the recorded SoundVelocity is neither ~750 (half speed) nor ~1500 m/s.
  double default_sound_speed_mps = 1500.0;
  XtfNavigationSource navigation_source = XtfNavigationSource::kAuto;
  // Navigation packets are interpolated only between packets at most this far apart, s.
  double max_packet_gap_s = 2.0;
  XtfAltitudeSource altitude_source = XtfAltitudeSource::kAuto;
  BottomTrackOptions bottom_track;
  LineSplitOptions line_split;
  // World frame origin; nullopt = the first valid fix at height 0. Give the same origin to every
  // file of a multi-file survey.
  std::optional<GeodeticOrigin> origin;

  // Empty when valid, else a description of the first invalid field.
  std::string Check() const;
};

// One survey line found in the file.
struct XtfLineReport {
  std::string name;             // swath name
  std::int64_t first_ping = 0;  // index into XtfFile::pings of its first ping
  std::int64_t last_ping = 0;   // index into XtfFile::pings of its last ping
  int pings = 0;
  double duration_s = 0.0;
  double length_m = 0.0;  // horizontal distance along the track
  // Per ping of the swath: where its altitude came from.
  std::vector<AltitudeOrigin> altitude_origin;
};

// What SurveyFromXtf did with the file's pings.
struct XtfSurveyReport {
  int pings_read = 0;                     // sonar pings in the file (XtfFile::pings)
  int pings_used = 0;                     // rows of all swaths
  int pings_without_navigation = 0;       // pings without navigation in header or packets
  int pings_interpolated = 0;             // of those, interpolated between valid pings (used)
  int pings_navigation_from_packets = 0;  // pings whose position came from navigation packets
  int distinct_fixes = 0;                 // position changes (first ping of each new fix)
  int pings_altitude_from_file = 0;       // used pings with the file's altitude
  int pings_altitude_bottom_tracked = 0;  // used pings with the bottom-tracked altitude
  int pings_in_turns = 0;                 // pings cut out as turns
  int pings_in_short_lines = 0;           // pings of runs too short to be lines (dropped)
  std::vector<XtfLineReport> lines;       // one per swath, in order
  // The navigation of every ping kept (pings_used + pings_in_turns + pings_in_short_lines), in
  // time order, in the survey's world frame, altitude as chosen: the turns and short runs cut
  // out of the swaths keep theirs here. Each swath's nav is the part from its line's first ping.
  Trajectory navigation;
  std::vector<std::string> notes;         // dropped pings, fallbacks, ignored metadata
};

// Builds the survey: one swath per line, named after the file stem (with _01, _02, ... when there
// are several lines); the survey has the stem as its name. Throws sss::InputError naming the file
// when it has no port/starboard channel pair, unsupported navigation units, fewer than two pings
// with navigation and increasing time, no line long enough, or non-finite samples;
// std::invalid_argument when `options` is invalid.
sss::Survey SurveyFromXtf(const XtfFile& file, const XtfSurveyOptions& options,
                          XtfSurveyReport* report = nullptr);

// One input file of SurveyFromXtfFiles: what the reader and the conversion reported.
struct XtfFileImport {
  std::filesystem::path path;
  std::vector<std::string> read_warnings;  // XtfFile::warnings (damage found while reading)
  XtfSurveyReport report;
};

// Several recordings of one survey as one survey: each file is read and converted as above and
// its swaths appended, files in the order of their first ping's time. The first file fixes the
// world origin (unless options.origin is set), the waterfall geometry (bins per side, max range)
// and the sonar description; the survey is named after the first file. Throws sss::InputError as
// ReadXtf and SurveyFromXtf do, naming the file; also when two files have the same name.
sss::Survey SurveyFromXtfFiles(const std::vector<std::filesystem::path>& paths,
                               const XtfSurveyOptions& options,
                               const XtfReadOptions& read_options = {},
                               std::vector<XtfFileImport>* imports = nullptr);

// The recorded navigation of every ping kept from the files of `imports` (as SurveyFromXtfFiles
// returns them, in time order): their XtfSurveyReport::navigation one after the other, all in
// the survey's world frame. Time increases strictly through it.
Trajectory RecordedNavigation(const std::vector<XtfFileImport>& imports);

// The same for files already decoded (e.g. JSF recordings through sss::jsf::JsfAsXtf, or a mix
// of XTF and JSF): each XtfFile's path names it in errors and in the swath names.
sss::Survey SurveyFromXtfFiles(std::vector<XtfFile> files, const XtfSurveyOptions& options,
                               std::vector<XtfFileImport>* imports = nullptr);

// XTF files with NavUnits 0 store easting/northing (m) in a CRS the file does not name. Converts
// every ping's SensorX/SensorY and every navigation packet's position from `crs` (e.g.
// "EPSG:32632") to longitude/latitude in place and sets NavUnits to 3, so the rest of the
// conversion applies. All-zero positions (no fix) stay zero. Returns the number of positions
// converted. Throws sss::InputError naming the file when the CRS is not a projected CRS PROJ
// knows, or a position cannot be converted; does nothing for files already in degrees.
int ConvertProjectedNavigation(XtfFile* file, const std::string& crs);

}  // namespace sss::xtf
