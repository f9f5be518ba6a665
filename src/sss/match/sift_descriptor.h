#pragma once
// SIFT descriptors (Lowe 2004, "Distinctive image features from scale-invariant keypoints",
// IJCV 60(2), Sec. 6.1) of keypoints on the image's own scale, as the run's FAST corners are:
// described on the first layer of SIFT's Gaussian pyramid, the image blurred to sigma_px.
//
// Each keypoint's window (a square of 4 x 4 cells, each 3 x its scale wide, turned by its angle)
// adds its pixels' gradients, weighted by magnitude and a Gaussian over the window, into 8
// orientation bins per cell with trilinear interpolation; the 128 values are normalised, clipped
// at 0.2 and normalised again, and scaled by 512 into bytes. The layout and conventions are
// OpenCV's (SIFT::compute with 8-bit descriptors; cv::KeyPoint angles in degrees, turning
// clockwise in the image's row-down frame; gradients by central differences, their angles by
// cv::hal::fastAtan32f), so the bytes equal OpenCV's up to float rounding (unit-tested).
//
// What differs is the work: OpenCV blurs all six layers of the octave and computes every window
// pixel's gradient, angle and weight again for each keypoint that covers it. A 4 px keypoint's
// window is 43 x 43 pixels, and the run's keypoints cover each pixel of a matching image ~20
// times over; here each pixel's gradient is computed once per image, the Gaussian weights once
// per keypoint size, and only the pixels inside the turned window are visited.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace sss::match {

struct SiftDescriptorOptions {
  double sigma_px = 1.6;          // blur of the pyramid's first layer (Lowe's sigma; OpenCV's default), px
  double image_blur_px = 0.5;     // blur the image is taken to have already (Lowe's 0.5), px
  double cell_scales = 3.0;       // a cell's width in keypoint scales (scale = size / 2)
  double clip = 0.2;              // after the first normalisation, values above this are clipped
  double integer_scale = 512.0;   // the renormalised descriptor x this, rounded into 0-255
  // Eight window pixels at a time with AVX2 where the CPU has it (exactly the same bytes; false:
  // the scalar loop only, for comparing the two).
  bool simd = true;
  // Workers describing the keypoints, 0 = all cores (the bytes are the same for any number).
  int threads = 0;

  std::string Check() const;
};

inline constexpr int kSiftCells = 4;         // cells per side of the window
inline constexpr int kSiftOrientations = 8;  // orientation bins per cell
inline constexpr int kSiftLength = kSiftCells * kSiftCells * kSiftOrientations;  // 128

// One CV_8U row of kSiftLength per keypoint, in order (none is dropped). Each keypoint's pt is
// rounded to the nearest pixel and its size and angle used; its octave is ignored (all are taken
// at the image's scale). Throws std::invalid_argument for an image that is not 8-bit, one-channel.
cv::Mat DescribeSift(const cv::Mat& image, const std::vector<cv::KeyPoint>& keypoints,
                     const SiftDescriptorOptions& options = {});

}  // namespace sss::match
