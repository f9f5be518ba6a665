#pragma once
// What the commands that read a survey share: a survey folder or a recording (XTF or JSF) as input, and the
// choice of trajectory (logged DR, the truth, or a trajectory CSV).

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sss/core/survey.h"
#include "xtf_args.h"

namespace sss::app {

struct SurveyInputArgs {
  std::string input;       // survey folder, or XTF or JSF file
  std::string trajectory;  // trajectory CSV replacing the logged navigation
  bool truth = false;      // use truth/trajectory.csv
  int bins_per_side = 1301;  // downsample raw pings to at most this many bins per side (the paper: 1301); 0 = keep
  XtfArgs xtf;               // conversion of XTF input
};

// Registers INPUT, --trajectory, --truth, --bins and the XTF conversion options on `app`.
void AddSurveyInputOptions(CLI::App& app, SurveyInputArgs& args);

// Reads the input (survey folder, or an XTF/JSF file converted on the fly), downsampled if asked.
// Notes about the conversion (dropped pings, defaults used) are appended to `notes`.
Survey LoadSurveyInput(const SurveyInputArgs& args, std::vector<std::string>* notes);

// Prints notes as "  note: ..." lines (stdout, with the command's summary).
void PrintNotes(const std::vector<std::string>& notes);

// The trajectory of every swath the args choose ("dr", "truth" or the CSV path in `label`).
std::vector<Trajectory> ChooseTrajectories(const Survey& survey, const SurveyInputArgs& args,
                                           std::string* label);

// Writes a PNG/JPEG (by extension) atomically.
void WriteImageFile(const std::string& path, const cv::Mat& image);

}  // namespace sss::app
