#include "sss/pipeline/run_folder.h"

#include <signal.h>
#include <sys/types.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <map>
#include <numbers>
#include <optional>
#include <system_error>
#include <utility>

#include "sss/core/error.h"
#include "sss/core/parallel.h"
#include "sss/geo/local_frame.h"
#include "sss/gis/geojson.h"
#include "sss/gis/geopackage.h"
#include "sss/io/atomic_file.h"
#include "sss/io/csv.h"
#include "sss/io/matches_csv.h"
#include "sss/io/trajectory_csv.h"
#include "sss/pipeline/run.h"
#include "sss/slam/loop_closures_csv.h"

namespace sss::pipeline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Degrees from radians, as x * 180 / pi (not x * (180 / pi): run.json keeps its last digits).
double Deg(double rad) { return rad * 180.0 / std::numbers::pi; }

fs::path WithoutTrailingSeparator(const fs::path& path) {
  fs::path p = path.lexically_normal();
  if (p.filename().empty() && p.has_parent_path()) p = p.parent_path();
  return p;
}

// fix_residuals.csv: every fix with its outcome and its residual (trajectory - fix) along DR
// and along SLAM (empty cells for fixes not in the graph).
void WriteFixResidualsCsv(const fs::path& path, const std::vector<PositionFix>& fixes,
                          const slam::PoseGraphReport& report) {
  io::CsvWriter w({"time", "north", "east", "sigma_m", "source", "status", "dr_residual_north_m",
                   "dr_residual_east_m", "slam_residual_north_m", "slam_residual_east_m"});
  for (size_t k = 0; k < fixes.size(); ++k) {
    const PositionFix& f = fixes[k];
    w.Add(f.time_s).Add(f.position_m.x()).Add(f.position_m.y()).Add(f.sigma_m).AddText(f.source);
    w.AddText(slam::FixOutcomeName(report.fix_outcomes[k]));
    const Eigen::Vector2d dr = report.fix_residual_dr_m[k], slam = report.fix_residual_m[k];
    for (const double v : {dr.x(), dr.y(), slam.x(), slam.y()}) {
      if (std::isfinite(v)) w.Add(v);
      else w.AddText("");
    }
    w.EndRow();
  }
  io::WriteFileAtomically(path, w.text());
}

// Temporary folders of earlier runs into `out` that were killed (their process is gone):
// ".NAME.partial-PID-..." siblings whose PID no longer exists.
void RemoveAbandonedStaging(const fs::path& out) {
  std::string prefix(1, '.');  // built in steps: "." + a + b trips GCC 12's -Wrestrict (a false positive)
  prefix += out.filename().string();
  prefix += ".partial-";
  std::error_code error;
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  for (const fs::directory_entry& e : fs::directory_iterator(parent, error)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || !e.is_directory(error)) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), error);
  }
}

// The GeoPackage's last-change stamp: the survey's last ping when its clock is Unix time (XTF,
// JSF), else the epoch, so that the same input gives the same file.
std::string LastChangeUtc(const Survey& survey) {
  double t = 0.0;
  for (const Swath& s : survey.swaths)
    if (!s.nav.empty()) t = std::max(t, s.nav.back().time_s);
  constexpr double kYear1973 = 1e8;  // below: a relative clock (simulated surveys)
  const std::time_t seconds = t > kYear1973 && t < 4e9 ? static_cast<std::time_t>(t) : 0;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%S.000Z", &utc);
  return text;
}

}  // namespace

RunFolder::RunFolder(const fs::path& out, bool flush_on_a_thread) : out_(WithoutTrailingSeparator(out)) {
  const std::string name = out_.string();
  std::error_code error;
  const fs::file_status status = fs::status(out_, error);
  if (fs::exists(status)) {
    if (!fs::is_directory(status))
      throw InputError(name, "--out", "exists and is not a folder: expected a new folder, or an earlier run's");
    if (!fs::is_empty(out_, error) && !fs::exists(out_ / "run.json"))
      throw InputError(name, "--out",
                       "is a folder that holds no run.json: expected a new or empty folder, or an earlier run's "
                       "(which is replaced)");
  }
  const fs::path parent = out_.has_parent_path() ? out_.parent_path() : fs::path(".");
  fs::create_directories(parent, error);
  if (error || !fs::is_directory(parent))
    throw InputError(name, "--out",
                     "cannot create its parent folder " + parent.string() + ": " +
                         (error ? error.message() : std::string("a file is in the way")));
  RemoveAbandonedStaging(out_);
  staging_ = io::UniqueSiblingPath(out_, "partial");
  if (!fs::create_directory(staging_, error) || error)
    throw InputError(name, "--out",
                     "cannot create a folder in " + parent.string() + ": " +
                         (error ? error.message() : std::string("it exists")));
  flush_ = std::make_unique<io::DeferredFlush>(staging_, flush_on_a_thread);
}

