#pragma once
// matches.csv: `swath_a,ping_a,bin_a,swath_b,ping_b,bin_b,score` (raw waterfall pixels,
// fractional; score = descriptor distance, lower is better).

#include <filesystem>
#include <vector>

#include "sss/core/survey.h"

namespace sss::io {

void WriteMatchesCsv(const std::filesystem::path& path, const std::vector<PixelMatch>& matches);
// Throws sss::InputError naming the file and line for bad rows; `expected_swaths` >= 0 checks
// swath indices.
std::vector<PixelMatch> ReadMatchesCsv(const std::filesystem::path& path, int expected_swaths = -1);

}  // namespace sss::io
