// Measures `sss-slam simulate` end to end (simulation, previews, writing the survey folder):
// wall time and peak resident memory of the child process, per preset and seed.
//
// Usage: bench_simulate SSS_SLAM_BINARY [PRESET[:SEEDS] ...]   e.g. paper:1,2,3 small:1
// Default: small:1,2,3 paper:1,2 micro-auv:1

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.h"


int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SSS_SLAM_BINARY [PRESET[:SEED,SEED...] ...]\n", argv[0]);
    return 2;
  }
  const std::string binary = argv[1];
  std::vector<std::string> specs(argv + 2, argv + argc);
  if (specs.empty()) specs = {"small:1,2,3", "paper:1,2", "micro-auv:1"};
  const std::filesystem::path out = std::filesystem::temp_directory_path() /
                                    ("sss-bench-simulate-" + std::to_string(getpid()));
  std::printf("sss-slam simulate, end to end (simulation + previews + survey folder), %u cores\n",
              std::max(1u, static_cast<unsigned>(sysconf(_SC_NPROCESSORS_ONLN))));
  std::printf("%-10s %5s %10s %15s\n", "preset", "seed", "wall [s]", "peak RSS [MiB]");
  int failures = 0;
  for (const std::string& spec : specs) {
    const size_t colon = spec.find(':');
    const std::string preset = spec.substr(0, colon);
    std::string seeds = colon == std::string::npos ? "1" : spec.substr(colon + 1);
    std::stringstream list(seeds);
    for (std::string seed; std::getline(list, seed, ',');) {
      const sss::bench::ChildMeasurement m = sss::bench::RunChild({binary, "simulate", "--preset", preset, "--seed", seed,
                                      "--out", out.string()});
      if (m.exit_code != 0) {
        std::printf("%-10s %5s   failed (exit code %d)\n", preset.c_str(), seed.c_str(), m.exit_code);
        ++failures;
        continue;
      }
      std::printf("%-10s %5s %10.2f %15.1f\n", preset.c_str(), seed.c_str(), m.wall_s, m.peak_rss_mib);
      std::fflush(stdout);
    }
  }
  std::filesystem::remove_all(out);
  return failures == 0 ? 0 : 1;
}
