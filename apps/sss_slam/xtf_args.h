#pragma once
// The options of XTF conversion (sss::xtf::XtfSurveyOptions) as command-line flags, shared by
// import, info and the commands that read XTF files directly.

#include <CLI/CLI.hpp>

#include "sss/input/recording.h"

namespace sss::app {

using XtfArgs = input::RecordingOptions;

// Registers --frequency, --navigation, --altitude, --split, --turn-window, --max-turn,
// --max-gap, --min-line and --min-line-pings on `app`.
void AddXtfOptions(CLI::App& app, XtfArgs& args);

using input::ResolveXtfOptions;

}  // namespace sss::app
