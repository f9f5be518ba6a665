// Position-fix benchmark (issue 12): for each seed, simulate a preset that writes fixes.csv
// (surface GNSS at the first and last ping, USBL tracking with outliers; e.g. `tracked`), then
// run `sss-slam run` (no mosaics) five ways on the same survey and compare the raw ATE against
// the truth:
//   closures only (no fixes; today's run without fixes.csv), and for GNSS only (the source
//   "gnss" rows) and for all fixes (GNSS + USBL): fixes only (--no-loop-closures: odometry and
//   fixes) and fixes + closures (the full run).
// Also the "internal" ATE of the fixes runs: the horizontal RMSE after the best 2-D rigid motion
// (rotation + translation) onto the truth, what is left once the fixes' own noise (a rotation and
// shift of the whole survey that no closure can observe) is taken out.
// Also: the INS heading bias estimated by the full runs against the true one (the mean of the
// logged minus the true yaw over all pings), and the injected USBL outliers (truth/fix_errors.csv)
// against the fixes the runs rejected. Ends with the targets checked over all seeds.
//
// Usage: bench_fixes SSS_SLAM_BINARY PRESET SEED [SEED...] [--sim-config FILE]

#include <stdlib.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>
#include <utility>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "child_process.h"
#include "sss/core/pose.h"
#include "sss/io/csv.h"
#include "sss/io/trajectory_csv.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kDeg = 180.0 / std::numbers::pi;

struct Run {
  bool ok = false;
  double ate_dr = 0, ate = 0, internal = 0, seconds = 0;
  double bias_deg = NAN, bias_sigma_deg = NAN;
  int used = 0, rejected = 0;
  std::set<long long> rejected_ms;  // rejected fix times, ms
};

// Horizontal RMSE of `estimate` against `truth` after the best 2-D rigid motion (closed form).
double RigidAlignedRmse(const std::vector<sss::Trajectory>& estimate, const std::vector<sss::Trajectory>& truth) {
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> p;
  for (size_t s = 0; s < truth.size(); ++s)
    for (size_t k = 0; k < truth[s].size(); ++k)
      p.emplace_back(estimate[s][k].position_m.head<2>(), truth[s][k].position_m.head<2>());
  if (p.empty()) return NAN;
  Eigen::Vector2d ca = Eigen::Vector2d::Zero(), cb = Eigen::Vector2d::Zero();
  for (const auto& [a, b] : p) ca += a, cb += b;
  ca /= p.size(), cb /= p.size();
  double dot = 0, cross = 0;
  for (const auto& [a, b] : p) {
    const Eigen::Vector2d u = a - ca, v = b - cb;
    dot += u.dot(v), cross += u.x() * v.y() - u.y() * v.x();
  }
  const Eigen::Rotation2Dd rotation(std::atan2(cross, dot));
  double sum = 0;
  for (const auto& [a, b] : p) sum += (rotation * (a - ca) + cb - b).squaredNorm();
  return std::sqrt(sum / p.size());
}

Run RunOnce(const std::string& binary, const std::string& survey, const std::string& out,
            const std::vector<std::string>& extra) {
  Run r;
  std::vector<std::string> args = {binary, "run", survey, "--no-mosaics", "--out", out};
  args.insert(args.end(), extra.begin(), extra.end());
  const sss::bench::ChildMeasurement child = sss::bench::RunChild(args);
  if (child.exit_code != 0) return r;
  std::ifstream in(fs::path(out) / "run.json");
  const json j = json::parse(in);
  r.ate_dr = j["ate_m"]["dr"], r.ate = j["ate_m"]["slam"], r.seconds = child.wall_s;
  r.internal = RigidAlignedRmse(sss::io::ReadTrajectoryCsv(fs::path(out) / "trajectory_slam.csv"),
                                sss::io::ReadTrajectoryCsv(fs::path(survey) / "truth" / "trajectory.csv"));
  if (j.contains("fixes")) {
    const json& f = j["fixes"];
    r.used = f["used"], r.rejected = f["rejected"];
    if (f.contains("heading_bias")) r.bias_deg = f["heading_bias"]["deg"], r.bias_sigma_deg = f["heading_bias"]["sigma_deg"];
    for (const json& x : f["rejected_fixes"]) r.rejected_ms.insert(std::llround(x["time"].get<double>() * 1000.0));
  }
  r.ok = true;
  return r;
}

