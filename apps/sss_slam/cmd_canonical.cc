// sss-slam canonical INPUT --out DIR: canonical images (ground range, corrected intensity) and
// their masks, one PNG each per swath.

#include <cstdio>
#include <filesystem>

#include "commands.h"
#include "front_end_args.h"
#include "survey_input.h"
#include "sss/io/atomic_file.h"
#include "sss/io/image_file.h"
#include "sss/image/canonical.h"

namespace sss::app {
namespace {

namespace fs = std::filesystem;

struct CanonicalArgs {
  SurveyInputArgs input;
  FrontEndArgs front_end;
  std::string out;
};

int RunCanonical(const CanonicalArgs& args) {
  std::vector<std::string> notes;
  const Survey survey = LoadSurveyInput(args.input, &notes);
  std::string label;
  const std::vector<Trajectory> trajectories = ChooseTrajectories(survey, args.input, &label);
  const image::CanonicalOptions options = ResolveCanonicalOptions(args.front_end, survey);
  io::CreateOutputFolder(args.out);
  int usable_percent_sum = 0;
  for (size_t s = 0; s < survey.swaths.size(); ++s) {
    const image::SwathGeoreference geo = image::MakeCanonicalGeoreference(
        trajectories[s], survey.sonar, options, survey.bathymetry ? &*survey.bathymetry : nullptr);
    const image::CanonicalSwath c = image::MakeCanonical(survey.swaths[s], survey.sonar, geo, options);
    io::WriteImageFile((fs::path(args.out) / (survey.swaths[s].name + ".png")).string(), image::Image8(c, options));
    io::WriteImageFile((fs::path(args.out) / (survey.swaths[s].name + "_mask.png")).string(), c.mask);
    usable_percent_sum += static_cast<int>(100.0 * cv::countNonZero(c.mask) / c.mask.total());
  }
  const RangeAxis axis = image::CanonicalGroundAxis(survey.sonar, options);
  std::printf("canonical: wrote %zu canonical images and masks to %s/ (%d ground bins of %.3f m per side, "
              "%d %% of pixels usable on average)\n",
              survey.swaths.size(), args.out.c_str(), axis.bins_per_side, axis.bin_size_m,
              survey.swaths.empty() ? 0 : usable_percent_sum / static_cast<int>(survey.swaths.size()));
  PrintNotes(notes);
  return 0;
}

}  // namespace

CommandRunner RegisterCanonical(CLI::App& app) {
  auto args = std::make_shared<CanonicalArgs>();
  AddSurveyInputOptions(app, args->input);
  AddFrontEndOptions(app, args->front_end);
  app.add_option("--out", args->out, "output folder: <swath>.png and <swath>_mask.png")->required();
  return [args] { return RunCanonical(*args); };
}

}  // namespace sss::app
