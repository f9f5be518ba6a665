#pragma once
// Downsampling of raw pings to fewer bins per side by averaging (area-weighted, so that every raw
// sample contributes in proportion to its overlap with the output bin; nothing is dropped).

#include <opencv2/core.hpp>

#include "sss/core/sonar.h"
#include "sss/core/survey.h"

namespace sss::image {

// `raw` has 2 * raw_bins_per_side columns (port then starboard, see sonar.h); the result has
// 2 * bins_per_side. Preconditions: 1 <= bins_per_side <= raw_bins_per_side.
cv::Mat_<float> DownsampleWaterfall(const cv::Mat_<float>& raw, int raw_bins_per_side,
                                    int bins_per_side);

// The survey with every waterfall downsampled to `bins_per_side` (no-op when it already has
// that many or fewer; empty waterfalls stay empty); the sonar description follows. Throws
// std::invalid_argument for < 1.
Survey DownsampleSurvey(Survey survey, int bins_per_side);

}  // namespace sss::image
