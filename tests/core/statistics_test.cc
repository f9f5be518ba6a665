#include "sss/core/statistics.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace sss {
namespace {

// RobustLevelsOf selects the three ranks in one copy; it must give Percentile's values exactly.
TEST(StatisticsTest, RobustLevelsEqualThePercentiles) {
  std::mt19937 rng(7);
  std::normal_distribution<float> noise(3.0f, 2.0f);
  for (const size_t n : {size_t{1}, size_t{2}, size_t{3}, size_t{4}, size_t{10}, size_t{1001}, size_t{50000}}) {
    std::vector<float> values(n);
    for (float& v : values) v = noise(rng);
    if (n > 5) values[n / 2] = values[n / 3];  // ties
    const RobustLevels levels = RobustLevelsOf(values);
    EXPECT_EQ(levels.median, Percentile(values, 50.0)) << n;
    EXPECT_EQ(levels.spread, std::max((Percentile(values, 75.0) - Percentile(values, 25.0)) / 1.349, 1e-6)) << n;
  }
  EXPECT_EQ(RobustLevelsOf(std::vector<float>{}).spread, 1e-6);
  const RobustLevels known = RobustLevelsOf(std::vector<double>{5, 1, 4, 2, 3});  // ranks 1, 2, 3 of 0..4
  EXPECT_EQ(known.median, 3.0);
  EXPECT_DOUBLE_EQ(known.spread, (4.0 - 2.0) / 1.349);
}

// The radix selection must return exactly what std::nth_element puts at each rank: negative and
// positive values, ties, signed zeros, all values equal, values spread over many octaves.
TEST(StatisticsTest, OrderStatisticsEqualNthElement) {
  std::mt19937 rng(11);
  std::normal_distribution<float> noise(0.0f, 3.0f);
  std::uniform_real_distribution<float> octave(-30.0f, 30.0f);
  std::vector<std::vector<float>> cases;
  for (const size_t n : {size_t{1}, size_t{2}, size_t{7}, size_t{1000}, size_t{200001}}) {
    std::vector<float> values(n);
    for (float& v : values) v = noise(rng);
    cases.push_back(values);
    for (float& v : values) v = std::exp2(octave(rng)) * (v < 0 ? -1.0f : 1.0f);
    cases.push_back(values);
  }
  cases.push_back(std::vector<float>(5000, 2.5f));
  std::vector<float> narrow(9666);  // a canonical column's size, over a narrow range (fine buckets)
  std::uniform_real_distribution<float> near_one(1.0f, 1.001f);
  for (float& v : narrow) v = near_one(rng);
  cases.push_back(narrow);
  cases.push_back({0.0f, -0.0f, 1.0f, -1.0f, 0.0f, -2.0f, 3.0f});
  std::vector<float> ties(30000);
  for (size_t i = 0; i < ties.size(); ++i) ties[i] = static_cast<float>(i % 17) - 8.0f;
  cases.push_back(ties);
  for (const std::vector<float>& values : cases) {
    const size_t n = values.size();
    const std::vector<size_t> ranks = {n - 1, 0, n / 2, n / 3, n / 2, QuartileRanks(n)[0], 7 * n / 8, n + 5};
    const std::vector<float> got = OrderStatistics(values, ranks);
    ASSERT_EQ(got.size(), ranks.size());
    for (size_t i = 0; i < ranks.size(); ++i) {
      std::vector<float> sorted = values;
      const size_t k = std::min(ranks[i], n - 1);
      std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(k), sorted.end());
      EXPECT_EQ(got[i], sorted[k]) << "n " << n << " rank " << ranks[i];
    }
  }
  EXPECT_TRUE(OrderStatistics({}, {0, 1}).empty());
}

}  // namespace
}  // namespace sss
