// End-to-end properties of the simulated `small` survey.
#include "sss/sim/simulator.h"

#include <map>
#include <optional>

#include <gtest/gtest.h>

#include "sss/core/sonar_geometry.h"

namespace sss::sim {
namespace {

const SimulationResult& SmallSurvey() {
  static const SimulationResult result = Simulate(PresetOptions("small"));
  return result;
}

TEST(SimulatorTest, SmallPresetShape) {
  const SimulationResult& r = SmallSurvey();
  const SimulatorOptions o = PresetOptions("small");
  ASSERT_EQ(r.survey.swaths.size(), 3u);
  for (const Swath& swath : r.survey.swaths) {
    EXPECT_GT(swath.NumPings(), 250);
    EXPECT_LT(swath.NumPings(), 600);
    EXPECT_EQ(swath.waterfall.rows, swath.NumPings());
    EXPECT_EQ(swath.waterfall.cols, 2 * o.sonar.bins_per_side);
  }
  ASSERT_TRUE(r.survey.truth);
  EXPECT_EQ(r.survey.truth->trajectory.size(), 3u);
  ASSERT_TRUE(r.survey.bathymetry);
}

// Every oracle correspondence, cast from its two pixels with the true poses onto the seabed,
// lands on the same seabed point within a tenth of a bin.
TEST(SimulatorTest, OracleCorrespondencesProjectToTheSamePoint) {
  const SimulationResult& r = SmallSurvey();
  const SonarDescription& sonar = r.survey.sonar;
  const std::vector<Correspondence>& all = r.survey.truth->correspondences;
  std::map<std::pair<int, int>, int> per_pair;
  for (const Correspondence& c : all) ++per_pair[{c.swath_a, c.swath_b}];
  // All three line pairs overlap; the paper annotated 250-500 per pair.
  ASSERT_EQ(per_pair.size(), 3u);
  for (const auto& [pair, count] : per_pair) EXPECT_GE(count, 100) << pair.first << "-" << pair.second;

  auto cast = [&](int swath, double ping, double column) {
    const Side side = sonar.SideOfColumn(column);
    const Eigen::Isometry3d sensor =
        WorldFromSensorAtPing(r.survey.truth->trajectory[swath], ping, sonar, side);
    return CastSlantRangeOntoSeabed(sensor, side, sonar.SlantRangeOfColumn(column),
                                    *r.survey.bathymetry);
  };
  const double tolerance = 0.1 * sonar.BinSizeM();
  for (const Correspondence& c : all) {
    const std::optional<Eigen::Vector3d> a = cast(c.swath_a, c.ping_a, c.bin_a);
    const std::optional<Eigen::Vector3d> b = cast(c.swath_b, c.ping_b, c.bin_b);
    ASSERT_TRUE(a && b);
    EXPECT_LT((*a - *b).norm(), tolerance);
    EXPECT_LT((*a - c.point_world_m).norm(), tolerance);
  }
}

TEST(SimulatorTest, DeterministicForASeedAndIndependentOfThreads) {
  SimulatorOptions o = PresetOptions("small");
  o.seed = 7;
  o.threads = 1;
  const SimulationResult one = Simulate(o);
  o.threads = 2;
  const SimulationResult two = Simulate(o);
  o.seed = 8;
  const SimulationResult other = Simulate(o);
  ASSERT_EQ(one.survey.swaths.size(), two.survey.swaths.size());
  for (size_t w = 0; w < one.survey.swaths.size(); ++w) {
    EXPECT_EQ(cv::norm(one.survey.swaths[w].waterfall, two.survey.swaths[w].waterfall, cv::NORM_INF), 0.0);
    for (size_t p = 0; p < one.survey.swaths[w].nav.size(); ++p)
      EXPECT_EQ(one.survey.swaths[w].nav[p].position_m, two.survey.swaths[w].nav[p].position_m);
  }
  EXPECT_EQ(one.survey.truth->correspondences.size(), two.survey.truth->correspondences.size());
  EXPECT_GT(cv::norm(one.survey.swaths[0].waterfall.rowRange(0, 100),
                     other.survey.swaths[0].waterfall.rowRange(0, 100), cv::NORM_INF), 0.0);
}

TEST(SimulatorTest, ImageLooksLikeSideScan) {
  // Water column darker than the seabed by a wide margin; intensity falls off with range.
  const SimulationResult& r = SmallSurvey();
  const SonarDescription& sonar = r.survey.sonar;
  const cv::Mat_<float>& w = r.survey.swaths[1].waterfall;
  const int n = sonar.bins_per_side;
  const double altitude_bins = 6.0 / sonar.BinSizeM();  // small: 6 m altitude
  const int water_end = static_cast<int>(0.7 * altitude_bins);
  const cv::Rect water(n + 3, 0, water_end - 3, w.rows);  // skip the transmit pulse
  const cv::Rect near(n + static_cast<int>(1.5 * altitude_bins), 0, 20, w.rows);
  const cv::Rect far(2 * n - 30, 0, 20, w.rows);
  const double water_mean = cv::mean(w(water))[0];
  const double near_mean = cv::mean(w(near))[0], far_mean = cv::mean(w(far))[0];
  EXPECT_LT(water_mean, 0.05 * near_mean);
  EXPECT_GT(near_mean, 2.0 * far_mean);
  // Speckle: within a uniform-looking patch the coefficient of variation is near 1/sqrt(looks)
  // times the texture; it must be well above zero.
  cv::Scalar mean, stddev;
  cv::meanStdDev(w(cv::Rect(n + 100, 50, 10, 200)), mean, stddev);
  EXPECT_GT(stddev[0] / mean[0], 0.4);
}

TEST(SimulatorOptionsTest, CheckNamesTheBadField) {
  SimulatorOptions o = PresetOptions("paper");
  EXPECT_EQ(o.Check(), "");
  o.seabed.cell_size_m = -1.0;
  EXPECT_EQ(o.Check().rfind("seabed.cell_size_m", 0), 0u) << o.Check();
  o = PresetOptions("paper");
  o.imaging.speckle_looks = 0;
  EXPECT_EQ(o.Check().rfind("imaging.speckle_looks", 0), 0u) << o.Check();
  o = PresetOptions("paper");
  o.sonar.bins_per_side = 0;
  EXPECT_EQ(o.Check().rfind("sonar.bins_per_side", 0), 0u) << o.Check();
  EXPECT_THROW(PresetOptions("nope"), std::invalid_argument);
}

}  // namespace
}  // namespace sss::sim
