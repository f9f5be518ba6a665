#pragma once
// Landmark depth error (paper Fig. 12): how far the landmarks solved by the two-ping relative
// pose problems lie above or below the seabed, with and without the depth prior. The error of a
// landmark is its depth minus the bathymetry's depth at its horizontal position (positive =
// below the seabed). Landmarks are in the world frame of swath a's DR pose, so the bathymetry is
// sampled at a position off by DR's horizontal error there: on a seabed of slope s that adds up
// to s x that error (the same with and without the prior).

#include <vector>

#include "sss/core/bathymetry.h"
#include "sss/eval/error_stats.h"
#include "sss/slam/relative_pose.h"

namespace sss::eval {

struct LandmarkDepthError {
  ErrorStats absolute_m;        // of |depth - seabed depth|, solved landmarks
  double mean_signed_m = 0.0;   // mean of depth - seabed depth
  ErrorStats initial_absolute_m;  // the same for the landmarks' initial values (geo-referenced pixels)
};

LandmarkDepthError MeasureLandmarkDepthError(const std::vector<slam::LandmarkEstimate>& landmarks,
                                             const BathymetryGrid& seabed);

}  // namespace sss::eval
