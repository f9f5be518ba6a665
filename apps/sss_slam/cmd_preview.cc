// sss-slam preview INPUT --out PATH: waterfall previews of an XTF file or a survey folder.

#include <cstdio>
#include <filesystem>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "commands.h"
#include "sss/core/error.h"
#include "sss/io/atomic_file.h"
#include "sss/io/survey_io.h"
#include "sss/viz/preview.h"
#include "sss/xtf/xtf_reader.h"
#include "sss/xtf/xtf_waterfall.h"

namespace sss::app {
namespace {

namespace fs = std::filesystem;

struct PreviewArgs {
  std::string input;
  std::string out;
  int bins_per_side = 0;
  int max_width_px = 1600;
};

void WritePng(const fs::path& path, const cv::Mat& image) {
  std::vector<uchar> buffer;
  if (!cv::imencode(".png", image, buffer)) throw std::runtime_error("cannot encode " + path.string());
  io::WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(buffer.data()), buffer.size()));
}

int RunPreview(const PreviewArgs& args) {
  viz::WaterfallPreviewOptions options;
  options.max_width_px = args.max_width_px;
  const fs::path input(args.input);
  if (fs::is_directory(input)) {
    const Survey survey = io::ReadSurvey(input);
    fs::create_directories(args.out);
    for (const Swath& swath : survey.swaths)
      WritePng(fs::path(args.out) / (swath.name + ".png"),
               viz::RenderWaterfallPreview(swath.waterfall, options));
    std::printf("preview: wrote %zu waterfall previews of %s to %s/\n", survey.swaths.size(),
                args.input.c_str(), args.out.c_str());
    return 0;
  }
  const xtf::XtfFile file = xtf::ReadXtf(input);
  for (const std::string& warning : file.warnings) std::fprintf(stderr, "warning: %s\n", warning.c_str());
  xtf::XtfWaterfallOptions waterfall_options;
  if (args.bins_per_side > 0) {
    waterfall_options.bins_per_side = args.bins_per_side;
  } else {
    // Native resolution: the largest sample count of any channel.
    int samples = 0;
    for (const xtf::XtfSonarPing& ping : file.pings)
      for (const xtf::XtfPingChannel& channel : ping.channels)
        samples = std::max(samples, static_cast<int>(channel.samples.size()));
    waterfall_options.bins_per_side = std::max(samples, 1);
  }
  xtf::XtfWaterfallSummary summary;
  const cv::Mat_<float> waterfall = xtf::XtfWaterfall(file, waterfall_options, &summary);
  WritePng(args.out, viz::RenderWaterfallPreview(waterfall, options));
  std::printf("preview: wrote %s (%d pings x %d bins per side, %.2f m range, %lld pings skipped)\n",
              args.out.c_str(), waterfall.rows, waterfall_options.bins_per_side, summary.max_range_m,
              static_cast<long long>(summary.pings_skipped));
  return 0;
}

}  // namespace

CommandRunner RegisterPreview(CLI::App& app) {
  auto args = std::make_shared<PreviewArgs>();
  app.add_option("input", args->input, "an XTF file or a survey folder")->required()->check(CLI::ExistingPath);
  app.add_option("--out", args->out, "PNG file (XTF input) or folder (survey input)")->required();
  app.add_option("--bins", args->bins_per_side,
                 "XTF: bins per side of the waterfall; default 0 = the file's own sample count")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-width", args->max_width_px, "largest preview width, px; default 1600")
      ->check(CLI::PositiveNumber);
  return [args] { return RunPreview(*args); };
}

}  // namespace sss::app
