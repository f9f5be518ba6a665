#include "sss/eval/landmark_consistency.h"

#include <map>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "sss/image/georeference.h"

namespace sss::eval {

LandmarkConsistency MeasureLandmarkConsistency(const std::vector<PixelMatch>& correspondences,
                                               const std::vector<Trajectory>& trajectories,
                                               const SonarDescription& sonar, const BathymetryGrid* bathymetry,
                                               const LandmarkConsistencyOptions& options) {
  if (options.seabed == image::SeabedModel::kBathymetry && (!bathymetry || bathymetry->Empty()))
    throw std::invalid_argument("landmark consistency on the bathymetry needs a bathymetry grid");
  const int swaths = static_cast<int>(trajectories.size());
  std::vector<image::SwathGeoreference> geos;
  for (const Trajectory& t : trajectories) geos.emplace_back(t, sonar, sonar.SlantAxis(), options.seabed, bathymetry);

  LandmarkConsistency out;
  std::map<std::pair<int, int>, std::pair<int, std::vector<double>>> per_pair;  // given, distances
  std::vector<double> all;
  for (size_t k = 0; k < correspondences.size(); ++k) {
    const PixelMatch& c = correspondences[k];
    if (c.swath_a < 0 || c.swath_a >= swaths || c.swath_b < 0 || c.swath_b >= swaths)
      throw std::invalid_argument(
          fmt::format("correspondence {}: swaths {} and {}, expected 0..{}", k, c.swath_a, c.swath_b, swaths - 1));
    auto& [given, distances] = per_pair[{c.swath_a, c.swath_b}];
    ++given;
    const std::optional<Eigen::Vector3d> a = geos[c.swath_a].WorldOfRawPixel(c.ping_a, c.bin_a);
    const std::optional<Eigen::Vector3d> b = geos[c.swath_b].WorldOfRawPixel(c.ping_b, c.bin_b);
    const double d = a && b ? (*a - *b).norm() : -1.0;
    out.distance_m.push_back(d);
    if (d < 0.0) continue;
    distances.push_back(d);
    all.push_back(d);
  }
  for (const auto& [pair, value] : per_pair)
    out.pairs.push_back({pair.first, pair.second, value.first, SummarizeErrors(value.second)});
  out.overall.correspondences = static_cast<int>(correspondences.size());
  out.overall.distance_m = SummarizeErrors(all);
  return out;
}

std::vector<PixelMatch> PixelPairsOf(const std::vector<Correspondence>& correspondences) {
  std::vector<PixelMatch> out;
  out.reserve(correspondences.size());
  for (const Correspondence& c : correspondences)
    out.push_back({c.swath_a, c.ping_a, c.bin_a, c.swath_b, c.ping_b, c.bin_b, 0.0});
  return out;
}

}  // namespace sss::eval
