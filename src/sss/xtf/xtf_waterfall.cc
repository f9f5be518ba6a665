#include "sss/xtf/xtf_waterfall.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sss/core/error.h"
#include "sss/core/parallel.h"

namespace sss::xtf {
namespace {

constexpr int kTypeOfChannelPort = 1;
constexpr int kTypeOfChannelStarboard = 2;

// The sonar channel of type `type_of_channel` for `pair`, or -1 when there is none.
int ChooseChannel(const XtfFileHeader& header, int type_of_channel, XtfFrequencyPair pair) {
  std::vector<int> candidates;
  const int num_sonar = std::min<int>(header.num_sonar_channels, header.channels.size());
  for (int i = 0; i < num_sonar; ++i) {
    if (header.channels[i].type_of_channel == type_of_channel) candidates.push_back(i);
  }
  if (candidates.empty()) return -1;
  // Stable: equal frequencies keep channel order (0, 1 low pair; 2, 3 high pair).
  std::stable_sort(candidates.begin(), candidates.end(), [&](int a, int b) {
    return header.channels[a].frequency_khz < header.channels[b].frequency_khz;
  });
  return pair == XtfFrequencyPair::kLow ? candidates.front() : candidates.back();
}

const XtfPingChannel* FindChannel(const XtfSonarPing& ping, int channel_number) {
  for (const XtfPingChannel& channel : ping.channels) {
    if (channel.channel_number == channel_number && !channel.samples.empty()) return &channel;
  }
  return nullptr;
}

// Slant range of the first sample's inner edge, m: the TimeDelay converted with the recorded
// (one-way) sound velocity, when both are usable.
double FirstSampleRange(const XtfPingChannel& channel, const XtfSonarPing& ping) {
  const double range = double{channel.time_delay_s} * ping.sound_velocity_mps;
  return std::isfinite(range) && range > 0.0 && range < channel.slant_range_m ? range : 0.0;
}

bool HasUsableRange(const XtfPingChannel* channel) {
  return channel != nullptr && std::isfinite(channel->slant_range_m) &&
         channel->slant_range_m > 0.0f;
}

// Averages `channel`'s samples, each spread over its slant-range interval, into `bins`
// bins of `bin_size_m`, near range first, written to out[0], out[step], ... (step -1: right to
// left); bins no sample reaches get `fill_value`. `sum` and `weight` are scratch space.
void ResampleToBins(const XtfPingChannel& channel, const XtfSonarPing& ping, int bins, double bin_size_m,
                    float fill_value, float* out, int step, std::vector<double>& sum, std::vector<double>& weight) {
  sum.assign(bins, 0.0);
  weight.assign(bins, 0.0);
  const double first_range = FirstSampleRange(channel, ping);
  const double sample_size =
      (channel.slant_range_m - first_range) / static_cast<double>(channel.samples.size());
  // Samples and bins are both in range order: one walk over the two (no division per sample).
  int first_bin = 0;  // the first bin that ends after the current sample begins
  for (std::size_t i = 0; i < channel.samples.size(); ++i) {
    const double begin = first_range + i * sample_size;
    const double end = begin + sample_size;
    while (first_bin < bins && (first_bin + 1) * bin_size_m <= begin) ++first_bin;
    for (int b = first_bin; b < bins && b * bin_size_m < end; ++b) {
      const double overlap = std::min(end, (b + 1) * bin_size_m) - std::max(begin, b * bin_size_m);
      if (overlap <= 0.0) continue;
      sum[b] += overlap * channel.samples[i];
      weight[b] += overlap;
    }
  }
  for (int b = 0; b < bins; ++b) out[b * step] = weight[b] > 0.0 ? static_cast<float>(sum[b] / weight[b]) : fill_value;
}

}  // namespace

std::string XtfWaterfallOptions::Check() const {
  if (bins_per_side < 1) return "bins_per_side must be >= 1";
  if (!std::isfinite(max_range_m) || max_range_m < 0.0) {
    return "max_range_m must be >= 0 (0 = largest slant range)";
  }
  if (threads < 0) return "threads must be >= 0 (0 = all cores)";
  return "";
}

cv::Mat_<float> XtfWaterfall(const XtfFile& file, const XtfWaterfallOptions& options,
                             XtfWaterfallSummary* summary) {
  if (const std::string problem = options.Check(); !problem.empty()) {
    throw std::invalid_argument("XtfWaterfallOptions: " + problem);
  }
  XtfWaterfallSummary result;
  result.port_channel = ChooseChannel(file.header, kTypeOfChannelPort, options.frequency_pair);
  result.starboard_channel =
      ChooseChannel(file.header, kTypeOfChannelStarboard, options.frequency_pair);
  if (result.port_channel < 0 || result.starboard_channel < 0) {
    throw InputError(file.path.string(), "file header",
                     "no side-scan channels: expected a port (TypeOfChannel 1) and a starboard "
                     "(TypeOfChannel 2) sonar channel; the header has " +
                         std::to_string(file.header.num_sonar_channels) + " sonar and " +
                         std::to_string(file.header.num_bathymetry_channels) +
                         " bathymetry channels");
  }

  struct Row {
    std::int64_t ping;
    const XtfPingChannel* port;
    const XtfPingChannel* starboard;
  };
  std::vector<Row> rows;
  double largest_range = 0.0;
  for (std::size_t p = 0; p < file.pings.size(); ++p) {
    const XtfPingChannel* port = FindChannel(file.pings[p], result.port_channel);
    const XtfPingChannel* starboard = FindChannel(file.pings[p], result.starboard_channel);
    if (!HasUsableRange(port) || !HasUsableRange(starboard)) {
      ++result.pings_skipped;
      continue;
    }
    rows.push_back({static_cast<std::int64_t>(p), port, starboard});
    largest_range =
        std::max<double>({largest_range, port->slant_range_m, starboard->slant_range_m});
  }
  result.max_range_m = options.max_range_m > 0.0 ? options.max_range_m : largest_range;

  const int n = options.bins_per_side;
  const double bin_size_m = result.max_range_m / n;
  cv::Mat_<float> image(static_cast<int>(rows.size()), 2 * n);
  ParallelFor(0, image.rows, [&](int r) {  // rows are independent: any thread count, same image
    thread_local std::vector<double> sum, weight;
    const XtfSonarPing& ping = file.pings[rows[r].ping];
    float* row = image[r];
    ResampleToBins(*rows[r].port, ping, n, bin_size_m, options.fill_value, row + n - 1, -1, sum, weight);
    ResampleToBins(*rows[r].starboard, ping, n, bin_size_m, options.fill_value, row + n, 1, sum, weight);
  }, options.threads, 64);
  for (const Row& row : rows) result.ping_of_row.push_back(row.ping);
  if (summary != nullptr) *summary = std::move(result);
  return image;
}

}  // namespace sss::xtf
