// The built-in presets: valid options, and the properties each preset is there to exercise.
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

}  // namespace
}  // namespace sss::sim
