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
#include "sss/xtf/xtf_reader.h"
#include "sss/xtf/xtf_survey.h"
#include "recording.h"

namespace sss::app {

namespace fs = std::filesystem;

void AddSurveyInputOptions(CLI::App& app, SurveyInputArgs& args) {
  app.add_option("input", args.input, "a survey folder, or an XTF or JSF recording")->required()->check(CLI::ExistingPath);
  app.add_option("--trajectory", args.trajectory,
                 "trajectory CSV (docs/formats.md) to use instead of the logged navigation")
      ->check(CLI::ExistingFile);
  app.add_flag("--truth", args.truth, "use the survey's true trajectory (simulated surveys)");
  app.add_option("--bins", args.bins_per_side,
                 "downsample raw pings with more bins per side to this many, by averaging (the paper: 1301); 0 = keep; default 1301")
      ->check(NonNegativeNumber());
  AddXtfOptions(app, args.xtf);
}

Survey LoadSurveyInput(const SurveyInputArgs& args, std::vector<std::string>* notes) {
  Survey survey;
  if (fs::is_directory(args.input)) {
    survey = io::ReadSurvey(args.input);
  } else {
    std::vector<xtf::XtfFileImport> imports;
    survey = SurveyFromRecordings({args.input}, args.xtf, &imports);
    for (const std::string& w : imports.at(0).read_warnings) notes->push_back(args.input + ": " + w);
    for (const std::string& note : imports.at(0).report.notes) notes->push_back(args.input + ": " + note);
  }
  if (args.bins_per_side > 0) survey = image::DownsampleSurvey(std::move(survey), args.bins_per_side);
  return survey;
}

std::vector<Trajectory> ChooseTrajectories(const Survey& survey, const SurveyInputArgs& args,
                                           std::string* label) {
  if (args.truth && !args.trajectory.empty())
    throw InputError("", "--truth", "give either --truth or --trajectory, not both");
  std::vector<Trajectory> out;
  if (args.truth) {
    if (!survey.truth) throw InputError(args.input, "--truth", "the survey has no truth/trajectory.csv");
    *label = "truth";
    return survey.truth->trajectory;
  }
  if (!args.trajectory.empty()) {
    io::TrajectoryCsvOptions options;
    options.expected_swaths = static_cast<int>(survey.swaths.size());
    out = io::ReadTrajectoryCsv(args.trajectory, options);
    out.resize(survey.swaths.size());
    for (size_t s = 0; s < survey.swaths.size(); ++s) {
      if (static_cast<int>(out[s].size()) != survey.swaths[s].NumPings())
        throw InputError(args.trajectory, fmt::format("swath {}", s),
                         fmt::format("expected {} pings (as in the survey), got {}",
                                     survey.swaths[s].NumPings(), out[s].size()));
      // Altitude is part of the measurements, not of the trajectory: keep the logged one when
      // the CSV does not carry it.
      for (size_t p = 0; p < out[s].size(); ++p)
        if (out[s][p].altitude_m == 0.0) out[s][p].altitude_m = survey.swaths[s].nav[p].altitude_m;
    }
    *label = args.trajectory;
    return out;
  }
  out = LoggedNavigation(survey);
  *label = "dead reckoning";
  return out;
}

void PrintNotes(const std::vector<std::string>& notes) {
  for (const std::string& note : notes) std::printf("  note: %s\n", note.c_str());
}

void WriteImageFile(const std::string& path_string, const cv::Mat& image) {
  const fs::path path(path_string);
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  if (extension != ".png" && extension != ".jpg" && extension != ".jpeg")
    throw InputError(path.string(), "--out", "expected a .png or .jpg file name");
  std::vector<uchar> buffer;
  if (!cv::imencode(extension, image, buffer, {cv::IMWRITE_JPEG_QUALITY, 90}))
    throw std::runtime_error("cannot encode " + path.string());
  io::WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(buffer.data()), buffer.size()));
}

}  // namespace sss::app
