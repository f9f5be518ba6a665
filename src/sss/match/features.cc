#include "sss/match/features.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "sss/core/statistics.h"
#include "sss/match/sift_descriptor.h"

namespace sss::match {
namespace {

// Median distance between consecutive pings, m.
double MedianPingSpacing(const Trajectory& trajectory) {
  std::vector<double> steps;
  for (size_t i = 1; i < trajectory.size(); ++i)
    steps.push_back((trajectory[i].position_m - trajectory[i - 1].position_m).head<2>().norm());
  return Median(steps);
}

}  // namespace

std::vector<cv::KeyPoint> GridFast(const cv::Mat& image, const cv::Mat& mask, const FeatureOptions& o) {
  // One FAST pass over the whole image, then the strongest few of each cell. (A corner's test and
  // score read its 3-px circle and non-maximum suppression its 8 neighbours' scores, so this finds
  // what FAST on each cell with a 4-px border finds, minus the border's 2.25x pixels and a
  // detector call per 16 x 16 cell: unit-tested against the per-cell form.)
  std::vector<cv::KeyPoint> found;
  cv::FastFeatureDetector::create(o.fast_threshold, true)->detect(image, found, mask);
  const int cell = o.grid_cell_px;
  const int cells_across = (image.cols + cell - 1) / cell;
  std::vector<std::vector<cv::KeyPoint>> in_cell(static_cast<size_t>(cells_across) * ((image.rows + cell - 1) / cell));
  for (const cv::KeyPoint& kp : found)
    in_cell[static_cast<size_t>(static_cast<int>(kp.pt.y) / cell) * cells_across + static_cast<int>(kp.pt.x) / cell]
        .push_back(kp);
  std::vector<cv::KeyPoint> keypoints;
  for (std::vector<cv::KeyPoint>& inside : in_cell) {  // row-major cells, as before
    // Strongest first; ties by position, so the order never depends on the sort's internals.
    std::sort(inside.begin(), inside.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
      if (a.response != b.response) return a.response > b.response;
      return a.pt.y != b.pt.y ? a.pt.y < b.pt.y : a.pt.x < b.pt.x;
    });
    // class_id = rank in the cell (0 = strongest), for the matcher's coarse stage.
    for (int i = 0; i < std::min<int>(o.per_cell, static_cast<int>(inside.size())); ++i) {
      inside[i].class_id = i;
      keypoints.push_back(inside[i]);
    }
  }
  for (cv::KeyPoint& kp : keypoints) kp.size = static_cast<float>(o.keypoint_size_px);
  return keypoints;
}

std::string FeatureOptions::Check() const {
  if (across_factor < 0) return "across_factor: expected an integer >= 0";
  if (!(smoothing_sigma_px >= 0.0)) return "smoothing_sigma_px: expected a number >= 0";
  if (!(black_spreads > 0.0) || !(white_spreads > 0.0)) return "black_spreads, white_spreads: expected numbers > 0";
  if (grid_cell_px < 4) return "grid_cell_px: expected an integer >= 4";
  if (per_cell < 1) return "per_cell: expected an integer >= 1";
  if (fast_threshold < 1) return "fast_threshold: expected an integer >= 1";
  if (!(keypoint_size_px > 0.0)) return "keypoint_size_px: expected a number > 0";
  if (mask_margin_px < 0) return "mask_margin_px: expected an integer >= 0";
  if (!(min_corner_ratio >= 0.0 && min_corner_ratio <= 1.0)) return "min_corner_ratio: expected a number in [0, 1]";
  if (corner_block_px < 3 || corner_block_px % 2 == 0) return "corner_block_px: expected an odd integer >= 3";
  if (threads < 0) return "threads: expected an integer >= 0";
  return "";
}

