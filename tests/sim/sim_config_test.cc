#include "sss/sim/sim_config.h"

#include <gtest/gtest.h>

#include "sss/core/error.h"
#include "sss/sim/simulator.h"

namespace sss::sim {
namespace {

std::string ErrorOf(const std::string& yaml) {
  sim::SimulatorOptions options = sim::PresetOptions("small");
  try {
    ApplySimulatorConfigText(yaml, "my.yaml", options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SimConfigTest, OverridesKeys) {
  sim::SimulatorOptions options = sim::PresetOptions("small");
  ApplySimulatorConfigText(
      "seed: 42\nsonar:\n  bins_per_side: 128\n  port_lever_arm_m: [1, -0.5, 0.25]\n"
      "vehicle:\n  altitude_mode: constant_depth\nimaging:\n  speckle: none\n",
      "my.yaml", options);
  EXPECT_EQ(options.seed, 42u);
  EXPECT_EQ(options.sonar.bins_per_side, 128);
  EXPECT_EQ(options.sonar.port_lever_arm_m, Eigen::Vector3d(1, -0.5, 0.25));
  EXPECT_EQ(options.vehicle.altitude_mode, sim::AltitudeMode::kConstantDepth);
  EXPECT_EQ(options.imaging.speckle, sim::SpeckleModel::kNone);
  EXPECT_EQ(options.plan.lines, 3);  // untouched keys keep the preset's value
}

TEST(SimConfigTest, FixesSectionSetsTheFixOptions) {
  sim::SimulatorOptions options = sim::PresetOptions("small");
  EXPECT_FALSE(options.fixes.Enabled());
  ApplySimulatorConfigText(
      "fixes:\n  surface_gnss: true\n  usbl_interval_s: 12.5\n  usbl_outlier_fraction: 0\n"
      "  ins_initialised_from_gnss: false\n",
      "my.yaml", options);
  EXPECT_TRUE(options.fixes.surface_gnss);
  EXPECT_EQ(options.fixes.usbl_interval_s, 12.5);
  EXPECT_EQ(options.fixes.usbl_outlier_fraction, 0.0);
  EXPECT_FALSE(options.fixes.ins_initialised_from_gnss);
  EXPECT_EQ(options.fixes.usbl_sigma_m, 2.0);  // untouched
  const std::string printed = SimulatorConfigYaml(options);
  EXPECT_NE(printed.find("\nfixes:\n  surface_gnss: true  # "), std::string::npos) << printed;
  EXPECT_NE(printed.find("  ins_initialised_from_gnss: false  # "), std::string::npos);
  EXPECT_NE(printed.find("  usbl_sigma_m: 2  # m, "), std::string::npos);
}

TEST(SimConfigTest, ErrorsNameFileLineAndKey) {
  EXPECT_EQ(ErrorOf("seed: 1\nsonar:\n  bins: 3\n"), "my.yaml: line 3: unknown key 'sonar.bins'");
  EXPECT_EQ(ErrorOf("sonar:\n  max_range_m: far\n"),
            "my.yaml: line 2: sonar.max_range_m: expected a number");
  EXPECT_EQ(ErrorOf("plan:\n  lines: 2.5\n"), "my.yaml: line 2: plan.lines: expected an integer");
  EXPECT_EQ(ErrorOf("sonar:\n  port_lever_arm_m: [1, 2]\n"),
            "my.yaml: line 2: sonar.port_lever_arm_m: expected a list of 3 numbers [x, y, z]");
  EXPECT_EQ(ErrorOf("seabed:\n  cell_size_m: -1\n"),
            "my.yaml: seabed.cell_size_m: expected a number > 0");
  EXPECT_EQ(ErrorOf("vehicle:\n  altitude_mode: sideways\n"),
            "my.yaml: line 2: vehicle.altitude_mode: expected hold_altitude or constant_depth, got 'sideways'");
  EXPECT_NE(ErrorOf("sonar: [unclosed\n").find("my.yaml: line"), std::string::npos);
  EXPECT_EQ(ErrorOf("nonsense: 1\n"), "my.yaml: line 1: unknown key 'nonsense'");
  EXPECT_EQ(ErrorOf("fixes:\n  surface_gnss: maybe\n"),
            "my.yaml: line 2: fixes.surface_gnss: expected true or false");
  EXPECT_EQ(ErrorOf("fixes:\n  usbl_outlier_fraction: 1.5\n"),
            "my.yaml: fixes.usbl_outlier_fraction: expected a number in [0, 1]");
}

TEST(SimConfigTest, PrintedConfigReadsBackToTheSameOptions) {
  for (const std::string& preset : sim::PresetNames()) {
    const sim::SimulatorOptions original = sim::PresetOptions(preset);
    const std::string yaml = SimulatorConfigYaml(original);
    sim::SimulatorOptions reread = sim::PresetOptions("small");
    ApplySimulatorConfigText(yaml, "printed.yaml", reread);
    EXPECT_EQ(SimulatorConfigYaml(reread), yaml) << preset;
    EXPECT_EQ(reread.sonar.max_range_m, original.sonar.max_range_m);
    EXPECT_EQ(reread.dead_reckoning.drift_percent, original.dead_reckoning.drift_percent);
  }
}

}  // namespace
}  // namespace sss::sim
