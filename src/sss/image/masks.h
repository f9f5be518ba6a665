#pragma once
// Which pings and pixels of a swath are unusable for matching: turns (from the heading change),
// saturated sensor-glitch lines, the nadir band and the outer range limit.

#include <vector>

#include <opencv2/core.hpp>

#include "sss/core/survey.h"

namespace sss::image {

struct MaskOptions {
  int nadir_mask_bins = 10;        // canonical columns masked on each side of nadir (reference: ~10)
  // Also masked: ground bins whose slant range is within this many raw bins of the first bottom
  // return, where one raw bin is smeared over many ground bins and interpolation mixes in the
  // water column.
  double first_return_margin_bins = 2.0;
  int outer_mask_bins = 90;        // outermost canonical columns masked per side (reference: ~90)
  double turn_rate_rad_per_s = 0.026;  // |heading rate| above this is a turn (1.5 deg/s), rad/s
  double turn_smoothing_s = 4.0;   // heading rate is measured over this window, s
  double turn_margin_s = 5.0;      // pings this close to a turn are masked too, s
  double glitch_factor = 2.5;      // a ping whose mean exceeds this x the median ping mean is a glitch
  int glitch_margin_pings = 2;     // pings masked on each side of a glitch

  std::string Check() const;
};

// 1 for pings in (or near) a turn, found from the rate of change of heading.
std::vector<uint8_t> TurnPings(const Trajectory& nav, const MaskOptions& options);

// 1 for saturated glitch pings and their neighbours (from the raw waterfall's row means).
std::vector<uint8_t> GlitchPings(const cv::Mat_<float>& waterfall, const MaskOptions& options);

}  // namespace sss::image
