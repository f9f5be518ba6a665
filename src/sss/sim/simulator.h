#pragma once
// The survey simulator: seabed, vehicle, dead reckoning, waterfalls and oracle correspondences,
// assembled into a Survey with ground truth.

#include <functional>
#include <string>
#include <vector>

#include "sss/core/position_fix.h"
#include "sss/core/survey.h"
#include "sss/sim/fixes.h"
#include "sss/sim/options.h"
#include "sss/sim/seabed.h"
#include "sss/sim/vehicle.h"

namespace sss::sim {

struct StageTime {
  std::string stage;
  double seconds = 0.0;
};

struct SimulationReport {
  DriftStatistics drift;
  int pings = 0;
  int glitch_pings = 0;
  int boulders = 0;
  int debris = 0;
  int trawl_marks = 0;
  Extent seabed_extent;
  std::vector<StageTime> timings;
};

struct SimulationResult {
  Survey survey;  // swaths with DR navigation, bathymetry, truth
  Seabed seabed;
  SimulationReport report;
  // Absolute position fixes (options.fixes; none by default), in time order, and what each got
  // wrong: fix_truth[i] belongs to fixes[i].
  std::vector<PositionFix> fixes;
  std::vector<FixTruth> fix_truth;
};

// Called with a stage name and the fraction of all work done, in [0, 1].
using ProgressCallback = std::function<void(const std::string& stage, double fraction)>;

// Runs the whole simulation. With options.fixes.surface_gnss and ins_initialised_from_gnss the
// logged navigation (survey.swaths[].nav, and report.drift) starts at the first GNSS fix.
// Preconditions: options.Check() is empty.
SimulationResult Simulate(const SimulatorOptions& options, const ProgressCallback& progress = {});

// The names of the built-in presets ("small", "paper", "micro-auv", "rocky", "relief", "tracked",
// "campaign"; see docs/simulator.md), and a preset's options.
std::vector<std::string> PresetNames();
// Throws std::invalid_argument for an unknown name.
SimulatorOptions PresetOptions(const std::string& name);

}  // namespace sss::sim
