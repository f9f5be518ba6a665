// The mosaic built along the true trajectory scores clearly better consistency than the one
// built along dead reckoning, on the `paper` and `micro-auv` presets (about 30 s each).
#include <gtest/gtest.h>

#include "sss/image/canonical.h"
#include "sss/mosaic/mosaic.h"
#include "sss/sim/simulator.h"

namespace sss::mosaic {
namespace {

double Consistency(const Survey& survey, const std::vector<Trajectory>& trajectories) {
  std::vector<image::SwathGeoreference> geos;
  std::vector<image::CanonicalSwath> canonical;
  const image::CanonicalOptions o;
  for (size_t s = 0; s < survey.swaths.size(); ++s) {
    geos.push_back(image::MakeCanonicalGeoreference(trajectories[s], survey.sonar, o));
    canonical.push_back(image::MakeCanonical(survey.swaths[s], survey.sonar, geos.back(), o));
  }
  return MeasureConsistency(BuildMosaic(canonical, geos, {}), {}).mean_ncc;
}

class MosaicPresetTest : public ::testing::TestWithParam<const char*> {};

TEST_P(MosaicPresetTest, TruthMosaicIsClearlyMoreConsistentThanDeadReckoning) {
  const sim::SimulationResult r = sim::Simulate(sim::PresetOptions(GetParam()));
  std::vector<Trajectory> dr;
  for (const Swath& s : r.survey.swaths) dr.push_back(s.nav);
  const double truth = Consistency(r.survey, r.survey.truth->trajectory);
  const double dead_reckoning = Consistency(r.survey, dr);
  RecordProperty("ncc_truth", std::to_string(truth));
  RecordProperty("ncc_dr", std::to_string(dead_reckoning));
  EXPECT_GT(truth, 0.35);  // micro-auv: ~0.46 with the flat model on its 2 m hills
  EXPECT_GT(truth, dead_reckoning + 0.15) << "truth " << truth << ", DR " << dead_reckoning;
}

INSTANTIATE_TEST_SUITE_P(Presets, MosaicPresetTest, ::testing::Values("paper", "micro-auv"));

}  // namespace
}  // namespace sss::mosaic
