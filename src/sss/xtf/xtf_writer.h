#pragma once
// XTF output: a survey as an XTF file, and a copy of a recorded XTF file with its navigation
// replaced by a corrected trajectory. Layouts as read by xtf_reader.h (Triton XTF Rev. 41).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sss/core/survey.h"

namespace sss::xtf {

struct XtfWriteOptions {
  // UNIX epoch seconds (UTC) of survey time 0. nullopt = automatic: 0 when the survey's times
  // are already UNIX times (first ping after 1e9 s, as in surveys imported from XTF), else
  // 2020-01-01T00:00:00Z (simulated surveys count from 0).
  std::optional<double> epoch_of_time_zero_s;

  // Empty when valid, else a description of the first invalid field.
  std::string Check() const;
};

// Writes every swath of `survey`, in order, as one continuous recording: a 1024-byte header with
// a port and a starboard channel (IEEE float samples, SampleFormat 5, so samples are exact) and
// one sonar packet per ping: time (10 ms resolution: the XTF ping clock), latitude/longitude
// (NavUnits 3) from the survey origin, depth = z - origin height, altitude, roll, pitch,
// heading (deg), speed (knots), slant range = sonar.max_range_m, SoundVelocity = half the sound
// speed, port samples far range first. Lever arms are not written (XTF channel offsets use
// vendor axes). Written atomically. Throws std::invalid_argument when the survey has no origin
// or is empty or `options` is invalid; sss::InputError when the file cannot be written.
void WriteXtf(const Survey& survey, const std::filesystem::path& path,
              const XtfWriteOptions& options = {});

// What WriteXtfWithNavigation changed.
struct XtfNavigationExportReport {
  int pings_in_file = 0;    // sonar packets (HeaderType 0) decoded in the source
  int pings_updated = 0;    // of those, navigation replaced
  int pings_unchanged = 0;  // outside every trajectory's time span: kept as recorded
  std::vector<std::string> warnings;  // reader warnings of the source file
};

// Copies `source` to `destination` (atomically), replacing in each sonar ping whose time lies
// within one of `trajectories` (world frame of `origin`, one per swath, time = the ping's UNIX
// time as SurveyFromXtf sets it) the fields SensorYcoordinate, SensorXcoordinate (lat/lon),
// SensorDepth (z - origin height), SensorHeading (yaw, deg in [0, 360)), SensorPitch and
// SensorRoll (deg), from the trajectory interpolated linearly to the ping time (angles along
// the shorter arc). Every other byte is copied unchanged. Throws sss::InputError for an
// unreadable source or unwritable destination, or a source with NavUnits other than 3.
XtfNavigationExportReport WriteXtfWithNavigation(const std::filesystem::path& source,
                                                 const std::filesystem::path& destination,
                                                 const std::vector<Trajectory>& trajectories,
                                                 const GeodeticOrigin& origin);

}  // namespace sss::xtf
