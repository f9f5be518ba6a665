#include "sss/mosaic/mosaic.h"

#include <cmath>

#include <gtest/gtest.h>

#include "../image/test_surveys.h"
#include "sss/image/footprint.h"

namespace sss::mosaic {
namespace {

struct Front {
  std::vector<image::SwathGeoreference> geos;
  std::vector<image::CanonicalSwath> canonical;
};

Front MakeFront(const Survey& survey, const std::vector<Trajectory>& trajectories) {
  Front f;
  const image::CanonicalOptions o;
  for (size_t s = 0; s < survey.swaths.size(); ++s) {
    f.geos.push_back(image::MakeCanonicalGeoreference(trajectories[s], survey.sonar, o));
    f.canonical.push_back(image::MakeCanonical(survey.swaths[s], survey.sonar, f.geos.back(), o));
  }
  return f;
}

std::vector<Trajectory> Logged(const Survey& survey) {
  std::vector<Trajectory> out;
  for (const Swath& s : survey.swaths) out.push_back(s.nav);
  return out;
}

// A single bright canonical pixel lands in the mosaic cell under its geo-referenced position.
TEST(MosaicTest, PixelLandsWhereItIsGeoreferenced) {
  const sim::SimulationResult r = sim::Simulate(test::SmallOn(test::Relief::kFlat, test::Texture::kUniform));
  Front f = MakeFront(r.survey, r.survey.truth->trajectory);
  f.geos.erase(f.geos.begin() + 1, f.geos.end());
  f.canonical.erase(f.canonical.begin() + 1, f.canonical.end());
  image::CanonicalSwath& c = f.canonical[0];
  c.intensity.setTo(1.0f);
  const int ping = 180, column = 330;
  ASSERT_TRUE(c.mask(ping, column));
  c.intensity(ping, column) = 1000.0f;
  MosaicOptions o;
  o.resolution_m = 0.05;
  const Mosaic m = BuildMosaic(f.canonical, f.geos, o);
  cv::Point peak;
  cv::minMaxLoc(m.intensity, nullptr, nullptr, nullptr, &peak, m.intensity == m.intensity);
  const Eigen::Vector3d expected = f.geos[0].WorldOfGroundPixel(ping, column);
  const double north = m.grid.north_max_m - (peak.y + 0.5) * m.grid.resolution_m;
  const double east = m.grid.east_min_m + (peak.x + 0.5) * m.grid.resolution_m;
  EXPECT_LT(std::hypot(north - expected.x(), east - expected.y()), 0.1);
  EXPECT_EQ(m.coverage(peak.y, peak.x), 1);
}

TEST(MosaicTest, ConsistencyOfIdenticalAndIndependentLayers) {
  Mosaic m;
  m.grid = {100.0, 0.0, 0.25, 200, 200};
  cv::Mat_<float> texture(200, 200), noise(200, 200);
  cv::randu(texture, 0.5, 2.0);
  cv::randu(noise, 0.5, 2.0);
  m.layers = {texture.clone(), texture.clone(), noise};
  m.layers[1].colRange(100, 200).setTo(std::nan(""));  // swath 1 sees half
  const ConsistencyReport report = MeasureConsistency(m, ConsistencyOptions{});
  ASSERT_EQ(report.pairs.size(), 3u);
  EXPECT_NEAR(report.pairs[0].ncc, 1.0, 1e-6);                     // 0-1: the same seabed
  EXPECT_NEAR(report.pairs[0].shared_area_m2, 50.0 * 25.0, 1e-6);  // half of 50 m x 50 m
  EXPECT_LT(std::abs(report.pairs[1].ncc), 0.15);                  // 0-2: independent
}

TEST(MosaicTest, TruthIsMoreConsistentThanDeadReckoningOnSmall) {
  const sim::SimulationResult r = sim::Simulate(sim::PresetOptions("small"));
  const Front truth = MakeFront(r.survey, r.survey.truth->trajectory);
  const Front dr = MakeFront(r.survey, Logged(r.survey));
  const double ncc_truth = MeasureConsistency(BuildMosaic(truth.canonical, truth.geos, {}), {}).mean_ncc;
  const double ncc_dr = MeasureConsistency(BuildMosaic(dr.canonical, dr.geos, {}), {}).mean_ncc;
  EXPECT_GT(ncc_truth, 0.3) << "DR " << ncc_dr;
  EXPECT_GT(ncc_truth, ncc_dr + 0.1);
}

TEST(FootprintTest, OverlapsOfTheSmallLawnmower) {
  const sim::SimulationResult r = sim::Simulate(sim::PresetOptions("small"));
  const Front f = MakeFront(r.survey, r.survey.truth->trajectory);
  image::FootprintOptions o;
  std::vector<std::vector<Eigen::Vector2d>> footprints;
  for (const image::SwathGeoreference& g : f.geos) footprints.push_back(image::SwathFootprint(g, o));
  const image::OverlapReport report = image::MeasureOverlaps(footprints, o);
  ASSERT_EQ(report.pairs.size(), 3u);
  // Straight parts: swaths are 2 x 40 m wide, lines 25 m apart: neighbours share 55 m of width,
  // lines 0 and 2 share 30 m, along ~90 m of line (plus turns).
  const image::SwathOverlap& p01 = report.pairs[0];
  const image::SwathOverlap& p02 = report.pairs[1];
  EXPECT_EQ(p01.swath_b, 1);
  EXPECT_EQ(p02.swath_b, 2);
  EXPECT_NEAR(p02.area_m2 / p01.area_m2, 30.0 / 55.0, 0.15);
  EXPECT_GT(p01.area_m2, 55.0 * 60.0);
  EXPECT_LT(p01.area_m2, 55.0 * 150.0);
  EXPECT_EQ(report.Overlapping(0.05).size(), 3u);
  EXPECT_EQ(report.Overlapping(0.9).size(), 0u);
}

}  // namespace
}  // namespace sss::mosaic
