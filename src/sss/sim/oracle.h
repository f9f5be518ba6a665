#pragma once
// Oracle correspondences: seabed points seen in two swaths, with their exact (fractional)
// pixels in both raw waterfalls. They play the role of the paper's annotated keypoints.

#include <cstdint>
#include <vector>

#include "sss/core/survey.h"
#include "sss/sim/options.h"
#include "sss/sim/seabed.h"

namespace sss::sim {

// Candidate points are drawn uniformly over the seabed; a point is kept for a swath when it
// crosses that swath's across-track plane exactly once, within range, farther than
// options.min_ground_range_m from nadir, not in shadow, and without layover (casting its pixel
// back onto the seabed returns the point). One correspondence per pair of swaths that keep it.
std::vector<Correspondence> GenerateOracleCorrespondences(const Seabed& seabed,
                                                          const std::vector<Trajectory>& truth,
                                                          const SonarDescription& sonar,
                                                          const OracleOptions& options,
                                                          uint64_t seed, int threads = 0);

}  // namespace sss::sim
