// sss-slam simulate --preset NAME [--config FILE] [--seed N] --out DIR

#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "commands.h"
#include "progress.h"
#include "sim_config.h"
#include "sss/core/error.h"
#include "sss/geo/local_frame.h"
#include "sss/io/csv.h"
#include "sss/io/fixes_csv.h"
#include "sss/io/survey_io.h"
#include "sss/sim/simulator.h"
#include "sss/viz/preview.h"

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

std::string EncodePng(const cv::Mat& image, const std::string& what) {
  std::vector<uchar> buffer;
  if (!cv::imencode(".png", image, buffer)) throw std::runtime_error("cannot encode " + what);
  return std::string(buffer.begin(), buffer.end());
}

// Correspondence counts per swath pair, "a-b" -> count.
std::map<std::string, int> PairCounts(const Survey& survey) {
  std::map<std::string, int> counts;
  if (!survey.truth) return counts;
  for (const Correspondence& c : survey.truth->correspondences)
    ++counts[fmt::format("{}-{}", c.swath_a, c.swath_b)];
  return counts;
}

// Fix counts by source, and the outliers among them.
struct FixCounts {
  std::map<std::string, int> per_source;
  int outliers = 0;
};

FixCounts CountFixes(const sim::SimulationResult& result) {
  FixCounts counts;
  for (size_t i = 0; i < result.fixes.size(); ++i) {
    ++counts.per_source[result.fixes[i].source];
    counts.outliers += result.fix_truth[i].outlier ? 1 : 0;
  }
  return counts;
}

// truth/fix_errors.csv (docs/formats.md): what each fix of fixes.csv got wrong, row by row.
std::string FixErrorsCsvText(const sim::SimulationResult& result) {
  io::CsvWriter csv({"time", "source", "error_north_m", "error_east_m", "outlier"});
  for (size_t i = 0; i < result.fixes.size(); ++i) {
    const sim::FixTruth& truth = result.fix_truth[i];
    csv.Add(result.fixes[i].time_s).AddText(result.fixes[i].source);
    csv.Add(truth.error_m.x()).Add(truth.error_m.y()).Add(truth.outlier ? 1 : 0).EndRow();
  }
  return csv.text();
}

// What the simulation produced; deterministic (no timings), so identical runs give identical files.
nlohmann::json ReportJson(const sim::SimulationResult& result) {
  const sim::SimulationReport& r = result.report;
  nlohmann::json j;
  j["pings"] = r.pings;
  j["swaths"] = result.survey.swaths.size();
  j["glitch_pings"] = r.glitch_pings;
  j["seabed"] = {{"trawl_marks", r.trawl_marks}, {"boulders", r.boulders}, {"debris", r.debris},
                 {"rows", result.seabed.bathymetry.Rows()}, {"cols", result.seabed.bathymetry.Cols()},
                 {"cell_size_m", result.seabed.bathymetry.cell_size_m}};
  j["dead_reckoning"] = {{"distance_m", r.drift.distance_m},
                         {"final_error_m", r.drift.final_error_m},
                         {"final_error_percent", r.drift.final_error_percent},
                         {"rms_error_m", r.drift.rms_error_m},
                         {"max_error_m", r.drift.max_error_m}};
  j["correspondences_per_pair"] = PairCounts(result.survey);
  if (!result.fixes.empty()) {  // only then, so that surveys without fixes keep their report
    const FixCounts counts = CountFixes(result);
    j["fixes"] = {{"per_source", counts.per_source}, {"outliers", counts.outliers}};
  }
  return j;
}

int RunSimulate(const SimulateArgs& args) {
  sim::SimulatorOptions options = sim::PresetOptions(args.preset);
  if (!args.config.empty()) ApplySimulatorConfig(args.config, options);
  if (args.seed) options.seed = *args.seed;
  if (args.threads) options.threads = *args.threads;
  if (const std::string error = options.Check(); !error.empty())
    throw InputError(args.config, "", error);
  if (args.print_config) {
    std::fputs(SimulatorConfigYaml(options).c_str(), stdout);
    return 0;
  }
  if (args.out.empty()) throw InputError("", "--out", "an output folder is required");

  const auto start = std::chrono::steady_clock::now();
  Progress progress;
  sim::SimulationResult result =
      sim::Simulate(options, [&](const std::string& stage, double f) { progress.Update(stage, f); });

  io::SurveyWriteOptions write;
  write.extra_text_files["simulation.yaml"] = SimulatorConfigYaml(options);
  if (args.previews) {
    progress.Update("previews", 0.95);
    for (const Swath& swath : result.survey.swaths)
      write.extra_text_files["previews/" + swath.name + ".png"] =
          EncodePng(viz::RenderWaterfallPreview(swath.waterfall), swath.name);
    const std::vector<Trajectory> dead_reckoning = LoggedNavigation(result.survey);
    viz::SeabedMapOptions map_options;
    map_options.max_size_px = args.map_size_px;
    const cv::Mat map = viz::RenderSeabedMap(
        result.seabed.bathymetry, result.seabed.reflectivity,
        {{"truth", cv::Scalar(60, 200, 60), result.survey.truth->trajectory},
         {"dead reckoning", cv::Scalar(40, 40, 230), dead_reckoning}},
        map_options);
    write.extra_text_files["previews/seabed_map.png"] = EncodePng(map, "seabed map");
  }
  progress.Update("writing", 0.97);
  write.extra_text_files["truth/simulation_report.json"] = ReportJson(result).dump(2) + "\n";
  if (!result.fixes.empty()) {
    const geo::LocalFrame frame(*result.survey.origin);
    write.extra_text_files["fixes.csv"] = io::FixesCsvText(result.fixes, frame);
    write.extra_text_files["truth/fix_errors.csv"] = FixErrorsCsvText(result);
  }
  io::WriteSurvey(result.survey, args.out, write);
  progress.Done();

  const sim::DriftStatistics& drift = result.report.drift;
  const size_t correspondences = result.survey.truth->correspondences.size();
  std::printf("simulate: wrote survey '%s' (seed %llu) to %s\n", options.name.c_str(),
              static_cast<unsigned long long>(options.seed), args.out.c_str());
  std::printf("  %zu swaths, %d pings, %d bins per side, %zu oracle correspondences over %zu swath pairs\n",
              result.survey.swaths.size(), result.report.pings, options.sonar.bins_per_side,
              correspondences, PairCounts(result.survey).size());
  std::printf("  dead reckoning: %.2f m error at the end of %.0f m (%.3f %%), RMS %.2f m, max %.2f m\n",
              drift.final_error_m, drift.distance_m, drift.final_error_percent, drift.rms_error_m,
              drift.max_error_m);
  if (!result.fixes.empty()) {
    const FixCounts counts = CountFixes(result);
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
  return [args] { return RunSimulate(*args); };
}

}  // namespace sss::app