MatchingImage MakeMatchingImage(const image::CanonicalSwath& canonical, const image::SwathGeoreference& geo,
                                const FeatureOptions& o) {
  MatchingImage out;
  const int bins = canonical.ground_axis.bins_per_side;
  int factor = o.across_factor;
  if (factor == 0) {
    const double spacing = MedianPingSpacing(geo.trajectory());
    factor = std::isfinite(spacing) && spacing > 0.0
                 ? std::max(1, static_cast<int>(std::lround(spacing / canonical.ground_axis.bin_size_m)))
                 : 1;
  }
  out.across_factor = factor;
  out.bins_per_side = bins;
  out.columns_per_side = (bins + factor - 1) / factor;
  const int rows = canonical.intensity.rows, cols = 2 * out.columns_per_side;
  const int pad = out.columns_per_side * factor - bins;  // canonical columns missing at each far end

  // Area average of the usable canonical pixels; a matching pixel needs half of them usable.
  cv::Mat_<float> logs(rows, cols, 0.0f);
  cv::Mat_<uchar> usable(rows, cols, uchar{0});
  std::vector<float> sample;
  for (int r = 0; r < rows; ++r)
    for (int x = 0; x < cols; ++x) {
      double sum = 0.0;
      int n = 0;
      for (int k = 0; k < factor; ++k) {
        const int c = x * factor + k - pad;
        if (c < 0 || c >= 2 * bins || !canonical.mask(r, c)) continue;
        const float v = canonical.intensity(r, c);
        if (!(std::isfinite(v) && v > 0.0f)) continue;
        sum += v;
        ++n;
      }
      if (2 * n < factor || n == 0) continue;
      logs(r, x) = static_cast<float>(std::log(sum / n));
      usable(r, x) = 255;
      if (r % 2 == 0) sample.push_back(logs(r, x));
    }
  // Unusable pixels take the median level, so smoothing does not pull their neighbours to black.
  const RobustLevels levels = RobustLevelsOf(sample);
  logs.setTo(static_cast<float>(levels.median), usable == 0);
  if (o.smoothing_sigma_px > 0.0) cv::GaussianBlur(logs, logs, cv::Size(), o.smoothing_sigma_px);
  const double lo = levels.median - o.black_spreads * levels.spread;
  const double hi = levels.median + o.white_spreads * levels.spread;
  logs.convertTo(out.image, CV_8U, 255.0 / (hi - lo), -lo * 255.0 / (hi - lo));
  const int k = 2 * o.mask_margin_px + 1;
  cv::erode(usable, out.mask, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
  return out;
}

double CornerRatio(const cv::Mat_<uchar>& image, int x, int y, int block) {
  const int h = block / 2;
  double xx = 0.0, yy = 0.0, xy = 0.0;
  for (int r = std::max(y - h, 1); r <= std::min(y + h, image.rows - 2); ++r) {
    const uchar* up = image[r - 1];
    const uchar* mid = image[r];
    const uchar* down = image[r + 1];
    for (int c = std::max(x - h, 1); c <= std::min(x + h, image.cols - 2); ++c) {
      const double gx = (up[c + 1] + 2.0 * mid[c + 1] + down[c + 1]) - (up[c - 1] + 2.0 * mid[c - 1] + down[c - 1]);
      const double gy = (down[c - 1] + 2.0 * down[c] + down[c + 1]) - (up[c - 1] + 2.0 * up[c] + up[c + 1]);
      xx += gx * gx, yy += gy * gy, xy += gx * gy;
    }
  }
  const double half_trace = 0.5 * (xx + yy);
  const double root = std::sqrt(0.25 * (xx - yy) * (xx - yy) + xy * xy);
  const double larger = half_trace + root, smaller = half_trace - root;
  return larger > 0.0 ? std::max(smaller, 0.0) / larger : 0.0;
}

SwathFeatures DetectFeatures(const image::CanonicalSwath& canonical, const image::SwathGeoreference& geo,
                             const FeatureOptions& o) {
  SwathFeatures out;
  const MatchingImage m = MakeMatchingImage(canonical, geo, o);
  std::vector<cv::KeyPoint> keypoints;
  if (o.detector == Detector::kGridFast) {
    keypoints = GridFast(m.image, m.mask, o);
  } else if (o.detector == Detector::kSift) {
    cv::SIFT::create()->detect(m.image, keypoints, m.mask);
  } else {
    cv::ORB::create(20000)->detect(m.image, keypoints, m.mask);
  }
  // After the strongest per cell are chosen (dropping edges first, so that weaker corners fill
  // the cells, was measured worse: small, 20 seeds, mean SLAM/DR ATE 0.60 against 0.51).
  if (o.min_corner_ratio > 0.0)
    std::erase_if(keypoints, [&](const cv::KeyPoint& kp) {
      return CornerRatio(m.image, static_cast<int>(kp.pt.x), static_cast<int>(kp.pt.y), o.corner_block_px) <
             o.min_corner_ratio;
    });
  if (o.detector != Detector::kGridFast)
    for (cv::KeyPoint& kp : keypoints) kp.class_id = 0;  // no cell ranks: all take part in the coarse stage
  if (o.orient_by_heading) {
    // The matching image is the seabed seen in the vehicle frame (rows forward, columns to
    // starboard): turning each keypoint by the heading makes the descriptors north-up.
    const Trajectory& nav = geo.trajectory();
    for (cv::KeyPoint& kp : keypoints) {
      const int ping = std::clamp(static_cast<int>(std::lround(kp.pt.y)), 0, static_cast<int>(nav.size()) - 1);
      double degrees = nav[ping].rpy_rad.z() * 180.0 / std::numbers::pi;
      degrees = std::fmod(degrees + 360.0, 360.0);
      kp.angle = static_cast<float>(degrees);
    }
  }
  if (o.descriptor == Descriptor::kSift && o.detector == Detector::kGridFast) {
    // Our own corners lie on the matching image's scale: described on the first layer of SIFT's
    // pyramid, each pixel's gradient computed once (DescribeSift; the same bytes as OpenCV's
    // SIFT::compute up to float rounding, ~2.8x faster on `paper`'s swaths).
    SiftDescriptorOptions sift;
    sift.threads = o.threads;
    out.descriptors = DescribeSift(m.image, keypoints, sift);
  } else if (o.descriptor == Descriptor::kSift) {
    // SIFT's own keypoints, over several octaves: OpenCV's pyramid. OpenCV rounds SIFT's float
    // descriptors to integers in [0, 255] too (calcSIFTDescriptor's saturate_cast<uchar>), so
    // 8-bit ones hold the same values in a quarter of the memory (unit-tested) and compare exactly
    // with integer arithmetic (DescriptorDistance).
    constexpr double kContrast = 0.04, kEdge = 10.0, kSigma = 1.6;  // OpenCV's defaults; compute() reads only sigma
    cv::SIFT::create(0, 3, kContrast, kEdge, kSigma, CV_8U)->compute(m.image, keypoints, out.descriptors);
  } else {
    cv::ORB::create()->compute(m.image, keypoints, out.descriptors);
    out.binary = true;
  }
  out.keypoints.reserve(keypoints.size());
  out.position_m.reserve(keypoints.size());
  for (cv::KeyPoint kp : keypoints) {
    kp.pt.x = static_cast<float>(m.CanonicalColumn(kp.pt.x));
    out.position_m.push_back(geo.WorldOfGroundPixel(kp.pt.y, kp.pt.x).head<2>());
    out.keypoints.push_back(kp);
  }
  return out;
}

}  // namespace sss::match
