#include "sss/image/canonical.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include <gtest/gtest.h>
#include <unistd.h>

#include "sss/core/error.h"
#include "sss/image/canonical_file.h"

#include "sss/image/downsample.h"
#include "test_surveys.h"

namespace sss::image {
namespace {

using test::Relief;
using test::Texture;

CanonicalSwath Canonical(const sim::SimulationResult& r, int swath, const CanonicalOptions& o) {
  const SwathGeoreference geo =
      MakeCanonicalGeoreference(r.survey.truth->trajectory[swath], r.survey.sonar, o);
  return MakeCanonical(r.survey.swaths[swath], r.survey.sonar, geo, o);
}

// Mean over usable rows of each usable column.
std::vector<double> Profile(const CanonicalSwath& c) {
  std::vector<double> profile(c.intensity.cols, std::nan(""));
  for (int col = 0; col < c.intensity.cols; ++col) {
    double sum = 0.0;
    int n = 0;
    for (int p = 0; p < c.intensity.rows; ++p)
      if (c.mask(p, col)) {
        sum += c.intensity(p, col);
        ++n;
      }
    if (n > 50) profile[col] = sum / n;
  }
  return profile;
}

// Flat seabed, uniform reflectivity: the gain curve estimated on line 0 makes line 2's
// Lambertian-corrected profile flat, within 5 % in every block of 16 columns, although the raw
// profile varies by more than a factor of 3.
TEST(CanonicalTest, FlatUniformSeabedGivesAFlatProfile) {
  const sim::SimulationResult r = sim::Simulate(test::SmallOn(Relief::kFlat, Texture::kUniform));
  CanonicalOptions o;
  const CanonicalSwath line0 = Canonical(r, 0, o);
  o.correction = IntensityCorrection::kLambertian;
  const CanonicalSwath line2 = Canonical(r, 2, o);
  const std::vector<double> lambertian = Profile(line2);
  // Blocks of 16 columns: each column's mean has ~4.5 % speckle noise (Gamma(2) over ~250
  // pings); a block's ~1.1 %.
  std::vector<double> flat;
  for (size_t c0 = 0; c0 + 16 <= lambertian.size(); c0 += 16) {
    double sum = 0.0;
    int n = 0;
    for (size_t c = c0; c < c0 + 16; ++c)
      if (std::isfinite(lambertian[c])) {
        sum += lambertian[c] / line0.gain[c];
        ++n;
      }
    if (n == 16) flat.push_back(sum / n);
  }
  ASSERT_GE(flat.size(), 16u);  // ~310 usable columns
  std::vector<double> sorted = flat;
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[sorted.size() / 2];
  for (double v : flat) EXPECT_NEAR(v / median, 1.0, 0.05);

  o.correction = IntensityCorrection::kNone;
  const std::vector<double> raw = Profile(Canonical(r, 2, o));
  double lo = 1e300, hi = 0.0;
  for (double v : raw)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  EXPECT_GT(hi / lo, 3.0);
}

// The same seabed patch seen from two lines at different ranges gets the same canonical
// intensity: over the oracle correspondences, the median log ratio of 7x7-pixel means is within
// 10 % of 0 for every pair, while without correction it is far from 0 for pairs whose ranges differ.
TEST(CanonicalTest, SamePatchFromTwoLinesHasTheSameIntensity) {
  const sim::SimulationResult r = sim::Simulate(test::SmallOn(Relief::kFlat, Texture::kTextured, 2));
  for (IntensityCorrection correction :
       {IntensityCorrection::kLambertianAndGain, IntensityCorrection::kNone}) {
    CanonicalOptions o;
    o.correction = correction;
    std::vector<CanonicalSwath> canonical;
    std::vector<SwathGeoreference> geos;
    for (int s = 0; s < 3; ++s) {
      geos.push_back(MakeCanonicalGeoreference(r.survey.truth->trajectory[s], r.survey.sonar, o));
      canonical.push_back(MakeCanonical(r.survey.swaths[s], r.survey.sonar, geos.back(), o));
    }
    auto patch_mean = [&](int s, const Eigen::Vector3d& point) -> double {
      const std::vector<PixelObservation> px = geos[s].GroundPixelsOfWorld(point);
      if (px.size() != 1) return std::nan("");
      const int p0 = static_cast<int>(std::lround(px[0].ping)), c0 = static_cast<int>(std::lround(px[0].column));
      double sum = 0.0;
      int n = 0;
      for (int p = p0 - 3; p <= p0 + 3; ++p)
        for (int c = c0 - 3; c <= c0 + 3; ++c) {
          if (p < 0 || c < 0 || p >= canonical[s].mask.rows || c >= canonical[s].mask.cols) return std::nan("");
          if (!canonical[s].mask(p, c)) return std::nan("");
          sum += canonical[s].intensity(p, c);
          ++n;
        }
      return sum / n;
    };
    std::map<std::pair<int, int>, std::vector<double>> log_ratios;
    for (const Correspondence& c : r.survey.truth->correspondences) {
      const double a = patch_mean(c.swath_a, c.point_world_m), b = patch_mean(c.swath_b, c.point_world_m);
      const double range_a = r.survey.sonar.SlantRangeOfColumn(c.bin_a);
      const double range_b = r.survey.sonar.SlantRangeOfColumn(c.bin_b);
      if (std::isfinite(a) && std::isfinite(b) && std::abs(range_a - range_b) > 8.0)
        log_ratios[{c.swath_a, c.swath_b}].push_back(std::log(a / b) * (range_a < range_b ? 1 : -1));
    }
    ASSERT_GE(log_ratios.size(), 2u);
    for (auto& [pair, values] : log_ratios) {
      ASSERT_GE(values.size(), 20u);
      std::sort(values.begin(), values.end());
      const double median = values[values.size() / 2];
      if (correction == IntensityCorrection::kLambertianAndGain)
        EXPECT_LT(std::abs(median), 0.1) << pair.first << "-" << pair.second;
      else
        EXPECT_GT(median, 0.3) << pair.first << "-" << pair.second << ": near range is brighter";
    }
  }
}

TEST(CanonicalTest, MasksTurnsGlitchesNadirAndOuterRange) {
  const sim::SimulationResult r = sim::Simulate(test::SmallOn(Relief::kFlat, Texture::kTextured));
  CanonicalOptions o;
  Swath swath = r.survey.swaths[1];
  swath.waterfall.row(150) *= 40.0f;  // an injected glitch line
  const SwathGeoreference geo = MakeCanonicalGeoreference(swath.nav, r.survey.sonar, o);
  const CanonicalSwath c = MakeCanonical(swath, r.survey.sonar, geo, o);
  // Line 1 starts and ends in half a turn (about 65 pings at each end of `small`).
  EXPECT_TRUE(c.turn_pings.front());
  EXPECT_TRUE(c.turn_pings.back());
  EXPECT_FALSE(c.turn_pings[c.turn_pings.size() / 2]);
  int turn_count = 0;
  for (uint8_t t : c.turn_pings) turn_count += t;
  EXPECT_GT(turn_count, 60);
  EXPECT_LT(turn_count, 250);
  EXPECT_TRUE(c.glitch_pings[148] && c.glitch_pings[150] && c.glitch_pings[152]);
  EXPECT_FALSE(c.glitch_pings[140]);
  const int centre = c.ground_axis.bins_per_side;
  const int mid = static_cast<int>(c.turn_pings.size() / 2);
  EXPECT_EQ(c.mask(mid, centre), 0);
  EXPECT_EQ(c.mask(mid, centre + o.masks.nadir_mask_bins - 1), 0);
  EXPECT_EQ(c.mask(mid, centre + o.masks.nadir_mask_bins + 2), 0);  // near the first return
  EXPECT_EQ(c.mask(mid, centre + 30), 255);
  EXPECT_EQ(c.mask(mid, c.mask.cols - 1), 0);
  EXPECT_EQ(c.mask(150, centre + 50), 0);
}

// The four-bins-at-a-time resampling (AVX2, where the CPU has it) gives the scalar loop's bits:
// intensities (NaN where the slant range leaves the ping, inf where the Lambertian factor
// overflows a huge sample), both masks, port and starboard, with and without the Lambertian
// correction, a bin count that is not a multiple of four, turn and glitch pings.
TEST(CanonicalTest, SimdResamplingEqualsTheScalarLoop) {
  const sim::SimulationResult r = sim::Simulate(test::SmallOn(Relief::kFlat, Texture::kTextured));
  Swath swath = r.survey.swaths[1];
  swath.waterfall.row(150) *= 40.0f;                 // a glitch line
  swath.waterfall(200, 37) = 3e38f;                  // overflows when corrected
  swath.waterfall(201, swath.waterfall.cols - 5) = std::numeric_limits<float>::quiet_NaN();
  for (const IntensityCorrection correction : {IntensityCorrection::kLambertianAndGain, IntensityCorrection::kNone})
    for (const int bins : {0, 301}) {
      CanonicalOptions o;
      o.correction = correction;
      o.ground_bins_per_side = bins;
      const SwathGeoreference geo = MakeCanonicalGeoreference(swath.nav, r.survey.sonar, o);
      o.simd = false;
      const CanonicalSwath scalar = MakeCanonical(swath, r.survey.sonar, geo, o);
      o.simd = true;
      const CanonicalSwath simd = MakeCanonical(swath, r.survey.sonar, geo, o);
      ASSERT_EQ(scalar.intensity.size(), simd.intensity.size());
      EXPECT_EQ(std::memcmp(scalar.intensity.data, simd.intensity.data, scalar.intensity.total() * sizeof(float)), 0);
      EXPECT_EQ(cv::norm(scalar.mask, simd.mask, cv::NORM_INF), 0.0);
      EXPECT_EQ(cv::norm(scalar.mask_with_turns, simd.mask_with_turns, cv::NORM_INF), 0.0);
      EXPECT_EQ(scalar.gain, simd.gain);
      EXPECT_GT(cv::countNonZero(simd.mask), simd.mask.total() / 4);
      EXPECT_LT(cv::countNonZero(simd.mask), cv::countNonZero(simd.mask_with_turns));  // turns
    }
}

// The picture's stretch: with black_spreads = white_spreads, the median usable log intensity is
// mid-grey, a pixel at median + white_spreads spreads or brighter is 255, no data is 0; and the
// same picture when `mask` was released (mask_with_turns then gives the levels: turn pings add a
// little data, so the grey moves by at most a few levels).
TEST(CanonicalTest, Image8StretchesTheLogIntensityAroundItsMedian) {
  const sim::SimulationResult r = sim::Simulate(test::SmallOn(Relief::kFlat, Texture::kTextured));
  CanonicalOptions o;
  CanonicalSwath c = Canonical(r, 1, o);
  const cv::Mat_<uchar> image = Image8(c, o);
  ASSERT_EQ(image.rows, c.intensity.rows);
  ASSERT_EQ(image.cols, c.intensity.cols);
  std::vector<int> usable;
  int nan_pixels = 0;
  for (int p = 0; p < image.rows; ++p)
    for (int col = 0; col < image.cols; ++col) {
      if (!std::isfinite(c.intensity(p, col))) {
        EXPECT_EQ(image(p, col), 0);
        ++nan_pixels;
      }
      if (c.mask(p, col)) usable.push_back(image(p, col));
    }
  EXPECT_GT(nan_pixels, 0);  // near nadir, before the first return
  ASSERT_GT(usable.size(), 10000u);
  std::nth_element(usable.begin(), usable.begin() + usable.size() / 2, usable.end());
  EXPECT_NEAR(usable[usable.size() / 2], 127.5, 2.0);
  // The brightest usable pixel is far above median + 3 spreads in speckle: clipped to white.
  float brightest = 0.0f;
  int row = 0, col = 0;
  for (int p = 0; p < c.intensity.rows; ++p)
    for (int k = 0; k < c.intensity.cols; ++k)
      if (c.mask(p, k) && c.intensity(p, k) > brightest) brightest = c.intensity(p, k), row = p, col = k;
  EXPECT_EQ(image(row, col), 255);
  o.black_spreads = o.white_spreads = 6.0;  // a wider stretch: less contrast
  EXPECT_LT(Image8(c, o)(row, col), 255);
  o.black_spreads = o.white_spreads = 3.0;
  c.mask.release();
  const cv::Mat_<uchar> without_mask = Image8(c, o);
  double largest_change = 0.0;
  for (int p = 0; p < image.rows; ++p)
    for (int k = 0; k < image.cols; ++k)
      largest_change = std::max(largest_change, std::abs(double(image(p, k)) - without_mask(p, k)));
  EXPECT_LE(largest_change, 8.0);
}

// The scratch file gives back every field but the picture, bit for bit; a truncated file or
// another file is refused naming the file and the part that was expected.
TEST(CanonicalFileTest, RoundTripAndDamagedFiles) {
  const sim::SimulationResult r = sim::Simulate(test::SmallOn(Relief::kFlat, Texture::kTextured));
  const CanonicalOptions o;
  CanonicalSwath c = Canonical(r, 1, o);
  c.intensity(3, 5) = std::nanf("");
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("canonical_file_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path file = dir / "swath.canonical";
  for (const bool with_mask : {true, false}) {
    if (!with_mask) c.mask.release();
    WriteCanonicalFile(file, c);
    const CanonicalSwath back = ReadCanonicalFile(file);
    EXPECT_EQ(back.ground_axis.bins_per_side, c.ground_axis.bins_per_side);
    EXPECT_EQ(back.ground_axis.bin_size_m, c.ground_axis.bin_size_m);
    ASSERT_EQ(back.intensity.size(), c.intensity.size());
    EXPECT_EQ(std::memcmp(back.intensity.data, c.intensity.data, c.intensity.total() * sizeof(float)), 0);
    EXPECT_EQ(back.mask.empty(), !with_mask);
    if (with_mask) {
      EXPECT_EQ(cv::norm(back.mask, c.mask, cv::NORM_INF), 0.0);
    }
    EXPECT_EQ(cv::norm(back.mask_with_turns, c.mask_with_turns, cv::NORM_INF), 0.0);
    EXPECT_EQ(back.gain, c.gain);
    EXPECT_EQ(back.turn_pings, c.turn_pings);
    EXPECT_EQ(back.glitch_pings, c.glitch_pings);
  }
  // Rows of the file: the pings asked for, with both masks (and one when only one is kept).
  WriteCanonicalFile(file, c);
  for (const auto& [begin, end] : {std::pair{0, 1}, std::pair{7, 40}, std::pair{c.intensity.rows - 3, c.intensity.rows},
                                  std::pair{5, 5}}) {
    const CanonicalSwath rows = ReadCanonicalFileRows(file, begin, end);
    EXPECT_EQ(rows.ground_axis.bins_per_side, c.ground_axis.bins_per_side);
    ASSERT_EQ(rows.intensity.rows, end - begin);
    ASSERT_EQ(rows.mask_with_turns.rows, end - begin);
    EXPECT_TRUE(rows.mask.empty());  // released above
    if (end == begin) continue;
    EXPECT_EQ(std::memcmp(rows.intensity.data, c.intensity.ptr(begin), rows.intensity.total() * sizeof(float)), 0);
    EXPECT_EQ(cv::norm(rows.mask_with_turns, c.mask_with_turns.rowRange(begin, end), cv::NORM_INF), 0.0);
  }
  EXPECT_THROW(ReadCanonicalFileRows(file, -1, 3), std::out_of_range);
  EXPECT_THROW(ReadCanonicalFileRows(file, 4, 3), std::out_of_range);
  EXPECT_THROW(ReadCanonicalFileRows(file, 0, c.intensity.rows + 1), std::out_of_range);
  {
    const auto whole = std::filesystem::file_size(file);
    std::filesystem::resize_file(file, whole - 1);  // any byte missing: the size is checked first
    try {
      ReadCanonicalFileRows(file, 0, 1);
      ADD_FAILURE() << "rows of a truncated file were read";
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), file.string());
    }
  }
  WriteCanonicalFile(file, c);
  const auto size = std::filesystem::file_size(file);
  std::filesystem::resize_file(file, size - 10);  // the glitch pings cut short
  try {
    ReadCanonicalFile(file);
    ADD_FAILURE() << "a truncated file was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file.string());
    EXPECT_EQ(e.where(), "glitch_pings");
  }
  std::filesystem::resize_file(file, 20);  // inside the header
  EXPECT_THROW(ReadCanonicalFile(file), InputError);
  { std::ofstream(file) << "not a canonical image, but long enough to hold a header of forty bytes"; }
  try {
    ReadCanonicalFile(file);
    ADD_FAILURE() << "another file was read";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "header");
  }
  EXPECT_THROW(ReadCanonicalFile(dir / "missing.canonical"), InputError);
  EXPECT_THROW(WriteCanonicalFile(dir / "no" / "such" / "folder.canonical", c), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(DownsampleTest, AveragesAndKeepsRangesOfOraclePixels) {
  cv::Mat_<float> raw(2, 12);
  for (int c = 0; c < 12; ++c) raw(0, c) = raw(1, c) = static_cast<float>(c);
  const cv::Mat_<float> half = DownsampleWaterfall(raw, 6, 3);
  ASSERT_EQ(half.cols, 6);
  EXPECT_FLOAT_EQ(half(0, 0), 0.5f);   // mean of 0, 1
  EXPECT_FLOAT_EQ(half(0, 2), 4.5f);   // mean of 4, 5 (nearest port bins)
  EXPECT_FLOAT_EQ(half(0, 3), 6.5f);   // nearest starboard bins
  const cv::Mat_<float> odd = DownsampleWaterfall(raw, 6, 4);  // 1.5 raw bins per output bin
  EXPECT_NEAR(odd(0, 4), (6.0 + 0.5 * 7.0) / 1.5, 1e-5);

  Survey survey = sim::Simulate(test::SmallOn(Relief::kFlat, Texture::kUniform)).survey;
  const Correspondence before = survey.truth->correspondences.front();
  const double range = survey.sonar.SlantRangeOfColumn(before.bin_a);
  survey = DownsampleSurvey(std::move(survey), 100);
  EXPECT_EQ(survey.sonar.bins_per_side, 100);
  EXPECT_EQ(survey.swaths[0].waterfall.cols, 200);
  EXPECT_NEAR(survey.sonar.SlantRangeOfColumn(survey.truth->correspondences.front().bin_a), range, 1e-9);
}

}  // namespace
}  // namespace sss::image
