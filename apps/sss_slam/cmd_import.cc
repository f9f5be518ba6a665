// sss-slam import FILE... --out SURVEY: converts XTF or JSF recordings into a survey folder (one
// swath per survey line; see docs/formats.md).
// sss-slam import --reference-layout DIR --out SURVEY: converts the paper's reference-code input
// layout (sss/io/reference_layout.h); its annotations go to SURVEY/annotations.csv.

#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "sss/image/downsample.h"
#include "sss/core/error.h"
#include "sss/io/reference_layout.h"
#include "sss/io/survey_io.h"
#include "sss/xtf/xtf_survey.h"
#include "sss/input/recording.h"
#include "survey_input.h"
#include "xtf_args.h"

namespace sss::app {
namespace {

struct ImportArgs {
  std::vector<std::string> inputs;
  std::string reference_layout;  // folder of the reference-code layout, instead of recordings
  std::string out;
  int bins_per_side = 1301;
  XtfArgs xtf;
  io::ReferenceLayoutOptions layout;
};

int RunReferenceLayoutImport(const ImportArgs& args) {
  io::ReferenceLayoutImport layout = io::ReadReferenceLayout(args.reference_layout, args.layout);
  Survey& survey = layout.survey;
  if (args.bins_per_side > 0 && args.bins_per_side < survey.sonar.bins_per_side) {
    // Downsampling moves every annotated pixel to the column of the same slant range.
    const SonarDescription raw = survey.sonar;
    survey = image::DownsampleSurvey(std::move(survey), args.bins_per_side);
    auto rebin = [&](double column) {
      return survey.sonar.ColumnOfSlantRange(raw.SlantRangeOfColumn(column), raw.SideOfColumn(column));
    };
    for (io::ReferenceAnnotation& a : layout.annotations) {
      a.bin_a = rebin(a.bin_a);
      a.bin_b = rebin(a.bin_b);
    }
  }
  io::SurveyWriteOptions write_options;
  if (!layout.annotations.empty()) {
    write_options.extra_text_files["annotations.csv"] = io::AnnotationsCsvText(layout.annotations);
  }
  io::WriteSurvey(survey, args.out, write_options);
  std::printf("import: wrote survey '%s' to %s: %zu swath(s), %d pings, %d bins per side, max range %.2f m, %zu annotation(s)%s\n",
              survey.name.c_str(), args.out.c_str(), survey.swaths.size(), survey.NumPings(),
              survey.sonar.bins_per_side, survey.sonar.max_range_m, layout.annotations.size(),
              layout.annotations.empty() ? "" : " in annotations.csv");
  PrintNotes(layout.notes);
  return 0;
}

int RunImport(const ImportArgs& args) {
  if (args.inputs.empty() == args.reference_layout.empty()) {
    throw InputError("", "", "give either recordings (FILE...) or --reference-layout DIR");
  }
  if (!args.reference_layout.empty()) return RunReferenceLayoutImport(args);
  std::vector<std::filesystem::path> paths(args.inputs.begin(), args.inputs.end());
  std::vector<xtf::XtfFileImport> imports;
  Survey survey = input::SurveyFromRecordings(paths, args.xtf, &imports);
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
      ->check(CLI::ExistingFile);
  app.add_option("--reference-layout", args->reference_layout,
                 "instead of recordings: a folder in the paper's reference-code layout (image/, pose/, "
                 "altitude/, groundrange/, optional annotation/)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--ping-rate", args->layout.ping_rate_hz,
                 "reference layout: pings per second (the layout has no times), Hz; default 4")
      ->check(PositiveNumber());
  app.add_option("--line-gap", args->layout.line_gap_s,
                 "reference layout: time between the end of one line and the start of the next, s; default 60")
      ->check(PositiveNumber());
  app.add_option("--out", args->out, "output survey folder (replaced if it holds a survey or is empty)")->required();
  app.add_option("--bins", args->bins_per_side,
                 "downsample pings with more bins per side to this many, by averaging (the paper: 1301); 0 = keep; default 1301")
      ->check(NonNegativeNumber());
  AddXtfOptions(app, args->xtf);
  return [args] { return RunImport(*args); };
}

}  // namespace sss::app
