#include "sss/image/downsample.h"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace sss::image {

cv::Mat_<float> DownsampleWaterfall(const cv::Mat_<float>& raw, int raw_bins_per_side,
                                    int bins_per_side) {
  if (bins_per_side == raw_bins_per_side) return raw.clone();
  cv::Mat_<float> out(raw.rows, 2 * bins_per_side);
  // Each half spans range 0..max_range, so resizing each half as a whole keeps bins aligned at
  // nadir and at max range; INTER_AREA averages with exact fractional overlaps.
  for (int half = 0; half < 2; ++half) {
    const cv::Mat in_half = raw.colRange(half * raw_bins_per_side, (half + 1) * raw_bins_per_side);
    cv::Mat out_half = out.colRange(half * bins_per_side, (half + 1) * bins_per_side);
    cv::Mat resized;
    cv::resize(in_half, resized, cv::Size(bins_per_side, raw.rows), 0, 0, cv::INTER_AREA);
    resized.copyTo(out_half);
  }
  return out;
}

Survey DownsampleSurvey(Survey survey, int bins_per_side) {
  if (bins_per_side < 1) throw std::invalid_argument("bins_per_side must be >= 1");
  const int raw = survey.sonar.bins_per_side;
  if (bins_per_side >= raw) return survey;
  for (Swath& swath : survey.swaths)  // (a waterfall not read yet stays empty)
    if (!swath.waterfall.empty()) swath.waterfall = DownsampleWaterfall(swath.waterfall, raw, bins_per_side);
  survey.sonar.bins_per_side = bins_per_side;
  // Oracle pixels follow the new bin size (pings are unchanged).
  if (survey.truth) {
    auto rescale = [&](double column) {
      const RangeAxis from{raw, survey.sonar.max_range_m / raw};
      const RangeAxis to{bins_per_side, survey.sonar.max_range_m / bins_per_side};
      return to.ColumnOfRange(from.RangeOfColumn(column), from.SideOfColumn(column));
    };
    for (Correspondence& c : survey.truth->correspondences) {
      c.bin_a = rescale(c.bin_a);
      c.bin_b = rescale(c.bin_b);
    }
  }
  return survey;
}

}  // namespace sss::image
