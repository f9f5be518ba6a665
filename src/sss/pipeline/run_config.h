#pragma once
// Maps `sss-slam run --config FILE` (YAML) onto the back-end options: sections `relative_pose`
// and `pose_graph`, and `matching` for the matcher's main knobs. Unknown keys, wrong types and
// invalid values are errors naming the file and line.

#include <filesystem>
#include <string>
#include <vector>

#include "sss/match/survey_matcher.h"
#include "sss/slam/pose_graph.h"
#include "sss/slam/relative_pose.h"

namespace sss::pipeline {

struct RunConfigTargets {
  match::SurveyMatchOptions* matching;
  slam::RelativePoseOptions* relative;
  slam::PoseGraphOptions* graph;
};

void ApplyRunConfig(const std::filesystem::path& file, const RunConfigTargets& targets);
void ApplyRunConfigText(const std::string& yaml, const std::string& source, const RunConfigTargets& targets);

struct RunConfigKey {
  std::string section, key;
  std::string value;  // as YAML text
  std::string type;   // "float", "int", "bool" or "str"
  std::string doc;    // unit and meaning
};

// Every key with its current value (in the order of RunConfigYaml).
std::vector<RunConfigKey> RunConfigKeys(const RunConfigTargets& targets);

// Every key with its current value, unit and meaning, as YAML.
std::string RunConfigYaml(const RunConfigTargets& targets);

}  // namespace sss::pipeline
