#pragma once
// Maps simulator config files (YAML) onto SimulatorOptions, and back. One field table
// serves reading, writing (--print-config, simulation.yaml) and the documentation.

#include <filesystem>
#include <string>

#include "sss/sim/options.h"

namespace sss::sim {

// Applies the keys of the YAML file on top of `options`. Throws sss::InputError naming the file
// and line for unreadable YAML, unknown keys, wrong types and invalid values.
void ApplySimulatorConfig(const std::filesystem::path& file, SimulatorOptions& options);
// Same, from YAML text (`source` names it in errors).
void ApplySimulatorConfigText(const std::string& yaml, const std::string& source,
                              SimulatorOptions& options);

// Every field as YAML, each with its unit and meaning as a comment.
std::string SimulatorConfigYaml(const SimulatorOptions& options);

}  // namespace sss::sim
