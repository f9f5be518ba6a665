#pragma once
// Keypoints on canonical swath images (paper Sec. 3.2): FAST corners detected per grid cell so
// that they spread over the whole image, described by SIFT, each with its geo-referenced position
// along the swath's (DR) trajectory.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sss/image/canonical.h"
#include "sss/image/georeference.h"

namespace sss::match {

enum class Detector {
  kGridFast,  // FAST corners, the strongest few per grid cell (the paper)
  kSift,      // SIFT's own detector (difference of Gaussians)
  kOrb,       // ORB's oriented FAST
};

enum class Descriptor {
  kSift,  // the paper's choice (best on canonical SSS images in the authors' comparison)
  kOrb,   // binary, faster, for comparison
};

struct FeatureOptions {
  Detector detector = Detector::kGridFast;
  Descriptor descriptor = Descriptor::kSift;
  // Gaussian smoothing of the 8-bit canonical image before detection, px (sigma). Speckle is
  // independent from ping to ping; without smoothing most corners are speckle.
  double smoothing_sigma_px = 2.0;
  int grid_cell_px = 32;         // FAST grid cell (square), px
  int per_cell = 6;              // strongest corners kept per cell
  int fast_threshold = 8;        // FAST intensity threshold, grey levels
  double keypoint_size_px = 24.0;  // SIFT descriptor support (keypoint diameter), px
  int mask_margin_px = 12;       // keypoints need this much usable image around them, px

  std::string Check() const;
};

struct SwathFeatures {
  std::vector<cv::KeyPoint> keypoints;  // pt = (column, ping) in the canonical image
  cv::Mat descriptors;                  // one row per keypoint
  std::vector<Eigen::Vector2d> position_m;  // geo-referenced (north, east) along the trajectory
  bool binary = false;                  // descriptors compare by Hamming distance
};

SwathFeatures DetectFeatures(const image::CanonicalSwath& canonical,
                             const image::SwathGeoreference& georeference,
                             const FeatureOptions& options);

}  // namespace sss::match
