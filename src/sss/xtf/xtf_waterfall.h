#pragma once
// A side-scan waterfall image from decoded XTF pings, in the project's layout (sss/core/sonar.h):
// one row per ping, 2 * bins_per_side columns; port in [0, N) with range increasing leftwards
// from the centre, starboard in [N, 2N) with range increasing rightwards. Column N - 0.5 is
// nadir; bin b (0-based, near range first) covers slant range [b, b + 1) * max_range / N.

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sss/xtf/xtf_reader.h"

namespace sss::xtf {

// Which port/starboard pair to draw when the file has two (4 sonar channels).
enum class XtfFrequencyPair { kLow, kHigh };

struct XtfWaterfallOptions {
  int bins_per_side = 512;  // range bins per side (columns = 2 * bins_per_side)
  // Pair drawn when several port (or starboard) channels exist, chosen by ChanInfo frequency
  // (by channel order when the frequencies are equal).
  XtfFrequencyPair frequency_pair = XtfFrequencyPair::kLow;
  // Slant range of the outer edge of the last bin, m; 0 = the largest slant range of the drawn
  // channels over all pings.
  double max_range_m = 0.0;
  float fill_value = 0.0f;  // value of bins no sample reaches (beyond a ping's slant range)
  int threads = 0;          // resampling threads, 0 = all cores (the image is the same for any)

  // Empty when valid, else a description of the first invalid field.
  std::string Check() const;
};

// What XtfWaterfall drew.
struct XtfWaterfallSummary {
  int port_channel = -1;                  // index into XtfFileHeader::channels
  int starboard_channel = -1;             // index into XtfFileHeader::channels
  double max_range_m = 0.0;               // slant range of the outer edge of the last bin, m
  std::vector<std::int64_t> ping_of_row;  // index into XtfFile::pings of each image row
  std::int64_t pings_skipped = 0;         // pings lacking the port or starboard channel
};

// Linear amplitudes as stored (after Weight scaling), each sample's slant-range interval
// averaged into the bins it overlaps (weighted by overlap, so no sample is dropped). Throws
// sss::InputError when the file has no port/starboard channel pair ("no side-scan channels"),
// std::invalid_argument when `options` is invalid. An empty image when no ping has both channels.
cv::Mat_<float> XtfWaterfall(const XtfFile& file, const XtfWaterfallOptions& options,
                             XtfWaterfallSummary* summary = nullptr);

}  // namespace sss::xtf
