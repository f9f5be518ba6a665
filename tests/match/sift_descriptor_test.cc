#include "sss/match/sift_descriptor.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "sss/core/cpu.h"

namespace sss::match {
namespace {

// A textured 8-bit image: blurred uniform noise, stretched (corners and edges at many angles).
cv::Mat Texture(int rows, int cols, uint64_t seed) {
  cv::Mat noise(rows, cols, CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0.0, 255.0);
  cv::GaussianBlur(noise, noise, cv::Size(), 2.0);
  cv::Mat out;
  cv::normalize(noise, noise, 0.0, 255.0, cv::NORM_MINMAX);
  noise.convertTo(out, CV_8U);
  return out;
}

// Keypoints on a grid with every angle (degrees, clockwise as OpenCV's), some on or past the border.
std::vector<cv::KeyPoint> Grid(const cv::Mat& image, float size_px) {
  std::vector<cv::KeyPoint> out;
  int k = 0;
  for (int y = -3; y < image.rows + 3; y += 11)
    for (int x = -3; x < image.cols + 3; x += 13, ++k)
      out.emplace_back(cv::Point2f(static_cast<float>(x), static_cast<float>(y)), size_px,
                       static_cast<float>((k * 37) % 360));
  return out;
}

cv::Mat OpenCvs(const cv::Mat& image, std::vector<cv::KeyPoint> keypoints) {
  for (cv::KeyPoint& kp : keypoints) kp.octave = 0;  // the first layer of the first octave
  cv::Mat descriptors;
  cv::SIFT::create(0, 3, 0.04, 10.0, 1.6, CV_8U)->compute(image, keypoints, descriptors);
  return descriptors;
}

// The same bytes as OpenCV's SIFT::compute but for float rounding: at most one in 10,000 off, by 1.
TEST(SiftDescriptorTest, EqualsOpenCvsUpToRounding) {
  const cv::Mat image = Texture(200, 260, 7);
  for (const float size_px : {4.0f, 7.0f}) {
    const std::vector<cv::KeyPoint> keypoints = Grid(image, size_px);
    ASSERT_GT(keypoints.size(), 300u);
    const cv::Mat expected = OpenCvs(image, keypoints);
    const cv::Mat got = DescribeSift(image, keypoints);
    ASSERT_EQ(got.type(), CV_8U);
    ASSERT_EQ(got.rows, static_cast<int>(keypoints.size()));
    ASSERT_EQ(got.cols, kSiftLength);
    ASSERT_EQ(expected.rows, got.rows);
    cv::Mat difference;
    cv::absdiff(expected, got, difference);
    EXPECT_LE(cv::norm(difference, cv::NORM_INF), 1.0) << "size " << size_px;
    EXPECT_LE(cv::countNonZero(difference), static_cast<int>(difference.total() / 10000)) << "size " << size_px;
    EXPECT_GT(cv::norm(got, cv::NORM_INF), 100.0);
  }
}

// An angle turns the descriptor: the image turned by 90 degrees (clockwise) and its keypoint
// turned with it give the same descriptor as the original.
TEST(SiftDescriptorTest, TurningTheImageAndTheAngleTogetherKeepsTheDescriptor) {
  const cv::Mat image = Texture(121, 121, 3);
  cv::Mat turned;
  cv::rotate(image, turned, cv::ROTATE_90_CLOCKWISE);  // (x, y) -> (rows - 1 - y, x)
  const std::vector<cv::KeyPoint> original{cv::KeyPoint(cv::Point2f(60, 60), 4.0f, 10.0f)};
  const std::vector<cv::KeyPoint> with_turn{cv::KeyPoint(cv::Point2f(60, 60), 4.0f, 100.0f)};
  const std::vector<cv::KeyPoint> without_turn{cv::KeyPoint(cv::Point2f(60, 60), 4.0f, 10.0f)};
  const cv::Mat a = DescribeSift(image, original);
  const cv::Mat b = DescribeSift(turned, with_turn);
  const cv::Mat c = DescribeSift(turned, without_turn);
  EXPECT_LE(cv::norm(a, b, cv::NORM_L2), 3.0);    // the same up to rounding (norm of ~512)
  EXPECT_GT(cv::norm(a, c, cv::NORM_L2), 150.0);  // not turned with it: another descriptor
}

TEST(SiftDescriptorTest, ScalarAndAvx2GiveTheSameBytes) {
  if (!HasAvx2()) GTEST_SKIP() << "no AVX2 on this CPU";
  const cv::Mat image = Texture(150, 333, 11);
  const std::vector<cv::KeyPoint> keypoints = Grid(image, 4.0f);
  SiftDescriptorOptions scalar;
  scalar.simd = false;
  const cv::Mat a = DescribeSift(image, keypoints);
  const cv::Mat b = DescribeSift(image, keypoints, scalar);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(SiftDescriptorTest, ThreadCountDoesNotChangeTheBytes) {
  const cv::Mat image = Texture(400, 500, 13);
  const std::vector<cv::KeyPoint> keypoints = Grid(image, 4.0f);  // > 512: several blocks
  ASSERT_GT(keypoints.size(), 1000u);
  SiftDescriptorOptions one, three;
  one.threads = 1;
  three.threads = 3;
  EXPECT_EQ(cv::norm(DescribeSift(image, keypoints, one), DescribeSift(image, keypoints, three), cv::NORM_INF), 0.0);
}

TEST(SiftDescriptorTest, KeypointsOutsideOrOnTinyImagesGetZeroDescriptors) {
  const cv::Mat image = Texture(40, 40, 5);
  const std::vector<cv::KeyPoint> outside{cv::KeyPoint(cv::Point2f(-500, 20), 4.0f, 0.0f),
                                          cv::KeyPoint(cv::Point2f(20, 3e9f), 4.0f, 0.0f)};
  const cv::Mat d = DescribeSift(image, outside);
  ASSERT_EQ(d.rows, 2);
  EXPECT_EQ(cv::countNonZero(d), 0);
  const cv::Mat tiny(2, 2, CV_8U, cv::Scalar(9));
  EXPECT_EQ(cv::countNonZero(DescribeSift(tiny, {cv::KeyPoint(cv::Point2f(1, 1), 4.0f, 0.0f)})), 0);
  EXPECT_EQ(DescribeSift(image, {}).rows, 0);
}

TEST(SiftDescriptorTest, BadInputIsRejected) {
  const cv::Mat image = Texture(40, 40, 5);
  const cv::KeyPoint good(cv::Point2f(20, 20), 4.0f, 0.0f);
  EXPECT_THROW(DescribeSift(cv::Mat(40, 40, CV_32F, cv::Scalar(0)), {good}), std::invalid_argument);
  EXPECT_THROW(DescribeSift(cv::Mat(40, 40, CV_8UC3, cv::Scalar(0)), {good}), std::invalid_argument);
  EXPECT_THROW(DescribeSift(image, {cv::KeyPoint(cv::Point2f(NAN, 20), 4.0f, 0.0f)}), std::invalid_argument);
  EXPECT_THROW(DescribeSift(image, {cv::KeyPoint(cv::Point2f(20, 20), 0.0f, 0.0f)}), std::invalid_argument);
  EXPECT_THROW(DescribeSift(image, {cv::KeyPoint(cv::Point2f(20, 20), 4.0f, INFINITY)}), std::invalid_argument);
  SiftDescriptorOptions o;
  o.clip = 0.0;
  EXPECT_FALSE(o.Check().empty());
  EXPECT_THROW(DescribeSift(image, {good}, o), std::invalid_argument);
  o = {};
  o.image_blur_px = 2.0;  // more than sigma_px
  EXPECT_FALSE(o.Check().empty());
  o = {};
  o.threads = -1;
  EXPECT_FALSE(o.Check().empty());
  EXPECT_TRUE(SiftDescriptorOptions{}.Check().empty());
}

}  // namespace
}  // namespace sss::match
