#pragma once
// Side-scan image formation. For each ping and side, the sonar's across-track plane (and a fan of
// rays across the along-track beam width) is intersected with the seabed; every seabed sample is
// binned by its two-way travel time into a slant-range bin with backscatter
//   reflectivity x cos^2(incidence) (Lambertian) x vertical beam pattern x loss(r) x TVG(r),
// samples behind an occluder (acoustic shadow) return nothing, bins nearer than the first bottom
// return hold only noise (the water column), and each bin carries multiplicative speckle and
// additive noise.

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "sss/core/sonar.h"
#include "sss/core/survey.h"
#include "sss/sim/options.h"
#include "sss/sim/seabed.h"

namespace sss::sim {

// Noise-free mean intensity of one side of one ping, bins near range first (bin k covers slant
// range [k, k+1) * bin size). `altitude_m` sets the noise reference.
std::vector<double> RenderPingSide(const Seabed& seabed, const Eigen::Isometry3d& world_from_sensor,
                                   Side side, const SonarDescription& sonar,
                                   const ImagingOptions& options);

// The raw waterfall of one swath seen along `truth` (rows = pings, see sonar.h for columns).
// Speckle and noise are drawn per ping from HashSeed(seed, {swath, ping}).
cv::Mat_<float> RenderWaterfall(const Seabed& seabed, const Trajectory& truth,
                                const SonarDescription& sonar, const ImagingOptions& options,
                                uint64_t seed, int swath, int threads = 0,
                                int* glitch_pings = nullptr);

}  // namespace sss::sim
