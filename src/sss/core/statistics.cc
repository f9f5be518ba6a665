#include "sss/core/statistics.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <cstring>
#include <numeric>

namespace sss {
namespace {

// An unsigned key in the order of the float (negative floats reversed, then below the positive).
uint32_t OrderKey(float v) {
  uint32_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return (bits & 0x80000000u) ? ~bits : bits | 0x80000000u;
}

}  // namespace

std::vector<float> OrderStatistics(const std::vector<float>& values, const std::vector<size_t>& ranks) {
  std::vector<float> out;
  if (values.empty()) return out;
  // Pass 1: the keys' range, cut into about one bucket per 4 values (256 to 65536 buckets: a
  // column of a few thousand values needs no 65536 counters, and values of a narrow range are
  // spread over all buckets instead of a few).
  uint32_t lo = std::numeric_limits<uint32_t>::max(), hi = 0;
  for (const float v : values) {
    const uint32_t key = OrderKey(v);
    lo = std::min(lo, key), hi = std::max(hi, key);
  }
  const uint64_t buckets_wanted = std::clamp<uint64_t>(values.size() / 4, 256, 65536);
  int shift = 0;
  while ((static_cast<uint64_t>(hi - lo) >> shift) >= buckets_wanted) ++shift;
  const auto bucket_of = [lo, shift](float v) { return (OrderKey(v) - lo) >> shift; };
  // Pass 2: counts per bucket; the bucket holding each rank.
  std::vector<size_t> count(static_cast<size_t>((hi - lo) >> shift) + 1, 0);
  for (const float v : values) ++count[bucket_of(v)];
  std::vector<uint32_t> bucket(ranks.size());
  std::vector<size_t> rank_in_bucket(ranks.size());
  for (size_t i = 0; i < ranks.size(); ++i) {
    const size_t k = std::min(ranks[i], values.size() - 1);
    size_t below = 0;
    uint32_t b = 0;
    while (below + count[b] <= k) below += count[b++];
    bucket[i] = b;
    rank_in_bucket[i] = k - below;
  }
  // Pass 3, per selected bucket: its values (a few per cent of all), selected exactly.
  std::vector<size_t> order(ranks.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return bucket[a] < bucket[b]; });
  out.resize(ranks.size());
  std::vector<float> members;
  for (size_t g = 0; g < order.size();) {
    const uint32_t b = bucket[order[g]];
    members.clear();
    members.reserve(count[b]);
    for (const float v : values)
      if (bucket_of(v) == b) members.push_back(v);
    for (; g < order.size() && bucket[order[g]] == b; ++g) {
      const size_t i = order[g];
      std::nth_element(members.begin(), members.begin() + static_cast<long>(rank_in_bucket[i]), members.end());
      out[i] = members[rank_in_bucket[i]];
    }
  }
  return out;
}

template <>
RobustLevels RobustLevelsOf<float>(const std::vector<float>& values, double min_spread) {
  RobustLevels out;
  if (values.empty()) {
    out.spread = min_spread;
    return out;
  }
  const std::vector<float> q = OrderStatistics(values, QuartileRanks(values.size()));
  out.median = static_cast<double>(q[1]);
  out.spread = std::max((static_cast<double>(q[2]) - static_cast<double>(q[0])) / 1.349, min_spread);
  return out;
}

}  // namespace sss
