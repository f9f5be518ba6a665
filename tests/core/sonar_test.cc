#include "sss/core/sonar.h"

#include <gtest/gtest.h>

namespace sss {
namespace {

TEST(SonarTest, ColumnRangeGeometry) {
  SonarDescription sonar;
  sonar.bins_per_side = 100;
  sonar.max_range_m = 50.0;  // 0.5 m bins
  // First starboard bin centre is half a bin out; last port column is the nearest port bin.
  EXPECT_DOUBLE_EQ(sonar.SlantRangeOfColumn(100), 0.25);
  EXPECT_DOUBLE_EQ(sonar.SlantRangeOfColumn(99), 0.25);
  EXPECT_DOUBLE_EQ(sonar.SlantRangeOfColumn(0), 49.75);
  EXPECT_DOUBLE_EQ(sonar.SlantRangeOfColumn(199), 49.75);
  EXPECT_EQ(sonar.SideOfColumn(99.4), Side::kPort);
  EXPECT_EQ(sonar.SideOfColumn(99.6), Side::kStarboard);
  for (double col : {0.0, 12.3, 99.2, 100.0, 150.7, 199.0}) {
    const Side side = sonar.SideOfColumn(col);
    EXPECT_NEAR(sonar.ColumnOfSlantRange(sonar.SlantRangeOfColumn(col), side), col, 1e-12);
  }
}

TEST(SonarTest, CheckRejectsBadValues) {
  SonarDescription sonar;
  EXPECT_EQ(sonar.Check(), "");
  sonar.bins_per_side = 0;
  EXPECT_NE(sonar.Check(), "");
  sonar = SonarDescription{};
  sonar.max_range_m = std::nan("");
  EXPECT_NE(sonar.Check(), "");
}

}  // namespace
}  // namespace sss
