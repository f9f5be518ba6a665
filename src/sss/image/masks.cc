#include "sss/image/masks.h"

#include <algorithm>
#include <cmath>

#include "sss/core/pose.h"

namespace sss::image {

std::string MaskOptions::Check() const {
  if (nadir_mask_bins < 0) return "nadir_mask_bins: expected an integer >= 0";
  if (!(first_return_margin_bins >= 0.0)) return "first_return_margin_bins: expected a number >= 0";
  if (outer_mask_bins < 0) return "outer_mask_bins: expected an integer >= 0";
  if (!(turn_rate_rad_per_s > 0.0)) return "turn_rate_rad_per_s: expected a number > 0";
  if (!(turn_smoothing_s > 0.0)) return "turn_smoothing_s: expected a number > 0";
  if (!(turn_margin_s >= 0.0)) return "turn_margin_s: expected a number >= 0";
  if (!(glitch_factor > 1.0)) return "glitch_factor: expected a number > 1";
  if (glitch_margin_pings < 0) return "glitch_margin_pings: expected an integer >= 0";
  return "";
}

std::vector<uint8_t> TurnPings(const Trajectory& nav, const MaskOptions& o) {
  const int n = static_cast<int>(nav.size());
  std::vector<uint8_t> turn(n, 0);
  if (n < 2) return turn;
  // Heading rate over a centred window of turn_smoothing_s (unwrapped differences).
  for (int i = 0; i < n; ++i) {
    int a = i, b = i;
    while (a > 0 && nav[i].time_s - nav[a - 1].time_s <= 0.5 * o.turn_smoothing_s) --a;
    while (b + 1 < n && nav[b + 1].time_s - nav[i].time_s <= 0.5 * o.turn_smoothing_s) ++b;
    if (b == a) continue;
    const double dyaw = WrapAngle(nav[b].rpy_rad.z() - nav[a].rpy_rad.z());
    const double rate = dyaw / (nav[b].time_s - nav[a].time_s);
    if (std::abs(rate) > o.turn_rate_rad_per_s) turn[i] = 1;
  }
  // Dilate by the margin in time.
  std::vector<uint8_t> out = turn;
  for (int i = 0; i < n; ++i) {
    if (!turn[i]) continue;
    for (int j = i; j >= 0 && nav[i].time_s - nav[j].time_s <= o.turn_margin_s; --j) out[j] = 1;
    for (int j = i; j < n && nav[j].time_s - nav[i].time_s <= o.turn_margin_s; ++j) out[j] = 1;
  }
  return out;
}

std::vector<uint8_t> GlitchPings(const cv::Mat_<float>& waterfall, const MaskOptions& o) {
  const int n = waterfall.rows;
  std::vector<uint8_t> glitch(n, 0);
  if (n == 0) return glitch;
  std::vector<double> means(n);
  for (int i = 0; i < n; ++i) means[i] = cv::mean(waterfall.row(i))[0];
  std::vector<double> sorted = means;
  std::nth_element(sorted.begin(), sorted.begin() + n / 2, sorted.end());
  const double median = sorted[n / 2];
  for (int i = 0; i < n; ++i)
    if (means[i] > o.glitch_factor * median)
      for (int j = std::max(0, i - o.glitch_margin_pings); j <= std::min(n - 1, i + o.glitch_margin_pings); ++j)
        glitch[j] = 1;
  return glitch;
}

}  // namespace sss::image
