#pragma once
// A simulated survey written as a survey folder (docs/formats.md, docs/simulator.md): the survey
// with its truth, simulation.yaml (the effective config), truth/simulation_report.json, the
// position fixes and their true errors, and previews of the waterfalls and the seabed.

#include <filesystem>
#include <functional>
#include <map>
#include <string>

#include "sss/sim/options.h"
#include "sss/sim/simulator.h"

namespace sss::pipeline {

struct SimulationFolderOptions {
  bool previews = true;     // previews/*.png (waterfalls, seabed map)
  int map_size_px = 1600;   // longest side of previews/seabed_map.png, px
};

// Correspondence counts per swath pair, "a-b" -> count.
std::map<std::string, int> CorrespondencesPerPair(const Survey& survey);

// Fix counts by source, and the outliers among them.
struct FixCounts {
  std::map<std::string, int> per_source;
  int outliers = 0;
};
FixCounts CountFixes(const sim::SimulationResult& result);

// Writes the folder (replacing a survey folder there; see io::WriteSurvey). `progress` gets the
// stage and the fraction of the whole simulation (0.95.. 1).
void WriteSimulationFolder(const sim::SimulationResult& result, const sim::SimulatorOptions& options,
                           const std::filesystem::path& out, const SimulationFolderOptions& folder = {},
                           const std::function<void(const std::string&, double)>& progress = {});

}  // namespace sss::pipeline
