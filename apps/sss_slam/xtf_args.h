#pragma once
// The options of XTF conversion (sss::xtf::XtfSurveyOptions) as command-line flags, shared by
// import, info and the commands that read XTF files directly.

#include <string>

#include <CLI/CLI.hpp>

#include "sss/xtf/xtf_survey.h"

namespace sss::app {

struct XtfArgs {
  std::string frequency = "low";     // low | high
  std::string navigation = "auto";   // auto | header | packets
  std::string altitude = "auto";     // auto | file | bottom-track
  std::string split = "turns";       // turns | none
  double max_turn_deg = 30.0;        // heading change over the turn window that marks a turn
  std::string crs;                   // projected CRS of NavUnits 0 files (easting/northing); "" = none
  xtf::XtfSurveyOptions options;     // the rest, with the library's defaults
};

// Registers --frequency, --navigation, --altitude, --split, --turn-window, --max-turn,
// --max-gap, --min-line and --min-line-pings on `app`.
void AddXtfOptions(CLI::App& app, XtfArgs& args);

// The conversion options the flags choose (bins_per_side 0: the file's own sample count).
xtf::XtfSurveyOptions ResolveXtfOptions(const XtfArgs& args);

}  // namespace sss::app
