// XTF read speed: writes a large recording itself (a survey of 5 lines x 800 pings with 20000
// IEEE-float samples per channel, as the paper's EdgeTech 2205 records ~40k samples per ping),
// then times sss::xtf::ReadXtf on it, best of 3, from the page cache (the file was just written),
// so the number is the reader's own speed, an upper bound of what a disk would allow.
//
// Usage: bench_xtf_read [SAMPLES_PER_CHANNEL] [PINGS_PER_LINE]

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "sss/sim/random.h"
#include "sss/xtf/xtf_reader.h"
#include "sss/xtf/xtf_writer.h"

int main(int argc, char** argv) {
  const int samples = argc > 1 ? std::atoi(argv[1]) : 20000;
  const int pings = argc > 2 ? std::atoi(argv[2]) : 800;
  if (samples < 1 || pings < 2) {
    std::fprintf(stderr, "usage: %s [SAMPLES_PER_CHANNEL >= 1] [PINGS_PER_LINE >= 2]\n", argv[0]);
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path path = fs::temp_directory_path() / ("sss-bench-xtf-" + std::to_string(getpid()) + ".xtf");

  sss::Survey survey;
  survey.name = "bench";
  survey.origin = sss::GeodeticOrigin{58.25, 11.45, 0.0};
  survey.sonar.bins_per_side = samples;
  survey.sonar.max_range_m = 160.0;
  sss::sim::Rng rng(1);
  for (int line = 0; line < 5; ++line) {
    sss::Swath swath;
    swath.name = "line_" + std::to_string(line);
    swath.waterfall.create(pings, 2 * samples);
    for (int r = 0; r < pings; ++r) {
      float* row = swath.waterfall[r];
      for (int c = 0; c < 2 * samples; ++c) row[c] = static_cast<float>(rng.Uniform());
      sss::PingNav n;
      n.time_s = line * 1000.0 + r * 0.25;
      n.position_m = {line % 2 ? 800.0 - 0.5 * r : 0.5 * r, 50.0 * line, 60.0};
      n.rpy_rad = {0.0, 0.0, line % 2 ? 3.14159 : 0.0};
      n.altitude_m = 18.0;
      n.speed_mps = 2.0;
      swath.nav.push_back(n);
    }
    survey.swaths.push_back(std::move(swath));
  }
  sss::xtf::WriteXtf(survey, path);
  survey.swaths.clear();
  const double mb = static_cast<double>(fs::file_size(path)) / 1e6;

  double best_s = 1e30;
  int read_pings = 0;
  for (int run = 0; run < 3; ++run) {
    const auto start = std::chrono::steady_clock::now();
    const sss::xtf::XtfFile file = sss::xtf::ReadXtf(path);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    read_pings = static_cast<int>(file.pings.size());
    best_s = std::min(best_s, s);
  }
  fs::remove(path);
  std::printf("XTF read: %.0f MB, %d pings of 2 x %d float samples, best of 3: %.2f s = %.0f MB/s (target >= 300 MB/s)\n",
              mb, read_pings, samples, best_s, mb / best_s);
  return 0;
}
