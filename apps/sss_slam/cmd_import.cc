// sss-slam import FILE... --out SURVEY: converts XTF or JSF recordings into a survey folder (one
// swath per survey line; see docs/formats.md).

#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "sss/image/downsample.h"
#include "sss/io/survey_io.h"
#include "sss/xtf/xtf_survey.h"
#include "recording.h"
#include "survey_input.h"
#include "xtf_args.h"

namespace sss::app {
namespace {

struct ImportArgs {
  std::vector<std::string> inputs;
  std::string out;
  int bins_per_side = 1301;
  XtfArgs xtf;
};

int RunImport(const ImportArgs& args) {
  std::vector<std::filesystem::path> paths(args.inputs.begin(), args.inputs.end());
  std::vector<xtf::XtfFileImport> imports;
  Survey survey = SurveyFromRecordings(paths, args.xtf, &imports);
  if (args.bins_per_side > 0) survey = image::DownsampleSurvey(std::move(survey), args.bins_per_side);
  io::WriteSurvey(survey, args.out);
  std::printf("import: wrote survey '%s' to %s: %zu swath(s), %d pings, %d bins per side, max range %.2f m\n",
              survey.name.c_str(), args.out.c_str(), survey.swaths.size(), survey.NumPings(),
              survey.sonar.bins_per_side, survey.sonar.max_range_m);
  std::vector<std::string> notes;
  for (const xtf::XtfFileImport& import : imports) {
    const std::string name = import.path.string();
    std::printf("  %s: %d of %d pings used in %zu line(s); altitude from the file for %d, bottom tracking for %d\n",
                name.c_str(), import.report.pings_used, import.report.pings_read,
                import.report.lines.size(), import.report.pings_altitude_from_file,
                import.report.pings_altitude_bottom_tracked);
    for (const std::string& w : import.read_warnings) notes.push_back(name + ": " + w);
    for (const std::string& n : import.report.notes) notes.push_back(name + ": " + n);
  }
  PrintNotes(notes);
  return 0;
}

}  // namespace

CommandRunner RegisterImport(CLI::App& app) {
  auto args = std::make_shared<ImportArgs>();
  app.add_option("files", args->inputs, "XTF or JSF recordings of one survey (any order; sorted by time)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", args->out, "output survey folder (replaced if it holds a survey or is empty)")->required();
  app.add_option("--bins", args->bins_per_side,
                 "downsample pings with more bins per side to this many, by averaging (the paper: 1301); 0 = keep; default 1301")
      ->check(NonNegativeNumber());
  AddXtfOptions(app, args->xtf);
  return [args] { return RunImport(*args); };
}

}  // namespace sss::app
