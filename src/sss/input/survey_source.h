#pragma once
// Where a survey comes from: a survey folder, or a side-scan recording (XTF or JSF) converted on
// the fly; and which trajectory to use along it (the logged DR, the truth, or a trajectory CSV).

#include <string>
#include <vector>

#include "sss/core/survey.h"
#include "sss/input/recording.h"

namespace sss::input {

struct SurveySource {
  std::string input;         // survey folder, or XTF or JSF file
  std::string trajectory;    // trajectory CSV replacing the logged navigation; "" = the logged one
  bool truth = false;        // use truth/trajectory.csv instead (simulated surveys)
  int bins_per_side = 1301;  // downsample raw pings to at most this many bins per side (the paper: 1301); 0 = keep
  RecordingOptions xtf;      // conversion of XTF/JSF input
  bool bathymetry = true;    // survey folders: read the bathymetry grid if there is one
  int threads = 0;           // survey folders: waterfalls decoded at once, 0 = all cores
  // Survey folders: leave the waterfalls unread (LoadWaterfall reads one when it is needed);
  // recordings (XTF, JSF) are decoded whole regardless.
  bool defer_waterfalls = false;
};

// Reads the input (survey folder, or an XTF/JSF file converted on the fly), downsampled if asked.
// Notes about the conversion (dropped pings, defaults used) are appended to `notes`. Bad input
// is an sss::InputError naming the file. `every_ping` (optional) gets the recorded navigation of
// every ping in time order: for a recording, the turn and gap pings left out of the swaths too;
// for a folder, its swaths' pings.
Survey LoadSurvey(const SurveySource& source, std::vector<std::string>* notes, Trajectory* every_ping = nullptr);

// Swath `swath`'s waterfall, for a survey LoadSurvey read with defer_waterfalls from a folder:
// read and downsampled to the survey's bins as LoadSurvey would have. InputErrors name the file.
cv::Mat_<float> LoadWaterfall(const SurveySource& source, const Survey& survey, int swath);

// The trajectory of every swath `source` chooses; `label` gets "dead reckoning", "truth" or the
// CSV path.
std::vector<Trajectory> ChooseTrajectories(const Survey& survey, const SurveySource& source, std::string* label);

}  // namespace sss::input
