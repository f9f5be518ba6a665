#pragma once
// Maps simulator config files (YAML) onto sss::sim::SimulatorOptions, and back. One field table
// serves reading, writing (--print-config, simulation.yaml) and the documentation.

#include <filesystem>
#include <string>

#include "sss/sim/options.h"

namespace sss::app {

// Applies the keys of the YAML file on top of `options`. Throws sss::InputError naming the file
// and line for unreadable YAML, unknown keys, wrong types and invalid values.
void ApplySimulatorConfig(const std::filesystem::path& file, sss::sim::SimulatorOptions& options);
// Same, from YAML text (`source` names it in errors).
void ApplySimulatorConfigText(const std::string& yaml, const std::string& source,
                              sss::sim::SimulatorOptions& options);

// Every field as YAML, each with its unit and meaning as a comment.
std::string SimulatorConfigYaml(const sss::sim::SimulatorOptions& options);

}  // namespace sss::app