RunFolder::~RunFolder() {
  flush_.reset();
  if (committed_) return;
  std::error_code ignored;
  fs::remove_all(staging_, ignored);
}

void RunFolder::Commit() {
  flush_->Flush();  // every file on the device before the folder is renamed into place
  std::error_code error;
  fs::path old;
  if (fs::exists(out_, error)) {
    old = io::UniqueSiblingPath(out_, "old");
    fs::rename(out_, old, error);
    if (error) throw InputError(out_.string(), "--out", "cannot replace the earlier run folder: " + error.message());
  }
  fs::rename(staging_, out_, error);
  if (error) {
    if (!old.empty()) fs::rename(old, out_, error);
    throw InputError(out_.string(), "--out", "cannot rename the finished run folder into place: " + error.message());
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, error);
  io::FlushFolder(out_.has_parent_path() ? out_.parent_path() : fs::path("."));  // the rename
}

std::vector<RunFileTask> RunFileTasks(const RunResult& r) {
  std::vector<RunFileTask> files = {
      {"trajectory_dr.csv", [&r](const fs::path& path) { io::WriteTrajectoryCsv(path, r.dr); }},
      {"trajectory_slam.csv", [&r](const fs::path& path) { io::WriteTrajectoryCsv(path, r.graph.corrected); }},
      {"matches.csv", [&r](const fs::path& path) { io::WriteMatchesCsv(path, r.match.matches); }},
      {"loop_closures.csv", [&r](const fs::path& path) { slam::WriteLoopClosuresCsv(path, r.closures.problems); }}};
  if (r.every_ping)
    files.push_back({"trajectory_slam_all.csv", [&r](const fs::path& path) {
                       io::WriteEveryPingTrajectoryCsv(path, r.every_ping->nav, r.every_ping->graph_ping);
                     }});
  if (!r.fixes.files.empty())
    files.push_back({"fix_residuals.csv",
                     [&r](const fs::path& path) { WriteFixResidualsCsv(path, r.fixes.fixes, r.graph.report); }});
  // GIS layers in WGS 84: needs the survey's geodetic origin. Closures are drawn on SLAM.
  if (r.survey->origin) {
    struct Gis {
      geo::LocalFrame frame;
      std::vector<gis::NamedTrajectory> both;
    };
    auto g = std::make_shared<const Gis>(
        Gis{geo::LocalFrame(*r.survey->origin), {{"dr", r.dr}, {"slam", r.graph.corrected}}});
    files.push_back({"trajectories.geojson", [g](const fs::path& path) {
                       gis::WriteTrajectoriesGeoJsonFile(path, g->both, g->frame);
                     }});
    files.push_back({"loop_closures.geojson", [&r, g](const fs::path& path) {
                       gis::WriteGeoJsonFile(path, gis::LoopClosuresGeoJson(r.closures.problems, r.graph.corrected, g->frame));
                     }});
    files.push_back({"run.gpkg", [&r, g](const fs::path& path) {
                       gis::WriteRunGeoPackage(path, g->both, r.closures.problems, r.graph.corrected, g->frame,
                                               {LastChangeUtc(*r.survey)});
                     }});
  }
  return files;
}

std::vector<std::string> WriteRunFiles(const RunResult& r, const fs::path& dir) {
  // The files are independent: written in parallel (each atomically). The large GIS files
  // (listed last) are started first: the threads then finish together.
  const std::vector<RunFileTask> files = RunFileTasks(r);
  const int n = static_cast<int>(files.size());
  ParallelFor(0, n, [&](int k) { files[n - 1 - k].write(dir / files[n - 1 - k].name); }, r.options.threads);
  std::vector<std::string> written;
  for (const RunFileTask& file : files) written.push_back(file.name);
  return written;
}

