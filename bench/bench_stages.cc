// In-process timings of the heavy stages of `run` on a survey folder, each repeated: the
// canonical images, the keypoints, both mosaics (along DR and along the truth, as `run` draws DR
// and SLAM in one pass) and one mosaic's files. For A/B comparisons of a change to one stage
// (whole-process numbers: bench_speed.py).
//
// Usage: bench_stages SURVEY_DIR [REPEATS [DUMP_PREFIX]]   (default 3 repeats; the survey needs a
// truth trajectory). With DUMP_PREFIX, the two mosaics' intensities are written as raw float32
// (DUMP_PREFIX_dr.f32, DUMP_PREFIX_truth.f32) for comparing two builds cell by cell.

#include <algorithm>
#include <cstdint>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <unistd.h>

#include "sss/core/huge_pages.h"
#include "sss/core/parallel.h"
#include "sss/io/survey_io.h"
#include "sss/match/survey_matcher.h"
#include "sss/mosaic/mosaic.h"
#include "sss/mosaic/mosaic_files.h"

namespace {

double CpuSeconds() {  // user + system time of this process so far
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Runs `body` `repeats` times; prints the fastest and the median wall time, and the least CPU time.
void Time(const char* what, int repeats, const std::function<void()>& body) {
  std::vector<double> seconds, cpu;
  for (int k = 0; k < repeats; ++k) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = CpuSeconds();
    body();
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    cpu.push_back(CpuSeconds() - cpu_start);
  }
  std::sort(seconds.begin(), seconds.end());
  std::printf("  %-40s wall fastest %7.3f s, median %7.3f s; CPU least %7.3f s\n", what, seconds.front(),
              seconds[seconds.size() / 2], *std::min_element(cpu.begin(), cpu.end()));
}

// FNV-1a over an image's bytes: equal outputs give equal hashes (for checking that a faster
// stage draws the same mosaic).
uint64_t Hash(const cv::Mat& image) {
  uint64_t h = 1469598103934665603ull;
  for (int r = 0; r < image.rows; ++r) {
    const uchar* row = image.ptr(r);
    for (size_t k = 0; k < image.cols * image.elemSize(); ++k) h = (h ^ row[k]) * 1099511628211ull;
  }
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SURVEY_DIR [REPEATS [DUMP_PREFIX]]\n", argv[0]);
    return 2;
  }
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  sss::UseHugePagesForLargeImages();  // as the CLI
  const sss::Survey survey = sss::io::ReadSurvey(argv[1]);
  if (!survey.truth) {
    std::fprintf(stderr, "%s: the survey has no truth trajectory\n", argv[1]);
    return 2;
  }
  std::vector<sss::Trajectory> dr;
  for (const sss::Swath& s : survey.swaths) dr.push_back(s.nav);
  std::printf("stages on %s: %zu swaths, %d pings, %d bins per side, %d threads, %d repeats\n", argv[1],
              survey.swaths.size(), survey.NumPings(), survey.sonar.bins_per_side, sss::HardwareThreads(), repeats);
  const sss::match::SurveyMatchOptions options;
  sss::match::CanonicalSwaths made;
  Time("canonical images (all swaths)", repeats, [&] { made = sss::match::MakeCanonicalSwaths(survey, dr, options); });
  std::vector<sss::match::SwathFeatures> features(made.canonical.size());
  Time("keypoints and descriptors (all swaths)", repeats, [&] {
    sss::ParallelFor(0, static_cast<int>(features.size()), [&](int s) {
      features[s] = sss::match::DetectFeatures(made.canonical[s], made.georeferences[s], options.features);
    });
  });
  size_t keypoints = 0;
  for (const sss::match::SwathFeatures& f : features) keypoints += f.keypoints.size();
  std::printf("  (%zu keypoints)\n", keypoints);
  std::vector<sss::image::SwathGeoreference> truth_geos;
  for (size_t s = 0; s < survey.swaths.size(); ++s)
    truth_geos.push_back(sss::image::MakeCanonicalGeoreference(survey.truth->trajectory[s], survey.sonar, options.canonical));
  std::vector<sss::mosaic::Mosaic> both;
  Time("both mosaics (DR, truth), one pass", repeats,
       [&] { both = sss::mosaic::BuildMosaics(made.canonical, {made.georeferences, truth_geos}, {}); });
  std::printf("  (%d x %d cells of %.2f m; intensity hashes %016llx %016llx, coverage %016llx %016llx)\n",
              both[0].grid.cols, both[0].grid.rows, both[0].grid.resolution_m,
              static_cast<unsigned long long>(Hash(both[0].intensity)), static_cast<unsigned long long>(Hash(both[1].intensity)),
              static_cast<unsigned long long>(Hash(both[0].coverage)), static_cast<unsigned long long>(Hash(both[1].coverage)));
  if (argc > 3)
    for (int k = 0; k < 2; ++k) {
      const std::string path = std::string(argv[3]) + (k == 0 ? "_dr.f32" : "_truth.f32");
      std::FILE* f = std::fopen(path.c_str(), "wb");
      if (!f) {
        std::fprintf(stderr, "%s: cannot write\n", path.c_str());
        return 1;
      }
      for (int r = 0; r < both[k].intensity.rows; ++r)
        std::fwrite(both[k].intensity.ptr(r), sizeof(float), both[k].intensity.cols, f);
      std::fclose(f);
    }
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("sss-bench-stages-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  Time("one mosaic's files (2 GeoTIFF, 2 PNG)", repeats,
       [&] { sss::mosaic::WriteMosaicFiles((dir / "mosaic").string(), both[0], survey); });
  std::filesystem::remove_all(dir);
  return 0;
}
