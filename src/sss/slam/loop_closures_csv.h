#pragma once
// loop_closures.csv (docs/formats.md): every relative-pose problem of a run, one row each, with
// its outcome ("accepted" rows are the pose graph's loop closures).

#include <filesystem>
#include <vector>

#include "sss/slam/loop_closure.h"

namespace sss::slam {

void WriteLoopClosuresCsv(const std::filesystem::path& path, const std::vector<slam::LoopClosure>& closures);

// The covariance comes back diagonal (the file keeps the sigmas). Files without a `status`
// column (older runs) hold accepted closures only. Bad cells are sss::InputErrors naming the line.
std::vector<slam::LoopClosure> ReadLoopClosuresCsv(const std::filesystem::path& path);

}  // namespace sss::slam