// The mean logged - true yaw over all pings, deg.
double TrueHeadingBiasDeg(const fs::path& survey) {
  const auto dr = sss::io::ReadTrajectoryCsv(survey / "navigation.csv");
  const auto truth = sss::io::ReadTrajectoryCsv(survey / "truth" / "trajectory.csv");
  double sum = 0;
  int n = 0;
  for (size_t s = 0; s < dr.size(); ++s)
    for (size_t p = 0; p < dr[s].size(); ++p, ++n) sum += sss::WrapAngle(dr[s][p].rpy_rad.z() - truth[s][p].rpy_rad.z());
  return n > 0 ? sum / n * kDeg : NAN;
}

// The GNSS rows of fixes.csv as their own file; the injected outliers' times (ms).
int WriteGnssOnly(const fs::path& fixes, const fs::path& out) {
  const sss::io::CsvTable t = sss::io::CsvTable::Read(fixes);
  const int source = t.RequireColumn("source");
  std::ofstream o(out);
  for (size_t c = 0; c < t.header().size(); ++c) o << (c ? "," : "") << t.header()[c];
  o << "\n";
  int n = 0;
  for (const sss::io::CsvRow& row : t.rows()) {
    if (row.cells[source] != "gnss") continue;
    for (size_t c = 0; c < row.cells.size(); ++c) o << (c ? "," : "") << row.cells[c];
    o << "\n";
    ++n;
  }
  return n;
}

