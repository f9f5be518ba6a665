// export-xtf through the turns: the largest step between consecutive pings of a corrected XTF
// copy, with the turn pings kept as recorded (before) and corrected as their neighbours
// (sss::slam::CorrectedNavigationForEveryPing, after), against the recorded file's.
//
// A simulated survey (preset, with its turns) is written as one continuous XTF recording and
// read back as import does (lines; turns cut out). The "corrected" trajectory of the lines is
// the simulator's truth at their pings, i.e. what a perfect SLAM run would write to
// trajectory_slam.csv. Also prints the horizontal error of the turn pings against the truth.
//
// Usage: bench_export_steps [PRESET] [SEED]     (default: paper 1)

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "sss/geo/local_frame.h"
#include "sss/sim/simulator.h"
#include "sss/slam/correction_through_gaps.h"
#include "sss/xtf/xtf_reader.h"
#include "sss/xtf/xtf_survey.h"
#include "sss/xtf/xtf_writer.h"

namespace {

namespace fs = std::filesystem;

struct Steps {
  double max_m = 0.0;
  std::size_t at = 0;  // the step from ping at - 1 to ping at
};

// Largest horizontal step between consecutive sonar pings of `path` (positions as written).
Steps MaxStep(const fs::path& path, const sss::geo::LocalFrame& frame,
              std::vector<Eigen::Vector2d>* positions) {
  positions->clear();
  for (const sss::xtf::XtfSonarPing& ping : sss::xtf::ReadXtf(path).pings) {
    positions->push_back(frame.ToWorld(ping.sensor_y, ping.sensor_x, 0.0).head<2>());
  }
  Steps steps;
  for (std::size_t i = 1; i < positions->size(); ++i) {
    const double d = ((*positions)[i] - (*positions)[i - 1]).norm();
    if (d > steps.max_m) steps = {d, i};
  }
  return steps;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string preset = argc > 1 ? argv[1] : "paper";
  sss::sim::SimulatorOptions options = sss::sim::PresetOptions(preset);
  options.seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const auto start = std::chrono::steady_clock::now();
  const sss::sim::SimulationResult simulated = sss::sim::Simulate(options);
  const sss::Survey& survey = simulated.survey;
  const fs::path dir = fs::temp_directory_path() / ("sss-bench-steps-" + std::to_string(getpid()));
  fs::create_directories(dir);
  const fs::path source = dir / "recorded.xtf";
  sss::xtf::WriteXtf(survey, source);

  // Read as import does, in the simulator's world frame (export-xtf --survey SIM_FOLDER).
  sss::xtf::XtfSurveyOptions read_options;
  read_options.origin = survey.origin;
  sss::xtf::XtfSurveyReport report;
  const sss::Survey lines = sss::xtf::SurveyFromXtf(sss::xtf::ReadXtf(source), read_options, &report);
  std::vector<sss::PingNav> truth_of_ping;  // the simulator's pings in file order
  for (const sss::Trajectory& t : survey.truth->trajectory) truth_of_ping.insert(truth_of_ping.end(), t.begin(), t.end());
  if (report.navigation.size() != truth_of_ping.size()) {
    std::fprintf(stderr, "the reader dropped pings (%zu of %zu kept): the truth cannot be paired by index\n",
                 report.navigation.size(), truth_of_ping.size());
    return 1;
  }
  std::vector<sss::Trajectory> corrected;  // trajectory_slam.csv of a perfect run
  for (std::size_t k = 0; k < lines.swaths.size(); ++k) {
    sss::Trajectory nav = lines.swaths[k].nav;
    for (std::size_t p = 0; p < nav.size(); ++p) {
      const sss::PingNav& truth = truth_of_ping[report.lines[k].first_ping + p];
      nav[p].position_m = truth.position_m;
      nav[p].rpy_rad = truth.rpy_rad;
    }
    corrected.push_back(nav);
  }

  const fs::path before = dir / "lines_only.xtf";
  const fs::path after = dir / "every_ping.xtf";
  sss::xtf::WriteXtfWithNavigation(source, before, corrected, *survey.origin);
  const sss::slam::EveryPingNavigation every =
      sss::slam::CorrectedNavigationForEveryPing(report.navigation, corrected);
  sss::xtf::WriteXtfWithNavigation(source, after, {every.nav}, *survey.origin);

  const sss::geo::LocalFrame frame(*survey.origin);
  std::vector<Eigen::Vector2d> recorded_ne, before_ne, after_ne;
  const Steps recorded_steps = MaxStep(source, frame, &recorded_ne);
  const Steps before_steps = MaxStep(before, frame, &before_ne);
  const Steps after_steps = MaxStep(after, frame, &after_ne);
  // Turn pings against the truth: recorded (= before) and after.
  double worst_before = 0.0, worst_after = 0.0, sum_before = 0.0, sum_after = 0.0;
  int turn_pings = 0;
  for (std::size_t i = 0; i < every.how.size(); ++i) {
    if (every.how[i] == sss::slam::PingCorrection::kInGraph) continue;
    const Eigen::Vector2d truth = truth_of_ping[i].position_m.head<2>();
    const double b = (before_ne[i] - truth).norm(), a = (after_ne[i] - truth).norm();
    worst_before = std::max(worst_before, b);
    worst_after = std::max(worst_after, a);
    sum_before += b * b;
    sum_after += a * a;
    ++turn_pings;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  auto where = [&](const Steps& s) {
    return every.how[s.at] == sss::slam::PingCorrection::kInGraph &&
                   every.how[s.at - 1] == sss::slam::PingCorrection::kInGraph
               ? "inside a line"
               : "at a line end or in a turn";
  };
  std::printf("preset %s seed %llu: %zu pings, %zu lines, %d pings in turns or short runs (%.1f s)\n",
              preset.c_str(), static_cast<unsigned long long>(options.seed), report.navigation.size(),
              lines.swaths.size(), turn_pings, seconds);
  std::printf("max step between consecutive pings, m:\n");
  std::printf("  recorded file                    %.3f (ping %zu, %s)\n", recorded_steps.max_m, recorded_steps.at,
              where(recorded_steps));
  std::printf("  corrected, turns as recorded     %.3f (ping %zu, %s)   [export-xtf before]\n", before_steps.max_m,
              before_steps.at, where(before_steps));
  std::printf("  corrected, turns corrected       %.3f (ping %zu, %s)   [export-xtf now]\n", after_steps.max_m,
              after_steps.at, where(after_steps));
  std::printf("  target: <= recorded + 0.1 = %.3f: %s\n", recorded_steps.max_m + 0.1,
              after_steps.max_m <= recorded_steps.max_m + 0.1 ? "met" : "NOT met");
  std::printf("turn/gap pings vs truth, horizontal error m (rms / max): as recorded %.2f / %.2f, corrected %.2f / %.2f\n",
              std::sqrt(sum_before / std::max(turn_pings, 1)), worst_before,
              std::sqrt(sum_after / std::max(turn_pings, 1)), worst_after);
  fs::remove_all(dir);
  return 0;
}
