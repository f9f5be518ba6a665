// sss-slam simulate --preset NAME [--config FILE] [--seed N] --out DIR

#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include <fmt/format.h>

#include "commands.h"
#include "progress.h"
#include "sss/sim/sim_config.h"
#include "sss/core/error.h"
#include "sss/pipeline/simulation_folder.h"
#include "sss/sim/simulator.h"

namespace sss::app {
namespace {

struct SimulateArgs {
  std::string preset = "paper";
  std::string config;
  std::optional<uint64_t> seed;
  std::optional<int> threads;
  std::string out;
  bool print_config = false;
  bool previews = true;
  int map_size_px = 1600;
};

int RunSimulate(const SimulateArgs& args) {
  sim::SimulatorOptions options = sim::PresetOptions(args.preset);
  if (!args.config.empty()) sim::ApplySimulatorConfig(args.config, options);
  if (args.seed) options.seed = *args.seed;
  if (args.threads) options.threads = *args.threads;
  if (const std::string error = options.Check(); !error.empty())
    throw InputError(args.config, "", error);
  if (args.print_config) {
    std::fputs(sim::SimulatorConfigYaml(options).c_str(), stdout);
    return 0;
  }
  if (args.out.empty()) throw InputError("", "--out", "an output folder is required");

  const auto start = std::chrono::steady_clock::now();
  Progress progress;
  sim::SimulationResult result =
      sim::Simulate(options, [&](const std::string& stage, double f) { progress.Update(stage, f); });

  pipeline::WriteSimulationFolder(result, options, args.out, {args.previews, args.map_size_px},
                                  [&](const std::string& stage, double f) { progress.Update(stage, f); });
  progress.Done();

  const sim::DriftStatistics& drift = result.report.drift;
  const size_t correspondences = result.survey.truth->correspondences.size();
  std::printf("simulate: wrote survey '%s' (seed %llu) to %s\n", options.name.c_str(),
              static_cast<unsigned long long>(options.seed), args.out.c_str());
  std::printf("  %zu swaths, %d pings, %d bins per side, %zu oracle correspondences over %zu swath pairs\n",
              result.survey.swaths.size(), result.report.pings, options.sonar.bins_per_side,
              correspondences, pipeline::CorrespondencesPerPair(result.survey).size());
  std::printf("  dead reckoning: %.2f m error at the end of %.0f m (%.3f %%), RMS %.2f m, max %.2f m\n",
              drift.final_error_m, drift.distance_m, drift.final_error_percent, drift.rms_error_m,
              drift.max_error_m);
  if (!result.fixes.empty()) {
    const pipeline::FixCounts counts = pipeline::CountFixes(result);
    std::string sources;
    for (const auto& [source, count] : counts.per_source)
      sources += fmt::format("{}{} {}", sources.empty() ? "" : ", ", count, source);
    std::printf("  position fixes: %s (%d outliers) in %s/fixes.csv\n", sources.c_str(),
                counts.outliers, args.out.c_str());
  }
  if (args.previews) std::printf("  previews: %s/previews/*.png\n", args.out.c_str());
  std::string stages;
  for (const sim::StageTime& t : result.report.timings) stages += fmt::format(", {} {:.1f} s", t.stage, t.seconds);
  std::printf("  time: %.1f s (%s)\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              stages.substr(2).c_str());
  return 0;
}

}  // namespace

CommandRunner RegisterSimulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  std::string presets;
  for (const std::string& name : sim::PresetNames()) presets += (presets.empty() ? "" : ", ") + name;
  app.add_option("--preset", args->preset, "built-in survey: " + presets)
      ->check(CLI::IsMember(sim::PresetNames()))
      ->capture_default_str();
  app.add_option("--config", args->config,
                 "YAML file overriding preset keys (see --print-config for every key)")
      ->check(CLI::ExistingFile);
  app.add_option("--seed", args->seed, "random seed (overrides the config); default 1");
  app.add_option("--threads", args->threads, "worker threads, 0 = all cores; default 0")
      ->check(NonNegativeNumber());
  app.add_option("--out", args->out, "output survey folder (replaced if it holds a survey)");
  app.add_flag("--print-config", args->print_config,
               "print the effective config (every key, unit and meaning) and exit");
  app.add_flag("!--no-previews", args->previews, "do not write previews/*.png");
  app.add_option("--map-size", args->map_size_px,
                 "longest side of previews/seabed_map.png, px; default 1600")
      ->check(CLI::Range(64, 20000));
  return [args] {
    BoundLibraryThreads(args->threads.value_or(0));
    return RunSimulate(*args);
  };
}

}  // namespace sss::app
