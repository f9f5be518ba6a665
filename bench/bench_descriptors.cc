// SIFT descriptors of the run's keypoints, swath by swath: our DescribeSift (AVX2 and the scalar
// loop) against OpenCV's SIFT::compute on the same matching images and keypoints, on one core and
// on all cores (best of ROUNDS, ms per swath), and how many descriptor bytes agree.
//
// Usage: bench_descriptors SSS_SLAM_BINARY [PRESET] [SEED] [ROUNDS]

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "child_process.h"
#include "sss/core/parallel.h"
#include "sss/image/canonical.h"
#include "sss/io/survey_io.h"
#include "sss/match/features.h"
#include "sss/match/sift_descriptor.h"

namespace {

// Best of `rounds` runs of `f`, in ms.
double BestMs(int rounds, const std::function<void()>& f) {
  double best = 1e300;
  for (int k = 0; k < rounds; ++k) {
    const auto start = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SSS_SLAM_BINARY [PRESET] [SEED] [ROUNDS]\n", argv[0]);
    return 2;
  }
  const std::string binary = argv[1];
  const std::string preset = argc > 2 ? argv[2] : "paper";
  const std::string seed = argc > 3 ? argv[3] : "1";
  const int rounds = argc > 4 ? std::max(1, std::atoi(argv[4])) : 3;
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("sss-bench-descriptors-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string survey_dir = (dir / "survey").string();
  if (sss::bench::RunChild({binary, "simulate", "--preset", preset, "--seed", seed, "--no-previews", "--out",
                            survey_dir}).exit_code != 0) {
    std::fprintf(stderr, "simulate failed\n");
    return 1;
  }
  const sss::Survey survey = sss::io::ReadSurvey(survey_dir);
  fs::remove_all(dir);
  const int cores = sss::HardwareThreads();
  std::printf("SIFT descriptors on '%s' (seed %s), %zu swaths, best of %d, %d cores:\n", preset.c_str(), seed.c_str(),
              survey.swaths.size(), rounds, cores);
  std::printf("  %-5s %9s %11s | one core [ms]: %8s %8s %8s | %d cores [ms]: %8s %8s | %s\n", "swath", "keypoints",
              "image [px]", "OpenCV", "ours", "scalar", cores, "OpenCV", "ours", "share of bytes equal to OpenCV's");
  const sss::image::CanonicalOptions canonical_options;
  const sss::match::FeatureOptions feature_options;
  double total[5] = {0, 0, 0, 0, 0};
  long bytes = 0, equal = 0, rows = 0, rows_equal = 0;
  int max_diff = 0;
  for (size_t s = 0; s < survey.swaths.size(); ++s) {
    const sss::image::SwathGeoreference geo =
        sss::image::MakeCanonicalGeoreference(survey.swaths[s].nav, survey.sonar, canonical_options);
    const sss::image::CanonicalSwath canonical =
        sss::image::MakeCanonical(survey.swaths[s], survey.sonar, geo, canonical_options);
    // The run's keypoints, back in matching-image columns (DetectFeatures returns canonical ones).
    const sss::match::MatchingImage m = sss::match::MakeMatchingImage(canonical, geo, feature_options);
    std::vector<cv::KeyPoint> keypoints = sss::match::DetectFeatures(canonical, geo, feature_options).keypoints;
    for (cv::KeyPoint& kp : keypoints) {
      kp.pt.x = static_cast<float>((kp.pt.x + 0.5 - m.bins_per_side) / m.across_factor + m.columns_per_side - 0.5);
      kp.octave = 0;
    }
    cv::Mat opencv, ours, scalar;
    auto opencv_sift = [&] { cv::SIFT::create(0, 3, 0.04, 10.0, 1.6, CV_8U)->compute(m.image, keypoints, opencv); };
    sss::match::SiftDescriptorOptions one, scalar_one, all;
    one.threads = 1;
    scalar_one.threads = 1;
    scalar_one.simd = false;
    all.threads = 0;
    double ms[5];
    cv::setNumThreads(1);
    ms[0] = BestMs(rounds, opencv_sift);
    ms[1] = BestMs(rounds, [&] { ours = sss::match::DescribeSift(m.image, keypoints, one); });
    ms[2] = BestMs(rounds, [&] { scalar = sss::match::DescribeSift(m.image, keypoints, scalar_one); });
    cv::setNumThreads(cores);
    ms[3] = BestMs(rounds, opencv_sift);
    ms[4] = BestMs(rounds, [&] { ours = sss::match::DescribeSift(m.image, keypoints, all); });
    for (int k = 0; k < 5; ++k) total[k] += ms[k];
    long swath_equal = 0;
    for (int r = 0; r < ours.rows; ++r) {
      bool same_row = true;
      for (int c = 0; c < ours.cols; ++c) {
        const int d = std::abs(static_cast<int>(ours.at<uchar>(r, c)) - static_cast<int>(opencv.at<uchar>(r, c)));
        max_diff = std::max(max_diff, d);
        swath_equal += d == 0;
        same_row = same_row && d == 0;
      }
      rows_equal += same_row;
    }
    bytes += static_cast<long>(ours.total()), equal += swath_equal, rows += ours.rows;
    const bool scalar_same = cv::norm(ours, scalar, cv::NORM_INF) == 0.0;
    std::printf("  %-5zu %9zu %5dx%-5d | %22.1f %8.1f %8.1f | %24.1f %8.1f | %.5f%s\n", s, keypoints.size(), m.image.cols,
                m.image.rows, ms[0], ms[1], ms[2], ms[3], ms[4],
                ours.total() ? static_cast<double>(swath_equal) / static_cast<double>(ours.total()) : 1.0,
                scalar_same ? "" : "  (scalar differs!)");
  }
  std::printf("  all   | one core: OpenCV %.0f ms, ours %.0f ms (%.2fx faster), scalar %.0f ms | %d cores: OpenCV %.0f ms,"
              " ours %.0f ms (%.2fx)\n",
              total[0], total[1], total[0] / total[1], total[2], cores, total[3], total[4], total[3] / total[4]);
  std::printf("  agreement with OpenCV: %.5f of %ld bytes equal, max difference %d, %.4f of %ld rows identical\n",
              bytes ? static_cast<double>(equal) / static_cast<double>(bytes) : 1.0, bytes, max_diff,
              rows ? static_cast<double>(rows_equal) / static_cast<double>(rows) : 1.0, rows);
  return 0;
}
