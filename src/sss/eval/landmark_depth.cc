#include "sss/eval/landmark_depth.h"

#include <cmath>

namespace sss::eval {

LandmarkDepthError MeasureLandmarkDepthError(const std::vector<slam::LandmarkEstimate>& landmarks,
                                             const BathymetryGrid& seabed) {
  std::vector<double> solved, initial;
  double signed_sum = 0.0;
  for (const slam::LandmarkEstimate& l : landmarks) {
    const double error = l.position_m.z() - seabed.DepthAt(l.position_m.x(), l.position_m.y());
    signed_sum += error;
    solved.push_back(std::abs(error));
    initial.push_back(std::abs(l.initial_m.z() - seabed.DepthAt(l.initial_m.x(), l.initial_m.y())));
  }
  LandmarkDepthError out;
  out.absolute_m = SummarizeErrors(solved);
  out.initial_absolute_m = SummarizeErrors(initial);
  if (!landmarks.empty()) out.mean_signed_m = signed_sum / static_cast<double>(landmarks.size());
  return out;
}

}  // namespace sss::eval
