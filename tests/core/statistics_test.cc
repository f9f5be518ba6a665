#include "sss/core/statistics.h"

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

}  // namespace
}  // namespace sss