json RunJson(const RunResult& r) {
  const Survey& survey = *r.survey;
  const RunOptions& o = r.options;
  const slam::ClosureReport& cr = r.closures.report;
  const slam::PoseGraphReport& g = r.graph.report;
  json j;
  j["input"] = r.input;
  j["input_absolute"] = fs::absolute(r.input).string();
  j["bins_per_side"] = survey.sonar.bins_per_side;  // after --bins: the pixels of matches.csv
  j["trajectory"] = r.trajectory_label;
  j["correspondences"] = o.oracle ? "oracle (truth/correspondences.csv)" : "detected";
  j["config"] = {{"acceptance", o.relative.acceptance == slam::ClosureAcceptance::kConsistency ? "consistency"
                                                                                               : "disagreement_reduction"},
                 {"incremental", o.graph.incremental},
                 {"key_poses_at_constraints", o.graph.key_poses_at_constraints},
                 {"key_pose_spacing_m", o.graph.key_pose_spacing_m},
                 {"closure_loss_scale", o.graph.closure_loss_scale},
                 {"odometry_translation_fraction", o.graph.odometry_translation_fraction},
                 {"mosaic_resolution_m", o.mosaic.resolution_m}};
  slam::VisitStoredOptions(o.relative, [&](const char* name, const auto& value) { j["config"][name] = value; });
  j["counts"] = {{"swaths", survey.swaths.size()},
                 {"pings", survey.NumPings()},
                 {"overlapping_pairs", r.match.matched.overlapping_pairs.size()},
                 {"matches", r.match.matches.size()},
                 {"relative_pose_problems", cr.problems},
                 {"loop_closures", cr.accepted},
                 {"pose_graph_solves", g.solves}};
  j["closure_outcomes"] = {{"accepted", cr.accepted},
                           {"not_converged", cr.not_converged},
                           {"no_covariance", cr.no_covariance},
                           {"no_geometry", cr.no_geometry},
                           {"inconsistent_with_dr", cr.inconsistent_with_dr},
                           {"inconsistent_with_pair", cr.inconsistent_with_pair},
                           {"rejected_by_graph", cr.rejected_by_graph},
                           {"too_uncertain", cr.too_uncertain},
                           {"pair_inconsistent_with_graph", cr.pair_inconsistent_with_graph},
                           {"disagreement_not_reduced", cr.disagreement_not_reduced}};
  const bool fixes_in_graph = g.fixes_used + g.fixes_rejected > 0;
  if (!r.fixes.files.empty()) {
    json f;
    f["files"] = r.fixes.files;
    std::map<std::string, int> count;
    for (const slam::FixOutcome outcome : g.fix_outcomes) ++count[slam::FixOutcomeName(outcome)];
    f["total"] = r.fixes.fixes.size();
    for (const slam::FixOutcome outcome : {slam::FixOutcome::kUsed, slam::FixOutcome::kRejected,
                                           slam::FixOutcome::kOutsideSpan, slam::FixOutcome::kInGap})
      f[slam::FixOutcomeName(outcome)] = count[slam::FixOutcomeName(outcome)];
    json rejected = json::array();
    for (size_t k = 0; k < r.fixes.fixes.size(); ++k)
      if (g.fix_outcomes[k] == slam::FixOutcome::kRejected)
        rejected.push_back({{"file", r.fixes.fixes[k].file},
                            {"line", r.fixes.fixes[k].line},
                            {"time", r.fixes.fixes[k].time_s},
                            {"source", r.fixes.fixes[k].source},
                            {"residual_m", g.fix_residual_m[k].norm()}});
    f["rejected_fixes"] = rejected;
    if (g.heading_bias_estimated)
      f["heading_bias"] = {{"deg", Deg(g.heading_bias_rad)}, {"sigma_deg", Deg(g.heading_bias_sigma_rad)}};
    f["initial_alignment"] = {{"yaw_deg", Deg(g.initial_alignment.yaw_rad)},
                              {"translation_m", {g.initial_alignment.translation_m.x(), g.initial_alignment.translation_m.y()}}};
    j["fixes"] = f;
  }
  if ((o.graph.estimate_speed_scale && !r.closures.closures.empty()) ||
      (fixes_in_graph && o.graph.calibrate_speed_scale_with_fixes))
    j["dr_calibration"] = {{"speed_scale_error", g.speed_scale_error},
                           {"speed_scale_sigma", g.speed_scale_sigma},
                           {"speed_scale_used", g.speed_scale_used},
                           {"world_velocity_error_mps", {g.world_velocity_error_mps.x(), g.world_velocity_error_mps.y()}}};
  if (o.graph.estimate_speed_scale && o.graph.speed_scale_from_pairs && !r.closures.closures.empty()) {
    const slam::SpeedScaleFromPairs& p = g.speed_scale_pairs;
    json pairs = json::array();
    for (const slam::PairSpeedScale& q : p.pairs)
      pairs.push_back({{"swaths", {q.swath_a, q.swath_b}},
                       {"closures", q.closures},
                       {"outliers", q.outliers},
                       {"median_across_m", q.median_across_m},
                       {"speed_scale", q.speed_scale},
                       {"drift_mps", q.drift_mps}});
    j["dr_calibration"]["pairs"] = {{"mean", p.mean}, {"sd", p.sd}, {"t", p.t}, {"significant", p.significant},
                                    {"per_pair", pairs}};
  }
  if (!r.graph.why_unchanged.empty()) j["trajectory_unchanged_because"] = r.graph.why_unchanged;
  if (r.every_ping)
    j["every_ping"] = {{"pings", r.every_ping->nav.size()},
                       {"in_graph", r.every_ping->in_graph},
                       {"interpolated", r.every_ping->interpolated},
                       {"held", r.every_ping->held},
                       {"recorded", r.every_ping->recorded},
                       {"max_step_recorded_m", slam::MaxHorizontalStep(r.recorded_every_ping)},
                       {"max_step_corrected_m", slam::MaxHorizontalStep(r.every_ping->nav)}};
  json stages = json::array();
  for (const StageTiming& s : r.stages) {
    json stage = {{"stage", s.name},
                  {"seconds", s.seconds},
                  {"cpu_s", s.cpu_s},
                  {"peak_rss_mib", s.peak_rss_mib},
                  {"summary", s.summary}};
    if (!s.parts.empty()) {
      stage["parts_s"] = json::object();
      for (const auto& [part, seconds] : s.parts) stage["parts_s"][part] = seconds;
    }
    stages.push_back(stage);
  }
  j["stages"] = stages;
  if (r.mosaic_dr && r.mosaic_slam) {
    j["mosaic_consistency"] = {{"dr", r.mosaic_dr->mean_ncc}, {"slam", r.mosaic_slam->mean_ncc}, {"pairs", r.mosaic_slam->pairs}};
    // The seams per overlapping pair, along DR and along SLAM (pairs scored in both).
    json per_pair = json::array();
    for (const mosaic::PairConsistency& d : r.mosaic_dr->per_pair)
      for (const mosaic::PairConsistency& c : r.mosaic_slam->per_pair)
        if (c.swath_a == d.swath_a && c.swath_b == d.swath_b)
          per_pair.push_back({{"swath_a", c.swath_a}, {"swath_b", c.swath_b}, {"dr", d.ncc}, {"slam", c.ncc},
                              {"shared_area_m2", c.shared_area_m2}});
    j["mosaic_consistency"]["per_pair"] = per_pair;
  }
  if (r.ate_dr)
    j["ate_m"] = {{"dr", r.ate_dr->rmse_m}, {"slam", r.ate_slam->rmse_m}, {"dr_horizontal", r.ate_dr->horizontal_rmse_m},
                  {"slam_horizontal", r.ate_slam->horizontal_rmse_m}};
  j["seconds"] = r.seconds;
  j["peak_rss_mib"] = r.peak_rss_mib;
  j["canonical_on_disk_mib"] = r.canonical_on_disk_mib;  // 0: the canonical images stayed in memory
  return j;
}

}  // namespace sss::pipeline
