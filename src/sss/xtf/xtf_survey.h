#pragma once
// An sss::Survey from a decoded XTF file: one swath (the whole file), its waterfall and per-ping
// navigation in the world frame of sss::geo::LocalFrame (origin = the first valid fix).
//
// Navigation rules (each counted or noted in XtfSurveyReport):
//   - Only NavUnits 3 (latitude/longitude, deg) is supported; NavUnits 0 (projected metres in an
//     unstated CRS) is an sss::InputError.
//   - Pings must have strictly increasing time: a ping whose timestamp is not after the last
//     kept ping's (or is invalid) is dropped with a note. Ties are dropped rather than spread,
//     because spreading would invent timing the 10 ms XTF clock never recorded.
//   - A ping "has navigation" when its latitude and longitude are not both 0, are in range, and
//     its depth, altitude, attitude and speed are finite. Pings without navigation before the
//     first / after the last such ping are dropped; those in between are interpolated linearly
//     in time (heading along the shorter arc).
//   - Positions: real files repeat the last fix for several pings. A fix is taken to be valid at
//     the first ping that carries it; positions are interpolated linearly in time between those
//     pings, and pings after the last fix change keep the last fix.
//   - Position z = SensorDepth (positive down), i.e. the sea surface is taken at ellipsoidal
//     height 0 (the origin's height). Attitude: roll, pitch, heading (deg) -> (roll, pitch, yaw)
//     rad, same signs; yaw wrapped to (-pi, pi]. Altitude = SensorPrimaryAltitude; speed =
//     SensorSpeed (knots) in m/s; time = the ping timestamp (UNIX epoch seconds, UTC).

#include <string>
#include <vector>

#include "sss/core/survey.h"
#include "sss/xtf/xtf_reader.h"
#include "sss/xtf/xtf_waterfall.h"

namespace sss::xtf {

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

  // Empty when valid, else a description of the first invalid field.
  std::string Check() const;
};

// What SurveyFromXtf did with the file's pings.
struct XtfSurveyReport {
  int pings_read = 0;                // sonar pings in the file (XtfFile::pings)
  int pings_used = 0;                // rows of the swath
  int pings_without_navigation = 0;  // pings with all-zero/invalid navigation (dropped or not)
  int pings_interpolated = 0;        // of those, interpolated between valid pings (used)
  int distinct_fixes = 0;            // position changes (first ping of each new fix)
  std::vector<std::string> notes;    // dropped pings, fallbacks, ignored metadata
};

// Builds the survey (one swath named after the file stem; the survey has the same name, origin =
// the first valid fix at height 0). Throws sss::InputError naming the file when it has no
// port/starboard channel pair, unsupported navigation units, fewer than two pings with
// navigation and increasing time, or non-finite samples; std::invalid_argument when `options`
// is invalid.
sss::Survey SurveyFromXtf(const XtfFile& file, const XtfSurveyOptions& options,
                          XtfSurveyReport* report = nullptr);

}  // namespace sss::xtf
