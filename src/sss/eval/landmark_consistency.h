#pragma once
// Landmark consistency error (paper Fig. 8): for each correspondence between two raw waterfall
// pixels (the oracle's, or annotations made by hand), cast both pixels with the evaluated
// trajectory onto the seabed and take the distance between the two seabed points. Zero along
// the true trajectory (up to the ray-casting tolerance); it grows with the trajectory's error
// and needs no truth trajectory, only the correspondences and a seabed.

#include <vector>

#include "sss/core/bathymetry.h"
#include "sss/core/sonar.h"
#include "sss/core/sonar_geometry.h"
#include "sss/core/survey.h"
#include "sss/eval/error_stats.h"
#include "sss/image/ping_frame.h"

namespace sss::eval {

struct LandmarkConsistencyOptions {
  // The seabed the pixels are cast onto: the bathymetry grid (ray casting, the paper's mesh) or,
  // when there is none, a flat seabed at each ping's depth + altitude.
  image::SeabedModel seabed = image::SeabedModel::kBathymetry;
};

// The consistency of the correspondences of one swath pair (or of all: swath_a = swath_b = -1).
struct PairLandmarkConsistency {
  int swath_a = -1, swath_b = -1;
  int correspondences = 0;  // given
  ErrorStats distance_m;    // over the correspondences whose two pixels both reach the seabed
};

struct LandmarkConsistency {
  std::vector<PairLandmarkConsistency> pairs;  // ordered by (swath_a, swath_b)
  PairLandmarkConsistency overall;
  // Per correspondence, in input order: the distance, m, or a negative value when a pixel does
  // not reach the seabed (water column, off the grid).
  std::vector<double> distance_m;
};

// `correspondences`: raw pixels (ping = row, bin = column) of two swaths; swath indices must be
// valid for `trajectories` (std::invalid_argument if not). `bathymetry` may be null only for
// SeabedModel::kFlat.
LandmarkConsistency MeasureLandmarkConsistency(const std::vector<PixelMatch>& correspondences,
                                               const std::vector<Trajectory>& trajectories,
                                               const SonarDescription& sonar, const BathymetryGrid* bathymetry,
                                               const LandmarkConsistencyOptions& options = {});

// The oracle correspondences as pixel pairs (score 0).
std::vector<PixelMatch> PixelPairsOf(const std::vector<Correspondence>& correspondences);

}  // namespace sss::eval
