// Google Benchmark: image formation of one ping side, and seabed generation per hectare.
#include <benchmark/benchmark.h>

#include "sss/sim/imaging.h"
#include "sss/sim/seabed.h"
#include "sss/sim/simulator.h"

namespace {

using sss::sim::PresetOptions;

void BM_RenderPingSidePaper(benchmark::State& state) {
  const sss::sim::SimulatorOptions o = PresetOptions("paper");
  const sss::sim::Seabed seabed =
      sss::sim::GenerateSeabed(o.seabed, {-200, 200, -200, 200}, 1, 1);
  Eigen::Isometry3d sensor = Eigen::Isometry3d::Identity();
  sensor.translation() = Eigen::Vector3d(0.0, 0.0, o.seabed.base_depth_m - o.vehicle.altitude_m);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        sss::sim::RenderPingSide(seabed, sensor, sss::Side::kStarboard, o.sonar, o.imaging));
  }
  state.SetLabel("paper geometry: 1301 bins, 160 m, 3 along-track rays");
}
BENCHMARK(BM_RenderPingSidePaper)->Unit(benchmark::kMicrosecond);

void BM_GenerateSeabedHectare(benchmark::State& state) {
  const sss::sim::SimulatorOptions o = PresetOptions("paper");
  for (auto _ : state) {
    benchmark::DoNotOptimize(sss::sim::GenerateSeabed(o.seabed, {0, 100, 0, 100}, 1, 1));
  }
  state.SetLabel("1 ha at 0.25 m cells, one thread");
}
BENCHMARK(BM_GenerateSeabedHectare)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
