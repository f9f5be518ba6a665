#include "sss/xtf/xtf_waterfall.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sss/core/error.h"
#include "xtf_test_util.h"

namespace sss::xtf {
namespace {

using testing::Append;
using testing::ByteVector;
using testing::ChannelSpec;
using testing::Encode;
using testing::FileHeader;
using testing::SonarPacket;
using testing::WriteTemp;

using testing::kR2Sonic;
using testing::kScotsman;

ChannelSpec Channel(std::uint8_t type_of_channel, float frequency_khz = 400.0f) {
  ChannelSpec spec;
  spec.type_of_channel = type_of_channel;
  spec.frequency_khz = frequency_khz;
  return spec;
}

ByteVector Samples(const std::vector<std::uint16_t>& values) { return Encode(values); }

// Port ramp 0, 10, ..., 70 (near to far; stored far range first) and starboard 100..107.
XtfFile RampFile() {
  ByteVector bytes = FileHeader({Channel(1), Channel(2)}, 2);
  Append(&bytes, SonarPacket({{0, 8, Samples({70, 60, 50, 40, 30, 20, 10, 0})},
                              {1, 8, Samples({100, 101, 102, 103, 104, 105, 106, 107})}}));
  return ReadXtf(WriteTemp(bytes));
}

TEST(XtfWaterfallTest, AveragesSamplesIntoBinsAndMirrorsPort) {
  XtfWaterfallOptions options;
  options.bins_per_side = 4;  // two 1 m samples per 2 m bin
  XtfWaterfallSummary summary;
  const cv::Mat_<float> image = XtfWaterfall(RampFile(), options, &summary);
  ASSERT_EQ(image.rows, 1);
  ASSERT_EQ(image.cols, 8);
  // Port: range increases leftwards from the centre.
  EXPECT_FLOAT_EQ(image(0, 3), 5.0f);
  EXPECT_FLOAT_EQ(image(0, 2), 25.0f);
  EXPECT_FLOAT_EQ(image(0, 1), 45.0f);
  EXPECT_FLOAT_EQ(image(0, 0), 65.0f);
  // Starboard: range increases rightwards.
  EXPECT_FLOAT_EQ(image(0, 4), 100.5f);
  EXPECT_FLOAT_EQ(image(0, 5), 102.5f);
  EXPECT_FLOAT_EQ(image(0, 7), 106.5f);
  EXPECT_EQ(summary.port_channel, 0);
  EXPECT_EQ(summary.starboard_channel, 1);
  EXPECT_DOUBLE_EQ(summary.max_range_m, 8.0);
  EXPECT_EQ(summary.ping_of_row, (std::vector<std::int64_t>{0}));
  EXPECT_EQ(summary.pings_skipped, 0);
}

TEST(XtfWaterfallTest, WeightsSamplesByOverlapWhenBinsStraddleThem) {
  // Six 1 m samples into four 1.5 m bins: each bin takes one whole sample and half of another.
  ByteVector bytes = FileHeader({Channel(1), Channel(2)}, 2);
  const ByteVector ramp = Samples({0, 6, 12, 18, 24, 30});
  testing::PingChannelSpec port{0, 6, ramp, 6.0f};
  testing::PingChannelSpec starboard{1, 6, ramp, 6.0f};
  Append(&bytes, SonarPacket({port, starboard}));
  XtfWaterfallOptions options;
  options.bins_per_side = 4;
  const cv::Mat_<float> image = XtfWaterfall(ReadXtf(WriteTemp(bytes)), options);
  ASSERT_EQ(image.cols, 8);
  EXPECT_FLOAT_EQ(image(0, 4), 2.0f);   // (0 + 0.5 * 6) / 1.5
  EXPECT_FLOAT_EQ(image(0, 5), 10.0f);  // (0.5 * 6 + 12) / 1.5
  EXPECT_FLOAT_EQ(image(0, 6), 20.0f);
  EXPECT_FLOAT_EQ(image(0, 7), 28.0f);
  // Port stored far range first: 30 is nearest, so the near (centre) bin is 28.
  EXPECT_FLOAT_EQ(image(0, 3), 28.0f);
  EXPECT_FLOAT_EQ(image(0, 0), 2.0f);
}

TEST(XtfWaterfallTest, FillsBinsBeyondTheSlantRange) {
  XtfWaterfallOptions options;
  options.bins_per_side = 4;
  options.max_range_m = 16.0;  // 4 m bins; the 8 m ping fills the first two
  options.fill_value = -1.0f;
  const cv::Mat_<float> image = XtfWaterfall(RampFile(), options);
  EXPECT_FLOAT_EQ(image(0, 4), 101.5f);
  EXPECT_FLOAT_EQ(image(0, 5), 105.5f);
  EXPECT_FLOAT_EQ(image(0, 6), -1.0f);
  EXPECT_FLOAT_EQ(image(0, 7), -1.0f);
  EXPECT_FLOAT_EQ(image(0, 3), 15.0f);
  EXPECT_FLOAT_EQ(image(0, 0), -1.0f);
}

TEST(XtfWaterfallTest, SkipsPingsWithoutBothChannels) {
  ByteVector bytes = FileHeader({Channel(1), Channel(2)}, 2);
  const ByteVector ramp = Samples({1, 2, 3, 4});
  Append(&bytes, SonarPacket({{0, 4, ramp}, {1, 4, ramp}}, 0));
  Append(&bytes, SonarPacket({{1, 4, ramp}}, 1));
  Append(&bytes, SonarPacket({{0, 4, ramp}, {1, 4, ramp}}, 2));
  XtfWaterfallOptions options;
  options.bins_per_side = 2;
  XtfWaterfallSummary summary;
  const cv::Mat_<float> image = XtfWaterfall(ReadXtf(WriteTemp(bytes)), options, &summary);
  EXPECT_EQ(image.rows, 2);
  EXPECT_EQ(summary.pings_skipped, 1);
  EXPECT_EQ(summary.ping_of_row, (std::vector<std::int64_t>{0, 2}));
}

TEST(XtfWaterfallTest, PicksTheRequestedFrequencyPair) {
  // High pair listed first to show the choice follows frequency, not order.
  ByteVector bytes = FileHeader(
      {Channel(1, 900.0f), Channel(2, 900.0f), Channel(1, 300.0f), Channel(2, 300.0f)}, 4);
  Append(&bytes, SonarPacket({{0, 2, Samples({9, 9})},
                              {1, 2, Samples({9, 9})},
                              {2, 2, Samples({3, 3})},
                              {3, 2, Samples({3, 3})}}));
  const XtfFile file = ReadXtf(WriteTemp(bytes));
  XtfWaterfallOptions options;
  options.bins_per_side = 1;
  XtfWaterfallSummary summary;
  EXPECT_FLOAT_EQ(XtfWaterfall(file, options, &summary)(0, 1), 3.0f);
  EXPECT_EQ(summary.port_channel, 2);
  EXPECT_EQ(summary.starboard_channel, 3);
  options.frequency_pair = XtfFrequencyPair::kHigh;
  EXPECT_FLOAT_EQ(XtfWaterfall(file, options, &summary)(0, 0), 9.0f);
  EXPECT_EQ(summary.port_channel, 0);
  EXPECT_EQ(summary.starboard_channel, 1);
}

TEST(XtfWaterfallTest, DrawsTheRealSideScanFile) {
  XtfWaterfallOptions options;
  options.bins_per_side = 512;  // two 29.3 mm samples per bin
  XtfWaterfallSummary summary;
  const cv::Mat_<float> image = XtfWaterfall(ReadXtf(kScotsman), options, &summary);
  ASSERT_EQ(image.rows, 461);
  ASSERT_EQ(image.cols, 1024);
  EXPECT_EQ(summary.pings_skipped, 0);
  EXPECT_NEAR(summary.max_range_m, 29.98, 0.01);
  const int n = options.bins_per_side;
  for (int r = 0; r < image.rows; ++r) {
    // The nearest bins hold the saturated transmit pulse; both sides mirror about the centre.
    EXPECT_GT(image(r, n - 1), 16383.0f);
    EXPECT_GT(image(r, n), 16383.0f);
  }
  // Water column next to nadir (bins 16..40, 0.9-2.3 m, above the 2.6 m minimum altitude) is
  // dark; mid-range seabed (bins 160..220, ~9-13 m) bright, on both sides.
  double port_water = cv::mean(image(cv::Range::all(), cv::Range(n - 40, n - 16)))[0];
  double starboard_water = cv::mean(image(cv::Range::all(), cv::Range(n + 16, n + 40)))[0];
  double port_seabed = cv::mean(image(cv::Range::all(), cv::Range(n - 220, n - 160)))[0];
  double starboard_seabed = cv::mean(image(cv::Range::all(), cv::Range(n + 160, n + 220)))[0];
  EXPECT_LT(port_water, 1000.0);
  EXPECT_LT(starboard_water, 1000.0);
  EXPECT_GT(port_seabed, 5000.0);
  EXPECT_GT(starboard_seabed, 5000.0);
}

TEST(XtfWaterfallTest, ReportsNoSideScanChannelsInBathymetryFile) {
  try {
    XtfWaterfall(ReadXtf(kR2Sonic), XtfWaterfallOptions{});
    FAIL() << "a bathymetry-only file produced a waterfall";
  } catch (const InputError& error) {
    EXPECT_EQ(error.where(), "file header");
    EXPECT_NE(std::string(error.what()).find("no side-scan channels"), std::string::npos)
        << error.what();
  }
}

TEST(XtfWaterfallTest, RejectsInvalidOptions) {
  XtfWaterfallOptions options;
  EXPECT_EQ(options.Check(), "");
  options.bins_per_side = 0;
  EXPECT_NE(options.Check(), "");
  EXPECT_THROW(XtfWaterfall(RampFile(), options), std::invalid_argument);
  options = XtfWaterfallOptions{};
  options.max_range_m = -1.0;
  EXPECT_NE(options.Check(), "");
}

}  // namespace
}  // namespace sss::xtf
