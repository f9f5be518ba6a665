// XTF read speed: writes a large recording itself (a survey of 5 lines x 800 pings with 20000
// IEEE-float samples per channel, as the paper's EdgeTech 2205 records ~40k samples per ping),
// then times sss::xtf::ReadXtf on it, best of 3, from the page cache (the file was just written),
// so the number is the reader's own speed, an upper bound of what a disk would allow.
//
// Then the read stage of `sss-slam run` (sss::input::LoadSurvey: decode, resample to 1301 bins
// per side, split into lines) on an 8000-ping recording of 2 x 2200 samples (5 lines of 1600
// pings), as the independent test surveys of issue 13 have; best of 3, from the page cache.
//
// Usage: bench_xtf_read [SAMPLES_PER_CHANNEL] [PINGS_PER_LINE]

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "sss/input/survey_source.h"
#include "sss/sim/random.h"
#include "sss/xtf/xtf_reader.h"
#include "sss/xtf/xtf_writer.h"

namespace {

// 5 lines of `pings` pings, 2 x `samples` uniform random float samples per ping, written as XTF.
std::filesystem::path WriteRecording(int samples, int pings, const std::string& tag) {
  namespace fs = std::filesystem;
  const fs::path path = fs::temp_directory_path() / ("sss-bench-xtf-" + std::to_string(getpid()) + tag + ".xtf");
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
  return path;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int samples = argc > 1 ? std::atoi(argv[1]) : 20000;
  const int pings = argc > 2 ? std::atoi(argv[2]) : 800;
  if (samples < 1 || pings < 2) {
    std::fprintf(stderr, "usage: %s [SAMPLES_PER_CHANNEL >= 1] [PINGS_PER_LINE >= 2]\n", argv[0]);
    return 2;
  }
  namespace fs = std::filesystem;
  {
    const fs::path path = WriteRecording(samples, pings, "a");
    const double mb = static_cast<double>(fs::file_size(path)) / 1e6;
    double best_s = 1e30;
    int read_pings = 0;
    for (int run = 0; run < 3; ++run) {
      const auto start = std::chrono::steady_clock::now();
      const sss::xtf::XtfFile file = sss::xtf::ReadXtf(path);
      read_pings = static_cast<int>(file.pings.size());
      best_s = std::min(best_s, Seconds(start));
    }
    fs::remove(path);
    std::printf("XTF read: %.0f MB, %d pings of 2 x %d float samples, best of 3: %.2f s = %.0f MB/s (target >= 300 MB/s)\n",
                mb, read_pings, samples, best_s, mb / best_s);
  }
  {
    const fs::path path = WriteRecording(2200, 1600, "b");
    const double mb = static_cast<double>(fs::file_size(path)) / 1e6;
    double best_s = 1e30;
    sss::Survey survey;
    for (int run = 0; run < 3; ++run) {
      sss::input::SurveySource source;
      source.input = path.string();
      std::vector<std::string> notes;
      const auto start = std::chrono::steady_clock::now();
      survey = sss::input::LoadSurvey(source, &notes);
      best_s = std::min(best_s, Seconds(start));
    }
    fs::remove(path);
    std::printf("run's read stage (LoadSurvey): %.0f MB, %d pings of 2 x 2200 float samples -> %zu swaths x %d bins per "
                "side, best of 3: %.2f s (target <= 1 s)\n",
                mb, survey.NumPings(), survey.swaths.size(), survey.sonar.bins_per_side, best_s);
  }
  return 0;
}
