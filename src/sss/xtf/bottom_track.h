#pragma once
// Bottom tracking: the sonar altitude from the first seabed return in each waterfall row.
//
// On a flat seabed the first echo after the water column comes from straight below the sonar, so
// its slant range is the altitude. Per row, port and starboard bins are averaged (same range on
// both sides), smoothed along range, and the first bin past the blanking range whose value
// exceeds a fraction of the row's median is the first return. The detections are then smoothed
// along track with a running median, which also fills rows without a detection from their
// neighbours.

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace sss::xtf {

struct BottomTrackOptions {
  double blanking_range_m = 1.0;     // ignore returns nearer than this (transmit pulse), m
  double range_smoothing_m = 0.1;    // box filter along range before detection, m
  double threshold_of_median = 0.3;  // first return: smoothed value > this x the row's median
  int along_track_window_pings = 9;  // running median over this many rows (odd, >= 1)
  int threads = 0;                   // detection threads, 0 = all cores (same result for any)

  // Empty when valid, else a description of the first invalid field.
  std::string Check() const;
};

// Altitude above the seabed of each row of `waterfall` (layout of sss/core/sonar.h: 2 N
// columns, bins of `bin_size_m` slant range), m; nullopt for rows without a detection within
// the along-track window. Throws std::invalid_argument when `options` is invalid.
std::vector<std::optional<double>> BottomTrack(const cv::Mat_<float>& waterfall, double bin_size_m,
                                               const BottomTrackOptions& options = {});

}  // namespace sss::xtf
