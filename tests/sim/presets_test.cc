// The built-in presets: valid options, and the properties each preset is there to exercise.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "sss/sim/seabed.h"
#include "sss/sim/simulator.h"
#include "sss/sim/vehicle.h"

namespace sss::sim {
namespace {

TEST(PresetsTest, EveryPresetPassesCheck) {
  for (const std::string& name : PresetNames()) {
    const SimulatorOptions o = PresetOptions(name);
    EXPECT_EQ(o.Check(), "") << name;
    EXPECT_EQ(o.name, name);
  }
  EXPECT_THROW(PresetOptions("rocks"), std::invalid_argument);
}

// Boulders per hectare on a seabed generated with `seabed` over 600 m x 600 m (1 m cells: the
// count does not depend on the cell size).
double BouldersPerHectare(SeabedOptions seabed, uint64_t seed) {
  seabed.cell_size_m = 1.0;
  const Seabed s = GenerateSeabed(seabed, {0.0, 600.0, 0.0, 600.0}, seed);
  const double hectares = s.bathymetry.Rows() * s.bathymetry.Cols() * 1.0 / 1e4;
  return s.boulders / hectares;
}

TEST(PresetsTest, BoulderFieldsMultiplyTheDensityInAShareOfTheArea) {
  SeabedOptions o;
  o.boulders_per_hectare = 10.0;
  EXPECT_NEAR(BouldersPerHectare(o, 1), 10.0, 0.05);  // no fields: exactly the density
  o.boulder_field_fraction = 0.3;
  o.boulder_field_factor = 5.0;
  o.boulder_field_size_m = 60.0;
  // Mean density 10 x (1 + 4 x 0.3) = 22/ha; the field share varies with the seed.
  for (uint64_t seed : {1, 2, 3}) {
    const double density = BouldersPerHectare(o, seed);
    EXPECT_GT(density, 16.0) << "seed " << seed;
    EXPECT_LT(density, 28.0) << "seed " << seed;
  }
}

// rocky: INS/DVL-style DR of known sign, dense boulders, and far-range overlap seen from opposite
// sides, at no more pings x bins than paper.
TEST(PresetsTest, RockyHasInsErrorsDenseBouldersAndOppositeSideOverlap) {
  const SimulatorOptions o = PresetOptions("rocky");
  const SimulatorOptions paper = PresetOptions("paper");
  ASSERT_EQ(o.Check(), "");
  const DeadReckoningOptions& dr = o.dead_reckoning;
  EXPECT_GT(dr.heading_bias_rad, 0.0);
  EXPECT_GT(dr.speed_scale_error, 0.0);
  EXPECT_GT(dr.heading_random_walk_rad_per_sqrt_s, 0.0);
  EXPECT_GT(dr.velocity_noise_mps, 0.0);
  EXPECT_GE(dr.drift_percent, 0.1);
  EXPECT_LE(dr.drift_percent, 0.2);

  const SeabedOptions& b = o.seabed;
  EXPECT_GE(b.boulders_per_hectare, 10.0);
  EXPECT_LE(b.boulder_radius_min_m, 0.25);
  EXPECT_GE(b.boulder_radius_max_m, 1.5);
  EXPECT_GE(BouldersPerHectare(b, 1), 20.0);  // ~25/ha with the fields
  EXPECT_GE(b.hill_amplitude_m, 1.5);
  EXPECT_GT(std::hypot(b.slope_north, b.slope_east), 0.005);
  EXPECT_GT(b.trawl_marks, 0);

  // Lines two apart meet midway, at one line spacing of ground range from each, well inside the
  // swath; lines three apart still overlap at far range.
  EXPECT_EQ(o.plan.lines, 5);
  const double ground_range =
      std::sqrt(std::pow(o.sonar.max_range_m, 2) - std::pow(o.vehicle.altitude_m, 2));
  EXPECT_GT(o.plan.line_spacing_m, 0.5 * ground_range);
  EXPECT_LT(o.plan.line_spacing_m, ground_range - 20.0);
  EXPECT_LT(3.0 * o.plan.line_spacing_m, 2.0 * ground_range);

  auto pixels = [](const SimulatorOptions& s) {
    return SurveyPath(s.plan).LengthM() / s.vehicle.speed_mps * s.sonar.ping_rate_hz *
           s.sonar.bins_per_side;
  };
  EXPECT_LT(pixels(o), pixels(paper));
}

// campaign: paper's survey scaled up (~10x the pings), in two blocks of >= 10 lines of >= 2 km
// with a cross line over all of them.
TEST(PresetsTest, CampaignIsTwoBlocksAndACrossLineOfPapersSurvey) {
  const SimulatorOptions o = PresetOptions("campaign");
  const SimulatorOptions paper = PresetOptions("paper");
  ASSERT_EQ(o.Check(), "");
  EXPECT_EQ(o.plan.blocks, 2);
  EXPECT_GE(o.plan.blocks * o.plan.lines, 20);
  EXPECT_GE(o.plan.line_length_m, 2000.0);
  EXPECT_TRUE(o.plan.cross_line);
  // The cross line lies where both blocks are (block 1 starts 1 km further along).
  EXPECT_GT(o.plan.cross_line_along_m, o.plan.block_offset_along_m);
  EXPECT_LT(o.plan.cross_line_along_m, o.plan.line_length_m);
  // Neighbouring lines overlap, also across the two blocks.
  const double ground_range =
      std::sqrt(std::pow(o.sonar.max_range_m, 2) - std::pow(o.vehicle.altitude_m, 2));
  EXPECT_LT(o.plan.line_spacing_m, ground_range);
  EXPECT_NEAR(o.plan.block_offset_across_m, o.plan.lines * o.plan.line_spacing_m, 1e-9);
  // The sonar, seabed and DR are paper's; the pings are 9-11x paper's.
  EXPECT_EQ(o.sonar.bins_per_side, paper.sonar.bins_per_side);
  EXPECT_EQ(o.seabed.trawl_marks, paper.seabed.trawl_marks);
  EXPECT_EQ(o.dead_reckoning.drift_percent, paper.dead_reckoning.drift_percent);
  const double ratio = SurveyPath(o.plan).LengthM() / SurveyPath(paper.plan).LengthM();
  EXPECT_GT(ratio, 9.0);
  EXPECT_LT(ratio, 11.0);
}

// tracked: rocky's survey with a DR error dominated by a heading bias >= 0.3 deg, and fixes.
TEST(PresetsTest, TrackedIsRockyWithAHeadingBiasAndFixes) {
  const SimulatorOptions o = PresetOptions("tracked");
  const SimulatorOptions rocky = PresetOptions("rocky");
  ASSERT_EQ(o.Check(), "");
  constexpr double kDeg = M_PI / 180.0;
  EXPECT_NEAR(o.dead_reckoning.heading_bias_rad, 0.35 * kDeg, 1e-12);
  EXPECT_EQ(o.dead_reckoning.speed_scale_error, 0.003);
  EXPECT_TRUE(o.fixes.surface_gnss);
  EXPECT_TRUE(o.fixes.ins_initialised_from_gnss);
  EXPECT_EQ(o.fixes.usbl_interval_s, 10.0);
  EXPECT_EQ(o.fixes.usbl_sigma_m, FixOptions().usbl_sigma_m);
  EXPECT_EQ(o.fixes.usbl_outlier_fraction, FixOptions().usbl_outlier_fraction);
  EXPECT_FALSE(rocky.fixes.Enabled());
  // The survey itself is rocky's.
  EXPECT_EQ(o.plan.lines, rocky.plan.lines);
  EXPECT_EQ(o.plan.line_length_m, rocky.plan.line_length_m);
  EXPECT_EQ(o.plan.line_spacing_m, rocky.plan.line_spacing_m);
  EXPECT_EQ(o.sonar.max_range_m, rocky.sonar.max_range_m);
  EXPECT_EQ(o.sonar.bins_per_side, rocky.sonar.bins_per_side);
  EXPECT_EQ(o.seabed.boulders_per_hectare, rocky.seabed.boulders_per_hectare);
  EXPECT_EQ(o.dead_reckoning.drift_percent, 0.05);  // a third of rocky's: the bias dominates

  // The configured bias is far larger than rocky's random-sign one (drift_percent / 100 x
  // sqrt((1 - world share) / 2) rad) and, over the survey, than the speed-scale error.
  const DeadReckoningOptions& dr = o.dead_reckoning;
  EXPECT_GT(dr.heading_bias_rad,
            5.0 * dr.drift_percent / 100.0 * std::sqrt((1.0 - dr.world_error_share) / 2.0));
  EXPECT_GT(dr.heading_bias_rad, std::abs(dr.speed_scale_error));
  // Alone, it rotates the DR about the start: the largest error is bias x the largest distance
  // from the start (~4 m), within the DVL noise (flat seabed, constant depth).
  SimulatorOptions flat = o;
  flat.vehicle.altitude_mode = AltitudeMode::kConstantDepth;
  const Seabed seabed = FlatSeabed({-1000, 1000, -1000, 1000}, 10.0, 60.0);
  const SurveyPath path(flat.plan);
  DeadReckoningOptions bias_only = dr;
  bias_only.drift_percent = 0.0;
  bias_only.speed_scale_error = 0.0;
  bias_only.heading_random_walk_rad_per_sqrt_s = 0.0;
  const VehicleTracks tracks = SimulateVehicle(path, flat.vehicle, bias_only,
                                               flat.sonar.ping_rate_hz, seabed.bathymetry, 1);
  double farthest_m = 0.0;
  const Eigen::Vector3d start = tracks.truth.front().front().position_m;
  for (const Trajectory& swath : tracks.truth)
    for (const PingNav& ping : swath)
      farthest_m = std::max(farthest_m, (ping.position_m - start).head<2>().norm());
  const double max_error_m = MeasureDrift(tracks.truth, tracks.dead_reckoning).max_error_m;
  const double predicted_m = dr.heading_bias_rad * farthest_m;
  EXPECT_NEAR(max_error_m, predicted_m, 0.1 * predicted_m);
  EXPECT_GT(max_error_m, 3.5);
  // About 175 USBL fixes (one per 10 s over ~1760 s).
  EXPECT_GT(path.LengthM() / o.vehicle.speed_mps / o.fixes.usbl_interval_s, 150.0);
}

}  // namespace
}  // namespace sss::sim
