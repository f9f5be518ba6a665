#include "sss/xtf/bottom_track.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sss/core/parallel.h"

namespace sss::xtf {
namespace {

double Median(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// The first-return bin of one row, near range first; nullopt when nothing crosses the threshold.
std::optional<int> FirstReturnBin(const cv::Mat_<float>& waterfall, int row, int first_bin,
                                  int half_box, double threshold_of_median) {
  const int n = waterfall.cols / 2;
  std::vector<double> profile(n);
  for (int b = 0; b < n; ++b) {
    profile[b] = 0.5 * (double{waterfall(row, n - 1 - b)} + double{waterfall(row, n + b)});
  }
  const double threshold = threshold_of_median * Median(profile);
  if (!(threshold > 0.0)) return std::nullopt;
  for (int b = first_bin; b < n; ++b) {
    const int begin = std::max(0, b - half_box);
    const int end = std::min(n, b + half_box + 1);
    double sum = 0.0;
    for (int k = begin; k < end; ++k) sum += profile[k];
    if (sum / (end - begin) > threshold) return b;
  }
  return std::nullopt;
}

}  // namespace

std::string BottomTrackOptions::Check() const {
  if (!(blanking_range_m >= 0.0) || !std::isfinite(blanking_range_m)) {
    return "blanking_range_m must be >= 0";
  }
  if (!(range_smoothing_m >= 0.0) || !std::isfinite(range_smoothing_m)) {
    return "range_smoothing_m must be >= 0";
  }
  if (!(threshold_of_median > 0.0) || !std::isfinite(threshold_of_median)) {
    return "threshold_of_median must be > 0";
  }
  if (along_track_window_pings < 1 || along_track_window_pings % 2 == 0) {
    return "along_track_window_pings must be odd and >= 1";
  }
  if (threads < 0) return "threads must be >= 0 (0 = all cores)";
  return "";
}

std::vector<std::optional<double>> BottomTrack(const cv::Mat_<float>& waterfall, double bin_size_m,
                                               const BottomTrackOptions& options) {
  if (const std::string problem = options.Check(); !problem.empty()) {
    throw std::invalid_argument("BottomTrackOptions: " + problem);
  }
  if (!(bin_size_m > 0.0) || waterfall.cols < 2) {
    throw std::invalid_argument("BottomTrack: expected bin_size_m > 0 and at least 2 columns");
  }
  const int first_bin = static_cast<int>(std::ceil(options.blanking_range_m / bin_size_m));
  const int half_box = static_cast<int>(std::round(0.5 * options.range_smoothing_m / bin_size_m));
  std::vector<std::optional<int>> detected(waterfall.rows);
  ParallelFor(0, waterfall.rows, [&](int r) {  // rows are independent
    detected[r] = FirstReturnBin(waterfall, r, first_bin, half_box, options.threshold_of_median);
  }, options.threads, 64);
  // The inner edge of the first-return bin is its slant range.
  const int half_window = options.along_track_window_pings / 2;
  std::vector<std::optional<double>> altitude(waterfall.rows);
  for (int r = 0; r < waterfall.rows; ++r) {
    std::vector<double> window;
    for (int k = std::max(0, r - half_window); k <= std::min(waterfall.rows - 1, r + half_window);
         ++k) {
      if (detected[k]) window.push_back(*detected[k] * bin_size_m);
    }
    if (!window.empty()) altitude[r] = Median(std::move(window));
  }
  return altitude;
}

}  // namespace sss::xtf
