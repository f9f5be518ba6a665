#pragma once
// Keypoints on canonical swath images (paper Sec. 3.2): FAST corners detected per grid cell so
// that they spread over the whole image, described by SIFT, each with its geo-referenced position
// along the swath's (DR) trajectory.
//
// Detection and description run on a *matching image* made from the canonical intensity: ground
// bins are averaged across track until pixels are about square (the along-track ping spacing),
// which also averages speckle (a 0.12 m x 0.5 m canonical pixel of the paper's sonar becomes
// 0.5 m x 0.5 m), then log, smoothed and stretched to 8 bits. SIFT's support is square in pixels,
// so on the raw canonical image it would span four times more metres along track than across.
// Keypoints are oriented by the vehicle heading, so the descriptors of lines flown in opposite
// (or any other) directions compare in a common, north-up frame.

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
  // Canonical ground bins averaged into one matching-image column; 0 = automatic: the median
  // ping spacing over the ground bin, rounded, so pixels are about square.
  int across_factor = 0;
  double smoothing_sigma_px = 1.0;  // Gaussian sigma on the log matching image, px
  double black_spreads = 3.0;       // log intensity median - this x robust spread -> 0
  double white_spreads = 3.0;       // ... median + this x robust spread -> 255
  int grid_cell_px = 16;            // FAST grid cell (square), matching-image px
  int per_cell = 4;                 // strongest corners kept per cell
  int fast_threshold = 6;           // FAST intensity threshold, grey levels
  double keypoint_size_px = 4.0;    // SIFT keypoint size; the descriptor spans ~6x this, px
  int mask_margin_px = 8;           // keypoints need this much usable image around them, px
  // Keypoints on an edge rather than a corner are dropped: the smaller eigenvalue of the structure
  // tensor (Sobel 3x3 gradients summed over corner_block_px x corner_block_px) over the larger
  // must reach this. A straight edge (a trawl groove's wall, a shadow's rim, a ripple crest) fixes
  // a position only across itself, and seen from the opposite side its lit and shaded faces swap:
  // such matches sit up to the feature's width apart (docs/matching.md). 0 = keep all, 1.
  double min_corner_ratio = 0.1;
  int corner_block_px = 7;          // odd, matching-image px
  bool orient_by_heading = true;    // keypoint angle = heading (else SIFT/ORB's own or none)
  int threads = 0;                  // workers describing one swath's keypoints, 0 = all cores

  std::string Check() const;
};

// The image keypoints are detected on, and how its columns map to canonical columns:
//   canonical column = bins_per_side + (x - columns_per_side + 0.5) * across_factor - 0.5
struct MatchingImage {
  cv::Mat_<uchar> image;
  cv::Mat_<uchar> mask;  // 255 = usable (canonical mask, eroded by the margin)
  int across_factor = 1;
  int columns_per_side = 0;
  int bins_per_side = 0;  // of the canonical image

  double CanonicalColumn(double x) const {
    return bins_per_side + (x - columns_per_side + 0.5) * across_factor - 0.5;
  }
};

MatchingImage MakeMatchingImage(const image::CanonicalSwath& canonical, const image::SwathGeoreference& georeference,
                                const FeatureOptions& options);

struct SwathFeatures {
  // pt = (column, ping) in the canonical image; class_id = rank in its detection cell (0 = strongest)
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;                  // one row per keypoint: SIFT CV_8U (128; CV_32F also compares), ORB CV_8U (32, binary)
  std::vector<Eigen::Vector2d> position_m;  // geo-referenced (north, east) along the trajectory
  bool binary = false;                  // descriptors compare by Hamming distance
};

// FAST corners of `image` where `mask` is non-zero (options' fast_threshold, non-maximum
// suppression), the per_cell strongest of each grid_cell_px cell (ties by row, then column), cells
// row-major; class_id = rank in the cell, size = keypoint_size_px.
std::vector<cv::KeyPoint> GridFast(const cv::Mat& image, const cv::Mat& mask, const FeatureOptions& options);

// The smaller over the larger eigenvalue of the structure tensor of `image` at pixel (x, y)
// (Sobel 3x3 gradients, summed over a block x block window, clipped to the image): 0 on a
// straight edge or a flat patch, 1 where gradients point every way alike.
double CornerRatio(const cv::Mat_<uchar>& image, int x, int y, int block);

SwathFeatures DetectFeatures(const image::CanonicalSwath& canonical,
                             const image::SwathGeoreference& georeference,
                             const FeatureOptions& options);

}  // namespace sss::match