std::set<long long> InjectedOutliers(const fs::path& fix_errors) {
  std::set<long long> out;
  if (!fs::exists(fix_errors)) return out;
  const sss::io::CsvTable t = sss::io::CsvTable::Read(fix_errors);
  const int time = t.RequireColumn("time"), outlier = t.RequireColumn("outlier");
  for (const sss::io::CsvRow& row : t.rows())
    if (t.Int(row, outlier) != 0) out.insert(std::llround(t.FiniteDouble(row, time) * 1000.0));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> seeds;
  std::string sim_config;
  for (int k = 3; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--sim-config" && k + 1 < argc) sim_config = argv[++k];
    else seeds.push_back(a);
  }
  if (argc < 4 || seeds.empty()) {
    std::fprintf(stderr, "usage: %s SSS_SLAM_BINARY PRESET SEED [SEED...] [--sim-config FILE]\n", argv[0]);
    return 2;
  }
  const std::string binary = argv[1], preset = argv[2];
  const fs::path dir = fs::temp_directory_path() / ("sss-bench-fixes-" + std::to_string(getpid()));
  fs::create_directories(dir);
  setenv("SPDLOG_LEVEL", "warn", 1);
  std::printf("Position fixes on '%s'%s: raw ATE (RMSE of the horizontal + vertical position error over all pings\n"
              "against the truth, m) of DR, closures only, and fixes only / fixes + closures with GNSS at the first\n"
              "and last ping only and with all fixes (GNSS + USBL); the INS heading bias (deg) true and estimated\n"
              "by the full runs; USBL outliers injected / rejected by the all-fixes full run (missed, false).\n",
              preset.c_str(), sim_config.empty() ? "" : (" with " + sim_config).c_str());
  std::printf("  %-4s %6s %6s | %6s %6s %5s | %6s %6s %5s %5s | %11s %5s | %6s %13s %13s | %9s | %5s\n", "seed", "DR",
              "clos", "G fix", "G full", "/DR", "A fix", "A full", "/fix", "/DR", "int fix/full", "/fix", "bias",
              "G est+-sig", "A est+-sig", "outliers", "run s");
  int failures = 0, ran = 0, gnss_fail = 0, all_fail = 0, missed_total = 0, false_total = 0, injected_total = 0;
  double worst_bias_error = 0, worst_gnss = 0, worst_fix_ratio = 0, worst_all_dr = 0, worst_internal = 0;
  for (const std::string& seed : seeds) {
    const fs::path survey = dir / ("survey-" + seed);
    std::vector<std::string> sim = {binary, "simulate", "--preset", preset, "--seed", seed, "--no-previews",
                                    "--out", survey.string()};
    if (!sim_config.empty()) sim.insert(sim.end(), {"--config", sim_config});
    if (sss::bench::RunChild(sim).exit_code != 0 || !fs::exists(survey / "fixes.csv")) {
      std::printf("  %-4s simulate failed or wrote no fixes.csv (the preset or --sim-config must enable fixes)\n",
                  seed.c_str());
      ++failures;
      continue;
    }
    const fs::path gnss = dir / ("gnss-" + seed + ".csv");
    const int gnss_rows = WriteGnssOnly(survey / "fixes.csv", gnss);
    const std::string s = survey.string(), base = (dir / ("run-" + seed)).string();
    const Run closures = RunOnce(binary, s, base + "-closures", {"--no-fixes"});
    const Run g_fix = RunOnce(binary, s, base + "-gfix", {"--fixes", gnss.string(), "--no-loop-closures"});
    const Run g_full = RunOnce(binary, s, base + "-gfull", {"--fixes", gnss.string()});
    const Run a_fix = RunOnce(binary, s, base + "-afix", {"--no-loop-closures"});
    const Run a_full = RunOnce(binary, s, base + "-afull", {});
    if (!closures.ok || !g_fix.ok || !g_full.ok || !a_fix.ok || !a_full.ok || gnss_rows == 0) {
      std::printf("  %-4s a run failed (or no gnss rows in fixes.csv)\n", seed.c_str());
      ++failures;
      continue;
    }
    ++ran;
    const double bias = TrueHeadingBiasDeg(survey);
    const std::set<long long> injected = InjectedOutliers(survey / "truth" / "fix_errors.csv");
    int missed = 0, false_rejections = 0;
    for (const long long t : injected) missed += a_full.rejected_ms.count(t) == 0;
    for (const long long t : a_full.rejected_ms) false_rejections += injected.count(t) == 0;
    const double dr = closures.ate_dr;
    std::printf("  %-4s %6.2f %6.2f | %6.2f %6.2f %5.2f | %6.2f %6.2f %5.2f %5.2f | %5.2f %5.2f %5.2f | %6.3f "
                "%6.3f+-%.3f %6.3f+-%.3f | %3zu %2d %2d | %5.0f\n",
                seed.c_str(), dr, closures.ate, g_fix.ate, g_full.ate, g_full.ate / dr, a_fix.ate, a_full.ate,
                a_full.ate / a_fix.ate, a_full.ate / dr, a_fix.internal, a_full.internal,
                a_full.internal / a_fix.internal, bias, g_full.bias_deg, g_full.bias_sigma_deg, a_full.bias_deg,
                a_full.bias_sigma_deg, injected.size(), missed, false_rejections,
                closures.seconds + g_fix.seconds + g_full.seconds + a_fix.seconds + a_full.seconds);
    gnss_fail += g_full.ate > 0.5 * dr;
    all_fail += a_full.ate > 0.7 * a_fix.ate || a_full.ate > 0.35 * dr || missed > 0;
    missed_total += missed, false_total += false_rejections, injected_total += static_cast<int>(injected.size());
    worst_bias_error = std::max(worst_bias_error, std::abs(a_full.bias_deg - bias));
    worst_gnss = std::max(worst_gnss, g_full.ate / dr);
    worst_fix_ratio = std::max(worst_fix_ratio, a_full.ate / a_fix.ate);
    worst_all_dr = std::max(worst_all_dr, a_full.ate / dr);
    worst_internal = std::max(worst_internal, a_full.internal / a_fix.internal);
  }
  if (ran > 0)
    std::printf("\n  over %d seeds: GNSS full / DR max %.2f (target <= 0.5; %d seeds miss); all fixes: full / fixes-only "
                "max %.2f (target <= 0.7), full / DR max %.2f (target <= 0.35); %d seeds miss;\n  USBL outliers: %d "
                "injected, %d missed (target 0), %d good fixes rejected; heading bias error (all fixes) max %.3f deg;\n"
                "  internal ATE (after the best rigid motion) full / fixes-only max %.2f\n",
                ran, worst_gnss, gnss_fail, worst_fix_ratio, worst_all_dr, all_fail, injected_total, missed_total,
                false_total, worst_bias_error, worst_internal);
  std::printf("\n");
  fs::remove_all(dir);
  return failures == 0 ? 0 : 1;
}
