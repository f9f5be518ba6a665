#include "sss/input/survey_source.h"

#include <filesystem>
#include <utility>

#include <fmt/format.h>

#include "sss/core/error.h"
#include "sss/image/downsample.h"
#include "sss/input/recording.h"
#include "sss/io/survey_io.h"
#include "sss/io/trajectory_csv.h"

namespace sss::input {

namespace fs = std::filesystem;

Survey LoadSurvey(const SurveySource& args, std::vector<std::string>* notes, Trajectory* every_ping) {
  Survey survey;
  if (fs::is_directory(args.input)) {
    io::SurveyReadOptions read;
    read.bathymetry = args.bathymetry;
    read.threads = args.threads;
    read.waterfalls = !args.defer_waterfalls;
    survey = io::ReadSurvey(args.input, read);
    if (every_ping) {  // a folder holds only its swaths' pings: every ping is in a swath
      every_ping->clear();
      for (const Swath& swath : survey.swaths) every_ping->insert(every_ping->end(), swath.nav.begin(), swath.nav.end());
    }
  } else {
    std::vector<xtf::XtfFileImport> imports;
    survey = SurveyFromRecordings({args.input}, args.xtf, &imports);
    if (every_ping) *every_ping = xtf::RecordedNavigation(imports);
    for (const std::string& w : imports.at(0).read_warnings) notes->push_back(args.input + ": " + w);
    for (const std::string& note : imports.at(0).report.notes) notes->push_back(args.input + ": " + note);
  }
  if (args.bins_per_side > 0) survey = image::DownsampleSurvey(std::move(survey), args.bins_per_side);
  return survey;
}

cv::Mat_<float> LoadWaterfall(const SurveySource& args, const Survey& survey, int swath) {
  cv::Mat_<float> raw = io::ReadSurveyWaterfall(args.input, swath);
  const int raw_bins = raw.cols / 2;
  return raw_bins > survey.sonar.bins_per_side ? image::DownsampleWaterfall(raw, raw_bins, survey.sonar.bins_per_side)
                                               : raw;
}

std::vector<Trajectory> ChooseTrajectories(const Survey& survey, const SurveySource& args,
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

}  // namespace sss::input
