// SLAM benchmark: for each seed, simulate the preset, run `sss-slam run` with detected matches
// (whole job with mosaics: wall time and peak memory from wait4) and with the oracle
// correspondences (the paper's "annotated" upper bound), and print ATE(DR), ATE(SLAM, detected),
// ATE(SLAM, oracle) and the stage timings from run.json (paper Table 3).
//
// Usage: bench_slam SSS_SLAM_BINARY PRESET SEED [SEED...]

#include <stdlib.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "child_process.h"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s SSS_SLAM_BINARY PRESET SEED [SEED...]\n", argv[0]);
    return 2;
  }
  const std::string binary = argv[1], preset = argv[2];
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("sss-bench-slam-" + std::to_string(getpid()));
  setenv("SPDLOG_LEVEL", "warn", 1);  // the children's per-stage log lines are in their run.json
  int failures = 0;
  std::printf("SLAM on '%s' (2 cores): ATE = RMSE of the 3-D position error over all pings against the truth,\n"
              "no alignment. The paper (real data): DR 3.27 m -> SLAM 2.44 m (-25 %%).\n",
              preset.c_str());
  std::printf("  %-5s %9s %14s %8s %14s %8s %9s %10s %8s %8s %9s\n", "seed", "ATE DR", "SLAM detected", "ratio",
              "SLAM oracle", "ratio", "closures", "run [s]", "RSS MiB", "NCC DR", "NCC SLAM");
  nlohmann::json stages_of_first;
  for (int k = 3; k < argc; ++k) {
    const std::string seed = argv[k];
    const std::string survey = (dir / ("survey-" + seed)).string();
    if (sss::bench::RunChild({binary, "simulate", "--preset", preset, "--seed", seed, "--no-previews", "--out", survey})
            .exit_code != 0) {
      std::printf("  %-5s simulate failed\n", seed.c_str());
      ++failures;
      continue;
    }
    const std::string detected = (dir / ("run-" + seed)).string(), oracle = (dir / ("oracle-" + seed)).string();
    const sss::bench::ChildMeasurement run = sss::bench::RunChild({binary, "run", survey, "--out", detected});
    const sss::bench::ChildMeasurement run_oracle =
        sss::bench::RunChild({binary, "run", survey, "--oracle", "--no-mosaics", "--out", oracle});
    if (run.exit_code != 0 || run_oracle.exit_code != 0) {
      std::printf("  %-5s run failed (exit codes %d, %d)\n", seed.c_str(), run.exit_code, run_oracle.exit_code);
      ++failures;
      continue;
    }
    std::ifstream a(fs::path(detected) / "run.json"), b(fs::path(oracle) / "run.json");
    const nlohmann::json jd = nlohmann::json::parse(a), jo = nlohmann::json::parse(b);
    const double dr = jd["ate_m"]["dr"], slam = jd["ate_m"]["slam"], slam_oracle = jo["ate_m"]["slam"];
    std::printf("  %-5s %7.2f m %12.2f m %8.2f %12.2f m %8.2f %9d %10.1f %8.0f %8.3f %9.3f\n", seed.c_str(), dr, slam,
                slam / dr, slam_oracle, slam_oracle / dr, jd["counts"]["loop_closures"].get<int>(), run.wall_s,
                run.peak_rss_mib, jd["mosaic_consistency"]["dr"].get<double>(),
                jd["mosaic_consistency"]["slam"].get<double>());
    if (stages_of_first.is_null()) stages_of_first = jd["stages"];
  }
  if (!stages_of_first.is_null()) {
    std::printf("  stages of the first run (detected):");
    for (const auto& s : stages_of_first)
      std::printf(" %s %.1f s;", s["stage"].get<std::string>().c_str(), s["seconds"].get<double>());
    std::printf("\n");
  }
  std::printf("  (ratio = ATE(SLAM) / ATE(DR); run = the whole 'sss-slam run' job with mosaics; NCC = mosaic "
              "consistency)\n\n");
  fs::remove_all(dir);
  return failures == 0 ? 0 : 1;
}
