// sss-slam preview INPUT... --out PATH
//   one survey folder, no --swath: --out is a folder with one PNG per swath;
//   otherwise: --out is one PNG with each input's waterfall side by side (XTF/JSF files, or the
//   survey folder's --swath), captioned with the input's name.

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>

#include "commands.h"
#include "sss/input/recording.h"
#include "survey_input.h"
#include "sss/io/atomic_file.h"
#include "sss/io/image_file.h"
#include "sss/core/error.h"
#include "sss/io/survey_io.h"
#include "sss/viz/preview.h"
#include "sss/xtf/xtf_reader.h"
#include "sss/xtf/xtf_waterfall.h"

namespace sss::app {
namespace {

namespace fs = std::filesystem;

struct PreviewArgs {
  std::vector<std::string> inputs;
  std::string out;
  std::optional<int> swath;
  std::string pings;  // "START:COUNT"
  int bins_per_side = 0;
  int max_width_px = 1600;
  int height_px = 900;
};

// Rows [start, start + count) of `waterfall`, as given by --pings.
cv::Mat_<float> SelectPings(const cv::Mat_<float>& waterfall, const std::string& spec,
                            const std::string& input) {
  if (spec.empty()) return waterfall;
  int start = 0, count = 0;
  const size_t colon = spec.find(':');
  const char* begin = spec.data();
  const char* end = spec.data() + spec.size();
  if (colon == std::string::npos ||
      std::from_chars(begin, begin + colon, start).ptr != begin + colon ||
      std::from_chars(begin + colon + 1, end, count).ptr != end || start < 0 || count <= 0)
    throw InputError("", "--pings", "expected START:COUNT with START >= 0 and COUNT > 0, got '" + spec + "'");
  if (start >= waterfall.rows)
    throw InputError(input, "--pings", fmt::format("start ping {} is past the last ping {}", start,
                                                    waterfall.rows - 1));
  return waterfall.rowRange(start, std::min(start + count, waterfall.rows));
}

cv::Mat_<float> RecordingInput(const fs::path& path, int bins_per_side) {
  const xtf::XtfFile file = input::ReadRecording(path, XtfArgs{}).file;
  for (const std::string& warning : file.warnings)
    std::fprintf(stderr, "warning: %s: %s\n", path.c_str(), warning.c_str());
  xtf::XtfWaterfallOptions options;
  if (bins_per_side > 0) {
    options.bins_per_side = bins_per_side;
  } else {  // native resolution: the largest sample count of any channel
    int samples = 1;
    for (const xtf::XtfSonarPing& ping : file.pings)
      for (const xtf::XtfPingChannel& channel : ping.channels)
        samples = std::max(samples, static_cast<int>(channel.samples.size()));
    options.bins_per_side = samples;
  }
  return xtf::XtfWaterfall(file, options);
}

int RunPreview(const PreviewArgs& args) {
  viz::WaterfallPreviewOptions options;
  options.max_width_px = args.max_width_px;
  if (args.inputs.size() == 1 && fs::is_directory(args.inputs[0]) && !args.swath) {
    const Survey survey = io::ReadSurvey(args.inputs[0]);
    io::CreateOutputFolder(args.out);
    for (const Swath& swath : survey.swaths)
      io::WriteImageFile((fs::path(args.out) / (swath.name + ".png")).string(),
               viz::RenderWaterfallPreview(SelectPings(swath.waterfall, args.pings, swath.name), options));
    std::printf("preview: wrote %zu waterfall previews of %s to %s/\n", survey.swaths.size(),
                args.inputs[0].c_str(), args.out.c_str());
    return 0;
  }
  std::vector<cv::Mat> images;
  std::vector<std::string> captions;
  for (const std::string& input : args.inputs) {
    cv::Mat_<float> waterfall;
    std::string caption = fs::path(input).filename().string();
    if (fs::is_directory(input)) {
      const Survey survey = io::ReadSurvey(input);
      const int index = args.swath.value_or(0);
      if (index < 0 || index >= static_cast<int>(survey.swaths.size()))
        throw InputError(input, "--swath", fmt::format("expected a swath index in [0, {}], got {}",
                                                        survey.swaths.size() - 1, index));
      waterfall = SelectPings(survey.swaths[index].waterfall, args.pings, input);
      caption = fmt::format("{} ({}, {})", survey.name, survey.swaths[index].name, survey.sonar.model);
    } else {
      waterfall = RecordingInput(input, args.bins_per_side);
    }
    images.push_back(viz::RenderWaterfallPreview(waterfall, options));
    captions.push_back(fmt::format("{}: {} pings", caption, waterfall.rows));
  }
  // Wide waterfalls (few pings) stack better one above the other.
  viz::MontageOptions montage;
  const bool wide = std::all_of(images.begin(), images.end(), [](const cv::Mat& m) { return m.cols > m.rows; });
  montage.layout = wide ? viz::MontageLayout::kColumn : viz::MontageLayout::kRow;
  montage.size_px = wide ? args.max_width_px : args.height_px;
  const cv::Mat picture = images.size() == 1 ? images[0] : viz::Montage(images, captions, montage);
  io::WriteImageFile(args.out, picture);
  std::printf("preview: wrote %s (%zu input%s, %d x %d px)\n", args.out.c_str(), args.inputs.size(),
              args.inputs.size() == 1 ? "" : "s side by side", picture.cols, picture.rows);
  return 0;
}

}  // namespace

CommandRunner RegisterPreview(CLI::App& app) {
  auto args = std::make_shared<PreviewArgs>();
  app.add_option("inputs", args->inputs, "XTF or JSF recordings and/or survey folders")
      ->required()
      ->check(CLI::ExistingPath);
  app.add_option("--out", args->out,
                 "PNG or JPEG file; or a folder when the only input is a survey folder and --swath is not given")
      ->required();
  app.add_option("--swath", args->swath, "survey folders: the swath index to draw; default: all (one input) or 0");
  app.add_option("--pings", args->pings, "survey folders: draw only pings START:COUNT of each swath; default: all");
  app.add_option("--bins", args->bins_per_side,
                 "XTF/JSF: bins per side of the waterfall; default 0 = the file's own sample count")
      ->check(NonNegativeNumber());
  app.add_option("--max-width", args->max_width_px, "largest width of one preview, px; default 1600")
      ->check(PositiveNumber());
  app.add_option("--height", args->height_px, "height of side-by-side pictures of tall waterfalls, px; default 900")
      ->check(PositiveNumber());
  return [args] { return RunPreview(*args); };
}

}  // namespace sss::app
