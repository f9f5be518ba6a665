#include "sss/match/features.h"

#include <algorithm>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace sss::match {

std::string FeatureOptions::Check() const {
  if (!(smoothing_sigma_px >= 0.0)) return "smoothing_sigma_px: expected a number >= 0";
  if (grid_cell_px < 4) return "grid_cell_px: expected an integer >= 4";
  if (per_cell < 1) return "per_cell: expected an integer >= 1";
  if (fast_threshold < 1) return "fast_threshold: expected an integer >= 1";
  if (!(keypoint_size_px > 0.0)) return "keypoint_size_px: expected a number > 0";
  if (mask_margin_px < 0) return "mask_margin_px: expected an integer >= 0";
  return "";
}

SwathFeatures DetectFeatures(const image::CanonicalSwath& canonical,
                             const image::SwathGeoreference& geo, const FeatureOptions& o) {
  SwathFeatures out;
  cv::Mat image = canonical.image8;
  if (o.smoothing_sigma_px > 0.0) cv::GaussianBlur(image, image, cv::Size(), o.smoothing_sigma_px);
  // Usable with a margin: descriptors must not see the mask edges.
  cv::Mat mask;
  const int k = 2 * o.mask_margin_px + 1;
  cv::erode(canonical.mask, mask, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));

  std::vector<cv::KeyPoint> keypoints;
  if (o.detector == Detector::kGridFast) {
    cv::Ptr<cv::FastFeatureDetector> fast = cv::FastFeatureDetector::create(o.fast_threshold, true);
    for (int y = 0; y < image.rows; y += o.grid_cell_px)
      for (int x = 0; x < image.cols; x += o.grid_cell_px) {
        const cv::Rect cell(x, y, std::min(o.grid_cell_px, image.cols - x), std::min(o.grid_cell_px, image.rows - y));
        if (cv::countNonZero(mask(cell)) == 0) continue;
        // Detect on the cell with a border so corners at its edge are found too.
        const int pad = 4;
        const cv::Rect padded = (cell + cv::Size(2 * pad, 2 * pad) - cv::Point(pad, pad)) & cv::Rect(0, 0, image.cols, image.rows);
        std::vector<cv::KeyPoint> found;
        fast->detect(image(padded), found, mask(padded));
        std::vector<cv::KeyPoint> inside;
        for (cv::KeyPoint kp : found) {
          kp.pt += cv::Point2f(static_cast<float>(padded.x), static_cast<float>(padded.y));
          if (cell.contains(cv::Point(static_cast<int>(kp.pt.x), static_cast<int>(kp.pt.y)))) inside.push_back(kp);
        }
        std::sort(inside.begin(), inside.end(), [](const cv::KeyPoint& a, const cv::KeyPoint& b) {
          return a.response > b.response;
        });
        for (int i = 0; i < std::min<int>(o.per_cell, static_cast<int>(inside.size())); ++i) keypoints.push_back(inside[i]);
      }
    for (cv::KeyPoint& kp : keypoints) kp.size = static_cast<float>(o.keypoint_size_px);
  } else if (o.detector == Detector::kSift) {
    cv::SIFT::create()->detect(image, keypoints, mask);
  } else {
    cv::ORB::create(20000)->detect(image, keypoints, mask);
  }

  if (o.descriptor == Descriptor::kSift) {
    cv::SIFT::create()->compute(image, keypoints, out.descriptors);
  } else {
    cv::ORB::create()->compute(image, keypoints, out.descriptors);
    out.binary = true;
  }
  out.keypoints = keypoints;
  out.position_m.reserve(keypoints.size());
  for (const cv::KeyPoint& kp : keypoints)
    out.position_m.push_back(geo.WorldOfGroundPixel(kp.pt.y, kp.pt.x).head<2>());
  return out;
}

}  // namespace sss::match
