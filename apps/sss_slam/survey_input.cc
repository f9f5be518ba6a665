#include "survey_input.h"

#include "commands.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include "sss/core/error.h"
#include "sss/image/downsample.h"
#include "sss/io/atomic_file.h"
#include "sss/io/survey_io.h"
#include "sss/io/trajectory_csv.h"

namespace sss::app {

namespace fs = std::filesystem;

CLI::Option* AddSurveyInputOptions(CLI::App& app, SurveyInputArgs& args) {
  CLI::Option* input =
      app.add_option("input", args.input, "a survey folder, or an XTF or JSF recording")->required()->check(CLI::ExistingPath);
  app.add_option("--trajectory", args.trajectory,
                 "trajectory CSV (docs/formats.md) to use instead of the logged navigation")
      ->check(CLI::ExistingFile);
  app.add_flag("--truth", args.truth, "use the survey's true trajectory (simulated surveys)");
  app.add_option("--bins", args.bins_per_side,
                 "downsample raw pings with more bins per side to this many, by averaging (the paper: 1301); 0 = keep; default 1301")
      ->check(NonNegativeNumber());
  AddXtfOptions(app, args.xtf);
  return input;
}

void PrintNotes(const std::vector<std::string>& notes) {
  for (const std::string& note : notes) std::printf("  note: %s\n", note.c_str());
}

}  // namespace sss::app
