#include "sss/image/georeference.h"

#include <algorithm>
#include <optional>

#include <gtest/gtest.h>

#include "sss/image/canonical.h"
#include "test_surveys.h"

namespace sss::image {
namespace {

using test::Relief;
using test::Texture;

// Largest distance between the seabed points of the two pixels of every oracle correspondence,
// geo-referenced with the true trajectory.
double WorstOracleDisagreement(const sim::SimulationResult& r, SeabedModel model) {
  const RangeAxis axis = CanonicalGroundAxis(r.survey.sonar, {});
  std::vector<SwathGeoreference> geos;
  for (const Trajectory& t : r.survey.truth->trajectory)
    geos.emplace_back(t, r.survey.sonar, axis, model, &*r.survey.bathymetry);
  double worst = 0.0;
  for (const Correspondence& c : r.survey.truth->correspondences) {
    const std::optional<Eigen::Vector3d> a = geos[c.swath_a].WorldOfRawPixel(c.ping_a, c.bin_a);
    const std::optional<Eigen::Vector3d> b = geos[c.swath_b].WorldOfRawPixel(c.ping_b, c.bin_b);
    if (!a || !b) return 1e9;
    worst = std::max({worst, (*a - *b).norm(), (*a - c.point_world_m).norm()});
  }
  return worst;
}

TEST(GeoreferenceTest, OracleCorrespondencesMeetOnAFlatSeabed) {
  const sim::SimulationResult r = sim::Simulate(test::SmallOn(Relief::kFlat, Texture::kTextured));
  const double half_bin = 0.5 * CanonicalGroundAxis(r.survey.sonar, {}).bin_size_m;
  EXPECT_LT(WorstOracleDisagreement(r, SeabedModel::kFlat), half_bin);
}

TEST(GeoreferenceTest, OracleCorrespondencesMeetOnASlopedSeabedWithRayCasting) {
  const sim::SimulationResult r = sim::Simulate(test::SmallOn(Relief::kSloped, Texture::kTextured));
  const double half_bin = 0.5 * CanonicalGroundAxis(r.survey.sonar, {}).bin_size_m;
  EXPECT_LT(WorstOracleDisagreement(r, SeabedModel::kBathymetry), half_bin);
  // The flat model is wrong on this seabed: the test can tell the two apart.
  EXPECT_GT(WorstOracleDisagreement(r, SeabedModel::kFlat), 4.0 * half_bin);
}

TEST(GeoreferenceTest, PixelWorldPixelRoundTrip) {
  for (Relief relief : {Relief::kFlat, Relief::kSloped}) {
    const sim::SimulationResult r = sim::Simulate(test::SmallOn(relief, Texture::kUniform));
    const SeabedModel model = relief == Relief::kFlat ? SeabedModel::kFlat : SeabedModel::kBathymetry;
    const RangeAxis axis = CanonicalGroundAxis(r.survey.sonar, {});
    const SwathGeoreference geo(r.survey.swaths[1].nav, r.survey.sonar, axis, model, &*r.survey.bathymetry);
    int checked = 0;
    for (double ping = 80.3; ping < geo.NumPings() - 80; ping += 37.1)
      for (double column : {12.2, 100.0, 230.7, 290.5, 400.25, 500.9}) {
        const Eigen::Vector3d world = geo.WorldOfGroundPixel(ping, column);
        // In turns a far point can be crossed again by another ping's plane: take the nearest.
        auto nearest = [&](std::vector<PixelObservation> all) {
          EXPECT_FALSE(all.empty());
          return *std::min_element(all.begin(), all.end(), [&](const auto& a, const auto& b) {
            return std::abs(a.ping - ping) < std::abs(b.ping - ping);
          });
        };
        const PixelObservation back = nearest(geo.GroundPixelsOfWorld(world));
        EXPECT_NEAR(back.ping, ping, 0.05);
        EXPECT_NEAR(back.column, column, 0.05);
        const PixelObservation raw = nearest(geo.RawPixelsOfWorld(world));
        const std::optional<Eigen::Vector3d> raw_world = geo.WorldOfRawPixel(raw.ping, raw.column);
        ASSERT_TRUE(raw_world);
        EXPECT_LT((*raw_world - world).norm(), 0.05 * r.survey.sonar.BinSizeM());
        ++checked;
      }
    EXPECT_GT(checked, 30);
  }
}

}  // namespace
}  // namespace sss::image
