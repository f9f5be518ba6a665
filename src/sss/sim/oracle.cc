#include "sss/sim/oracle.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "sss/core/parallel.h"
#include "sss/core/sonar_geometry.h"
#include "sss/sim/random.h"

namespace sss::sim {
namespace {

constexpr int64_t kOracleStream = 201;
constexpr double kLayoverToleranceM = 0.05;

struct Sighting {
  int swath;
  PixelObservation pixel;
};

}  // namespace

std::vector<Correspondence> GenerateOracleCorrespondences(const Seabed& seabed,
                                                          const std::vector<Trajectory>& truth,
                                                          const SonarDescription& sonar,
                                                          const OracleOptions& options,
                                                          uint64_t seed, int threads) {
  const BathymetryGrid& grid = seabed.bathymetry;
  const double north_span = (grid.Rows() - 1) * grid.cell_size_m;
  const double east_span = (grid.Cols() - 1) * grid.cell_size_m;
  const int candidates =
      static_cast<int>(std::lround(options.points_per_hectare * north_span * east_span / 1e4));
  std::vector<std::vector<Eigen::Isometry3d>> poses;
  for (const Trajectory& swath : truth) poses.push_back(BodyPoses(swath));

  std::vector<std::vector<Correspondence>> per_candidate(candidates);
  ParallelFor(0, candidates, [&](int i) {
    Rng rng(HashSeed(seed, {kOracleStream, i}));
    const double north = grid.origin_north_m + rng.Uniform() * north_span;
    const double east = grid.origin_east_m + rng.Uniform() * east_span;
    const Eigen::Vector3d point(north, east, grid.DepthAt(north, east));
    std::vector<Sighting> sightings;
    for (int w = 0; w < static_cast<int>(truth.size()); ++w) {
      const std::vector<PixelObservation> seen = ObservePoint(poses[w], sonar, point);
      if (seen.size() != 1) continue;  // not seen, or seen twice (in a turn): ambiguous
      const PixelObservation& pixel = seen.front();
      const Eigen::Isometry3d sensor = WorldFromSensorAtPing(truth[w], pixel.ping, sonar, pixel.side);
      const double ground_range = (point - sensor.translation()).head<2>().norm();
      if (ground_range < options.min_ground_range_m) continue;
      if (!IsVisibleFrom(sensor.translation(), point, grid)) continue;
      const std::optional<Eigen::Vector3d> back =
          CastSlantRangeOntoSeabed(sensor, pixel.side, pixel.slant_range_m, grid);
      if (!back || (*back - point).norm() > kLayoverToleranceM) continue;
      sightings.push_back({w, pixel});
    }
    for (size_t a = 0; a < sightings.size(); ++a)
      for (size_t b = a + 1; b < sightings.size(); ++b)
        per_candidate[i].push_back({sightings[a].swath, sightings[a].pixel.ping,
                                    sightings[a].pixel.column, sightings[b].swath,
                                    sightings[b].pixel.ping, sightings[b].pixel.column, point});
  }, threads, 16);

  std::vector<Correspondence> all;
  for (const auto& list : per_candidate) all.insert(all.end(), list.begin(), list.end());
  std::stable_sort(all.begin(), all.end(), [](const Correspondence& x, const Correspondence& y) {
    return std::tie(x.swath_a, x.swath_b) < std::tie(y.swath_a, y.swath_b);
  });
  return all;
}

}  // namespace sss::sim
