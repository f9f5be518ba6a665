// The survey's nadir depths (vehicle depth + altitude under every ping) and the nearest of them
// to a point, as the relative poses' depth prior uses them.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sss/slam/nadir_depth.h"

namespace sss::slam {
namespace {

// A line along north at `east_m`, one ping per 0.5 m, the vehicle at 10 m depth and the seabed
// at `seabed_m` (so altitude = seabed - 10).
Trajectory Line(double east_m, double seabed_m, double length_m = 100.0) {
  Trajectory t;
  for (double n = 0.0; n <= length_m; n += 0.5) {
    PingNav p;
    p.position_m = Eigen::Vector3d(n, east_m, 10.0);
    p.altitude_m = seabed_m - 10.0;
    t.push_back(p);
  }
  return t;
}

TEST(NadirDepthMapTest, FindsTheNearestLinesSeabed) {
  const NadirDepthMap map({Line(0.0, 30.0), Line(50.0, 35.0), Line(100.0, 40.0)}, 5.0);
  ASSERT_FALSE(map.empty());
  // Beside the middle line: its seabed, at the distance to its cell's mean nadir.
  const std::optional<NadirDepth> near = map.Nearest(Eigen::Vector2d(42.0, 47.0), 60.0);
  ASSERT_TRUE(near);
  EXPECT_DOUBLE_EQ(near->depth_m, 35.0);
  EXPECT_NEAR(near->distance_m, 3.0, 1.5);  // the cell's mean north is within half a cell
  // Between the first two, nearer the first.
  const std::optional<NadirDepth> between = map.Nearest(Eigen::Vector2d(50.0, 20.0), 60.0);
  ASSERT_TRUE(between);
  EXPECT_DOUBLE_EQ(between->depth_m, 30.0);
  EXPECT_NEAR(between->distance_m, 20.0, 1.5);
  // Nothing within reach.
  EXPECT_FALSE(map.Nearest(Eigen::Vector2d(50.0, 25.0), 10.0));
  EXPECT_FALSE(map.Nearest(Eigen::Vector2d(500.0, 500.0), 60.0));
  // Bad queries: none.
  EXPECT_FALSE(map.Nearest(Eigen::Vector2d(std::nan(""), 0.0), 60.0));
  EXPECT_FALSE(map.Nearest(Eigen::Vector2d(0.0, 0.0), -1.0));
}

TEST(NadirDepthMapTest, IgnoresPingsWithoutAltitudeAndAveragesEachCell) {
  Trajectory line = Line(0.0, 30.0, 4.5);  // 10 pings in the cell [0, 5) north
  for (size_t k = 0; k < line.size(); ++k) line[k].altitude_m = k % 2 ? 22.0 : 18.0;  // seabed 32 or 28
  line[3].altitude_m = std::numeric_limits<double>::quiet_NaN();
  line[5].altitude_m = 0.0;
  line[7].position_m.y() = std::numeric_limits<double>::infinity();
  const NadirDepthMap map({line}, 5.0);
  const std::optional<NadirDepth> d = map.Nearest(Eigen::Vector2d(2.0, 0.0), 10.0);
  ASSERT_TRUE(d);
  // Pings 0..9 without 3, 5, 7: seabed 28 at even k (0, 2, 4, 6, 8), 32 at k = 1, 9.
  EXPECT_NEAR(d->depth_m, (5 * 28.0 + 2 * 32.0) / 7.0, 1e-9);
  EXPECT_TRUE(NadirDepthMap({}, 5.0).empty());
  EXPECT_TRUE(NadirDepthMap({Trajectory{}}, 5.0).empty());
}

// One ping a thousand kilometres off (a navigation outlier) coarsens the grid instead of asking
// for 4e10 cells (at most 4e6).
TEST(NadirDepthMapTest, AnAbsurdExtentCoarsensTheGrid) {
  Trajectory line = Line(0.0, 30.0);
  PingNav outlier = line.back();
  outlier.position_m = Eigen::Vector3d(1e6, 1e6, 10.0);
  line.push_back(outlier);
  const NadirDepthMap map({line}, 5.0);
  ASSERT_FALSE(map.empty());
  const std::optional<NadirDepth> d = map.Nearest(Eigen::Vector2d(50.0, 0.0), 200.0);
  ASSERT_TRUE(d);
  EXPECT_DOUBLE_EQ(d->depth_m, 30.0);
}

// A query far outside the survey with an enormous reach returns at once: the grid's own
// distance decides, and the rings stop at the grid's far side.
TEST(NadirDepthMapTest, AFarQueryWithAHugeReachIsQuick) {
  const NadirDepthMap map({Line(0.0, 30.0, 1000.0)}, 5.0);
  EXPECT_FALSE(map.Nearest(Eigen::Vector2d(1e9, 1e9), 1e3));
  const std::optional<NadirDepth> d = map.Nearest(Eigen::Vector2d(500.0, 1e7), 1e12);
  ASSERT_TRUE(d);
  EXPECT_NEAR(d->distance_m, 1e7, 1.0);
}

}  // namespace
}  // namespace sss::slam
