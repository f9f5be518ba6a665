#include "sss/sim/simulator.h"

#include <chrono>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "sss/sim/imaging.h"
#include "sss/sim/oracle.h"
#include "sss/sim/random.h"

namespace sss::sim {
namespace {

enum Stream : int64_t { kSeabedStream = 301, kVehicleStream, kImageStream, kOracle, kFixesStream };

class StageClock {
 public:
  explicit StageClock(SimulationReport& report) : report_(report) {}
  void Finish(const std::string& stage) {
    const auto now = std::chrono::steady_clock::now();
    report_.timings.push_back({stage, std::chrono::duration<double>(now - last_).count()});
    spdlog::debug("simulate: {} took {:.2f} s", stage, report_.timings.back().seconds);
    last_ = now;
  }

 private:
  SimulationReport& report_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

Extent SeabedExtent(const SurveyPath& path, const SimulatorOptions& o) {
  Extent e = path.Bounds();
  const double pad = o.sonar.max_range_m + o.seabed.margin_m + 4.0 * o.vehicle.cross_track_error_m;
  return {e.north_min_m - pad, e.north_max_m + pad, e.east_min_m - pad, e.east_max_m + pad};
}

}  // namespace

SimulationResult Simulate(const SimulatorOptions& o, const ProgressCallback& progress) {
  auto report_progress = [&](const std::string& stage, double fraction) {
    if (progress) progress(stage, fraction);
  };
  SimulationResult result;
  StageClock clock(result.report);

  report_progress("seabed", 0.0);
  const SurveyPath path(o.plan);
  result.report.seabed_extent = SeabedExtent(path, o);
  result.seabed = GenerateSeabed(o.seabed, result.report.seabed_extent,
                                 HashSeed(o.seed, {kSeabedStream}), o.threads);
  result.report.boulders = result.seabed.boulders;
  result.report.debris = result.seabed.debris;
  result.report.trawl_marks = result.seabed.trawl_marks;
  clock.Finish("seabed");

  report_progress("vehicle", 0.15);
  VehicleTracks tracks = SimulateVehicle(path, o.vehicle, o.dead_reckoning, o.sonar.ping_rate_hz,
                                         result.seabed.bathymetry, HashSeed(o.seed, {kVehicleStream}));
  SimulatedFixes fixes = SimulateFixes(tracks.truth, o.fixes, HashSeed(o.seed, {kFixesStream}));
  if (o.fixes.surface_gnss && o.fixes.ins_initialised_from_gnss && !fixes.truth.empty())
    ShiftHorizontally(tracks.dead_reckoning, fixes.truth.front().error_m);
  result.fixes = std::move(fixes.fixes);
  result.fix_truth = std::move(fixes.truth);
  result.report.drift = MeasureDrift(tracks.truth, tracks.dead_reckoning);
  clock.Finish("vehicle");

  Survey& survey = result.survey;
  survey.name = o.name;
  survey.sonar = o.sonar;
  survey.origin = GeodeticOrigin{o.origin_latitude_deg, o.origin_longitude_deg, 0.0};
  int total_pings = 0;
  for (const Trajectory& swath : tracks.truth) total_pings += static_cast<int>(swath.size());
  int done_pings = 0;
  for (size_t w = 0; w < tracks.truth.size(); ++w) {
    report_progress("waterfalls", 0.2 + 0.7 * done_pings / std::max(total_pings, 1));
    Swath swath;
    swath.name = fmt::format("line_{:02d}", w);
    int glitches = 0;
    swath.waterfall = RenderWaterfall(result.seabed, tracks.truth[w], o.sonar, o.imaging,
                                      HashSeed(o.seed, {kImageStream}), static_cast<int>(w),
                                      o.threads, &glitches);
    swath.nav = tracks.dead_reckoning[w];
    result.report.glitch_pings += glitches;
    done_pings += swath.NumPings();
    survey.swaths.push_back(std::move(swath));
  }
  result.report.pings = total_pings;
  clock.Finish("waterfalls");

  report_progress("correspondences", 0.9);
  GroundTruth truth;
  truth.correspondences = GenerateOracleCorrespondences(
      result.seabed, tracks.truth, o.sonar, o.oracle, HashSeed(o.seed, {kOracle}), o.threads);
  truth.trajectory = std::move(tracks.truth);
  survey.truth = std::move(truth);
  survey.bathymetry = result.seabed.bathymetry;
  clock.Finish("correspondences");
  report_progress("done", 1.0);
  return result;
}

}  // namespace sss::sim
