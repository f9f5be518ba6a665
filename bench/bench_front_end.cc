// Front-end benchmark on the `paper` preset: canonical transform + geo-referencing of all swaths,
// a 0.25 m mosaic, the consistency score (in-process, timed per stage), and the whole
// `sss-slam mosaic` job along DR and truth (child process: wall time, peak memory, consistency).
//
// Usage: bench_front_end SSS_SLAM_BINARY [PRESET] [SEED]

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "child_process.h"
#include "sss/image/canonical.h"
#include "sss/io/survey_io.h"
#include "sss/mosaic/mosaic.h"
#include "sss/mosaic/mosaic_files.h"

namespace {

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SSS_SLAM_BINARY [PRESET] [SEED]\n", argv[0]);
    return 2;
  }
  const std::string binary = argv[1];
  const std::string preset = argc > 2 ? argv[2] : "paper";
  const std::string seed = argc > 3 ? argv[3] : "1";
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("sss-bench-front-end-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const std::string survey_dir = (dir / "survey").string();
  if (sss::bench::RunChild({binary, "simulate", "--preset", preset, "--seed", seed, "--no-previews",
                            "--out", survey_dir}).exit_code != 0) {
    std::fprintf(stderr, "simulate failed\n");
    return 1;
  }
  const sss::Survey survey = sss::io::ReadSurvey(survey_dir);
  std::printf("front end on '%s' (seed %s): %zu swaths, %d pings, %d bins per side, 2 cores\n",
              preset.c_str(), seed.c_str(), survey.swaths.size(), survey.NumPings(), survey.sonar.bins_per_side);

  auto start = std::chrono::steady_clock::now();
  const sss::image::CanonicalOptions options;
  std::vector<sss::image::SwathGeoreference> geos;
  std::vector<sss::image::CanonicalSwath> canonical;
  for (const sss::Swath& swath : survey.swaths) {
    geos.push_back(sss::image::MakeCanonicalGeoreference(swath.nav, survey.sonar, options));
    canonical.push_back(sss::image::MakeCanonical(swath, survey.sonar, geos.back(), options));
  }
  std::printf("  canonical transform + geo-referencing, all swaths: %6.2f s\n", Seconds(start));
  start = std::chrono::steady_clock::now();
  const sss::mosaic::Mosaic m = sss::mosaic::BuildMosaic(canonical, geos, {});
  std::printf("  mosaic at %.2f m (%d x %d cells):          %6.2f s\n", m.grid.resolution_m, m.grid.cols,
              m.grid.rows, Seconds(start));
  start = std::chrono::steady_clock::now();
  const sss::mosaic::ConsistencyReport report = sss::mosaic::MeasureConsistency(m, {});
  std::printf("  consistency score (%d pairs):                %6.2f s\n", report.scored_pairs, Seconds(start));
  {  // As `run` makes them: DR and a second trajectory (the truth here) in one pass, and the files.
    std::vector<sss::image::SwathGeoreference> truth_geos;
    for (size_t s = 0; s < survey.swaths.size(); ++s)
      truth_geos.push_back(sss::image::MakeCanonicalGeoreference(survey.truth->trajectory[s], survey.sonar, options));
    start = std::chrono::steady_clock::now();
    const std::vector<sss::mosaic::Mosaic> both = sss::mosaic::BuildMosaics(canonical, {geos, truth_geos}, {});
    std::printf("  both mosaics (DR, truth) in one pass:         %6.2f s\n", Seconds(start));
    start = std::chrono::steady_clock::now();
    sss::mosaic::WriteMosaicFiles((dir / "written").string(), both[0], survey);
    std::printf("  one mosaic's files (2 GeoTIFF, 2 PNG):        %6.2f s\n", Seconds(start));
  }

  std::printf("  whole 'sss-slam mosaic' job (read survey, canonical, mosaic, GeoTIFF + PNG):\n");
  std::printf("    %-8s %10s %15s %16s\n", "along", "wall [s]", "peak RSS [MiB]", "consistency NCC");
  int failures = 0;
  for (const std::string trajectory : {"dr", "truth"}) {
    std::vector<std::string> args = {binary, "mosaic", survey_dir, "--out", (dir / trajectory).string()};
    if (trajectory == "truth") args.push_back("--truth");
    const sss::bench::ChildMeasurement run = sss::bench::RunChild(args);
    if (run.exit_code != 0) {
      std::printf("    %-8s failed (exit code %d)\n", trajectory.c_str(), run.exit_code);
      ++failures;
      continue;
    }
    std::ifstream in(dir / (trajectory + ".json"));
    const nlohmann::json j = nlohmann::json::parse(in);
    std::printf("    %-8s %10.2f %15.1f %16.3f\n", trajectory.c_str(), run.wall_s, run.peak_rss_mib,
                j["consistency"]["mean_ncc"].get<double>());
  }
  fs::remove_all(dir);
  return failures == 0 ? 0 : 1;
}
