#pragma once
// What the commands that read a survey share: a survey folder or a recording (XTF or JSF) as input, and the
// choice of trajectory (logged DR, the truth, or a trajectory CSV).

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sss/core/survey.h"
#include "sss/input/survey_source.h"
#include "xtf_args.h"

namespace sss::app {

using SurveyInputArgs = input::SurveySource;

// Registers INPUT, --trajectory, --truth, --bins and the XTF conversion options on `app`.
// Returns the INPUT option (required; a command may relax that, e.g. for --print-config).
CLI::Option* AddSurveyInputOptions(CLI::App& app, SurveyInputArgs& args);

inline Survey LoadSurveyInput(const SurveyInputArgs& args, std::vector<std::string>* notes) {
  return input::LoadSurvey(args, notes);
}
using input::ChooseTrajectories;

// Prints notes as "  note: ..." lines (stdout, with the command's summary).
void PrintNotes(const std::vector<std::string>& notes);

}  // namespace sss::app
