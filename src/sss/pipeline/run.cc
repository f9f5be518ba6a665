#include "sss/pipeline/run.h"

#include <sys/resource.h>
#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <algorithm>
#include <chrono>
#include <fstream>
#include <future>
#include <map>
#include <numeric>
#include <utility>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "sss/core/error.h"
#include "sss/core/parallel.h"
#include "sss/geo/local_frame.h"
#include "sss/geo/projected_crs.h"
#include "sss/io/atomic_file.h"
#include "sss/io/csv.h"
#include "sss/io/fixes_csv.h"
#include "sss/mosaic/mosaic_files.h"
#include "sss/pipeline/canonical_scratch.h"
#include "sss/pipeline/run_folder.h"

namespace sss::pipeline {
namespace {

namespace fs = std::filesystem;

std::vector<PixelMatch> OracleMatches(const Survey& survey) {
  std::vector<PixelMatch> out;
  for (const Correspondence& c : survey.truth->correspondences)
    out.push_back({c.swath_a, c.ping_a, c.bin_a, c.swath_b, c.ping_b, c.bin_b, 0.0});
  return out;
}

// The process's user + system time so far, s.
double CpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// The process's resident memory now (not its peak), MiB; 0 where /proc is not there.
double ResidentMib() {
  std::ifstream statm("/proc/self/statm");
  double pages_total = 0.0, pages_resident = 0.0;
  if (!(statm >> pages_total >> pages_resident)) return 0.0;
  return pages_resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

// Stage timing and memory, one StageTiming per stage.
class Stages {
 public:
  explicit Stages(const RunCallbacks& callbacks) : callbacks_(callbacks) {}
  void Progress(const std::string& stage, double fraction) {
    if (callbacks_.cancel_requested && callbacks_.cancel_requested()) throw Cancelled();
    if (callbacks_.progress) callbacks_.progress(stage, fraction);
  }
  void Done(const std::string& name, const std::string& summary,
            std::vector<std::pair<std::string, double>> parts = {}) {
    const auto now = std::chrono::steady_clock::now();
    const double cpu = CpuSeconds();
    StageTiming t{name, std::chrono::duration<double>(now - last_).count(), cpu - last_cpu_s_, PeakRssMib(), summary,
                  std::move(parts)};
    last_cpu_s_ = cpu;
    spdlog::debug("run: after {}: resident {:.0f} MiB (peak so far {:.0f} MiB)", name, ResidentMib(), t.peak_rss_mib);
    last_ = now;
    if (callbacks_.stage_done) callbacks_.stage_done(t);
    timings_.push_back(std::move(t));
  }
  std::vector<StageTiming> Take() { return std::move(timings_); }

 private:
  const RunCallbacks& callbacks_;
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  double last_cpu_s_ = CpuSeconds();
  std::vector<StageTiming> timings_;
};

std::string GraphSummary(const GraphStage& g) {
  if (!g.why_unchanged.empty()) return "skipped: " + g.why_unchanged;
  const slam::PoseGraphReport& r = g.report;
  const std::string poses =
      r.poses == r.pings ? fmt::format("{} poses", r.poses) : fmt::format("{} key poses of {} pings", r.poses, r.pings);
  const std::string speed_scale = slam::DescribeSpeedScale(r);
  return fmt::format("{}, {} odometry and {} loop-closure factors ({} removed by the graph's test, {} with {} swath "
                     "pairs by the pair test), {} position "
                     "fixes ({} rejected), {} solves, cost {:.4g} -> {:.4g}{}",
                     poses, r.odometry_factors, r.closure_factors, r.rejected_closures.size(),
                     r.pair_rejected_closures.size(), r.rejected_pairs.size(), r.fixes_used,
                     r.fixes_rejected, r.solves, r.initial_cost, r.final_cost,
                     speed_scale.empty() ? "" : ", " + speed_scale);
}

// The mosaics' GeoTIFF options on `threads` threads.
io::GeoTiffOptions TiffWith(io::GeoTiffOptions tiff, int threads) {
  tiff.threads = threads;
  return tiff;
}

}  // namespace

void ReturnFreedMemory() {
#ifdef __GLIBC__
  // Freed blocks below glibc's mmap threshold stay in the heap, counted in the RSS, until trimmed.
  malloc_trim(0);
#endif
}

double PeakRssMib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss / 1024.0;  // ru_maxrss is in KiB on Linux
}

image::CanonicalOptions ResolveCanonicalOptions(const FrontEndOptions& front_end, const Survey& survey) {
  image::CanonicalOptions options = front_end.canonical;
  if (front_end.seabed != "flat" && front_end.seabed != "bathymetry")
    throw InputError("", "seabed", "expected flat or bathymetry, got '" + front_end.seabed + "'");
  options.seabed = front_end.seabed == "bathymetry" ? image::SeabedModel::kBathymetry : image::SeabedModel::kFlat;
  if (options.seabed == image::SeabedModel::kBathymetry && !survey.bathymetry)
    throw InputError("", "--seabed bathymetry", "the survey has no bathymetry grid");
  if (const std::string error = options.Check(); !error.empty()) throw InputError("", "", error);
  return options;
}

std::string RunOptions::Check() const {
  if (threads < 0) return "threads: expected 0 (all cores) or more, got " + std::to_string(threads);
  if (!(canonical_memory_mib >= 0.0)) return "canonical_memory_mib: expected a number >= 0";
  for (const std::string& e : {relative.Check(), graph.Check(), mosaic.Check(), geotiff.Check()})
    if (!e.empty()) return e;
  return "";
}

LoadedFixes LoadFixes(const std::vector<std::string>& files, const Survey& survey, const std::string& crs) {
  LoadedFixes out;
  out.files = files;
  if (files.empty()) return out;
  std::optional<geo::LocalFrame> frame;
  if (survey.origin) frame.emplace(*survey.origin);
  std::unique_ptr<geo::ProjectedToGeodetic> projected;
  if (!crs.empty()) {
    try {
      projected = std::make_unique<geo::ProjectedToGeodetic>(crs);
    } catch (const std::invalid_argument& e) {
      throw InputError("", "--crs", e.what());
    }
  }
  for (const std::string& file : files) {
    std::vector<PositionFix> f = io::ReadFixesCsv(file, frame ? &*frame : nullptr, projected.get());
    out.fixes.insert(out.fixes.end(), f.begin(), f.end());
  }
  std::stable_sort(out.fixes.begin(), out.fixes.end(),
                   [](const PositionFix& a, const PositionFix& b) { return a.time_s < b.time_s; });
  return out;
}

std::vector<image::CanonicalSwath> CanonicalImages(const Survey& survey, const std::vector<Trajectory>& dr,
                                                   const image::CanonicalOptions& options) {
  match::SurveyMatchOptions o;
  o.canonical = options;
  o.threads = options.threads;
  return match::MakeCanonicalSwaths(survey, dr, o).canonical;
}

namespace {

// The match stage; `release` (the same survey, writable), when given, loses each swath's
// waterfall as soon as its canonical image is made, and a bathymetry grid a flat seabed ignores.
// `group`: swaths made and detected at a time (match::MatchSurveyInGroups; 0 = all).
MatchStage Match(const Survey& survey, const std::vector<Trajectory>& dr, const RunOptions& options, Survey* release,
                 const std::function<void(int, image::CanonicalSwath&)>& detected, int group = 0,
                 const std::function<void(int, int)>& group_needed = {}) {
  const int n = static_cast<int>(survey.swaths.size());
  std::function<void(int)> swath_done;
  if (release)
    swath_done = [&](int s) {
      release->swaths[s].waterfall.release();
      const bool group_made = s == n - 1 || (group > 0 && s % group == group - 1);
      if (s == n - 1 && options.matching.canonical.seabed == image::SeabedModel::kFlat) release->bathymetry.reset();
      if (group_made) ReturnFreedMemory();
    };
  MatchStage out;
  out.matched = match::MatchSurveyInGroups(survey, dr, options.matching, group, group_needed, swath_done, detected);
  out.matches = options.oracle ? OracleMatches(survey) : out.matched.pixel_matches;
  return out;
}

}  // namespace

MatchStage MatchSwaths(const Survey& survey, const std::vector<Trajectory>& dr, const RunOptions& options) {
  return Match(survey, dr, options, nullptr, {});
}

MatchStage MatchSwathsReleasingWaterfalls(Survey* survey, const std::vector<Trajectory>& dr, const RunOptions& options,
                                          const std::function<void(int, image::CanonicalSwath&)>& detected, int group,
                                          const std::function<void(int first, int last)>& group_needed) {
  return Match(*survey, dr, options, survey, detected, group, group_needed);
}

void ReadWaterfalls(const input::SurveySource& source, Survey* survey, int first, int last, int threads) {
  std::vector<std::exception_ptr> errors(std::max(0, last - first));
  ParallelFor(first, last, [&](int s) {
    try {
      survey->swaths[s].waterfall = input::LoadWaterfall(source, *survey, s);
    } catch (...) {
      errors[s - first] = std::current_exception();
    }
  }, threads);
  for (const std::exception_ptr& error : errors)  // the first swath's, whichever thread found it
    if (error) std::rethrow_exception(error);
}

ClosureStage EstimateClosures(const std::vector<PixelMatch>& matches, const std::vector<Trajectory>& dr,
                              const SonarDescription& sonar, const slam::RelativePoseOptions& options) {
  ClosureStage out;
  out.closures = slam::EstimateLoopClosures(matches, dr, sonar, options, &out.report, nullptr, &out.problems);
  return out;
}

GraphStage SolveGraph(const std::vector<Trajectory>& dr, ClosureStage* closures, const std::vector<PositionFix>& fixes,
                      const slam::PoseGraphOptions& options) {
  GraphStage out;
  out.corrected = dr;
  if (closures->closures.empty() && fixes.empty()) return out;
  // The graph places the fixes itself and reports each one's outcome.
  out.corrected = slam::OptimizePoseGraph(dr, closures->closures, fixes, options, &out.report);
  // The graph's rejections, marked on the problems (accepted closures keep their order there).
  std::vector<size_t> accepted_index;
  for (size_t k = 0; k < closures->problems.size(); ++k)
    if (closures->problems[k].outcome == slam::ProblemOutcome::kAccepted) accepted_index.push_back(k);
  for (const int k : out.report.rejected_closures)
    closures->problems[accepted_index[k]].outcome = slam::ProblemOutcome::kRejectedByGraph;
  for (const int k : out.report.pair_rejected_closures)
    closures->problems[accepted_index[k]].outcome = slam::ProblemOutcome::kPairInconsistentWithGraph;
  closures->report = slam::ClosureReport::Of(closures->problems);
  return out;
}

namespace {

// The georeference of every swath along `trajectory`, as the mosaics draw them.
std::vector<image::SwathGeoreference> MosaicGeoreferences(const Survey& survey, const std::vector<Trajectory>& trajectory,
                                                          const image::CanonicalOptions& canonical_options) {
  const BathymetryGrid* bathymetry = survey.bathymetry ? &*survey.bathymetry : nullptr;
  std::vector<image::SwathGeoreference> geos;
  for (size_t s = 0; s < survey.swaths.size(); ++s)
    geos.push_back(image::MakeCanonicalGeoreference(trajectory[s], survey.sonar, canonical_options, bathymetry));
  return geos;
}

}  // namespace

std::vector<MosaicStage> BuildMosaics(const Survey& survey, const std::vector<const std::vector<Trajectory>*>& trajectories,
                                      const std::vector<image::CanonicalSwath>& canonical,
                                      const image::CanonicalOptions& canonical_options,
                                      const mosaic::MosaicOptions& options,
                                      std::vector<image::CanonicalSwath>* release) {
  std::function<void(int)> swath_drawn;
  if (release) swath_drawn = [release](int s) { (*release)[s] = {}; };
  std::vector<MosaicStage> out = BuildMosaics(survey, trajectories, mosaic::InMemory(canonical, options.turns),
                                              canonical_options, options, swath_drawn);
  if (release) ReturnFreedMemory();
  return out;
}

std::vector<MosaicStage> BuildMosaics(const Survey& survey, const std::vector<const std::vector<Trajectory>*>& trajectories,
                                      const mosaic::SwathSource& swaths,
                                      const image::CanonicalOptions& canonical_options,
                                      const mosaic::MosaicOptions& options,
                                      const std::function<void(int swath)>& swath_drawn) {
  std::vector<std::vector<image::SwathGeoreference>> geos;
  for (const std::vector<Trajectory>* trajectory : trajectories)
    geos.push_back(MosaicGeoreferences(survey, *trajectory, canonical_options));
  const auto start = std::chrono::steady_clock::now();
  std::vector<mosaic::Mosaic> mosaics = mosaic::BuildMosaics(swaths, geos, options, swath_drawn);
  const double draw_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::vector<MosaicStage> out(mosaics.size());
  for (size_t t = 0; t < mosaics.size(); ++t) {
    const auto measured = std::chrono::steady_clock::now();
    const mosaic::ConsistencyReport consistency = mosaic::MeasureConsistency(mosaics[t], {});
    out[t].draw_s = draw_s;
    out[t].consistency_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - measured).count();
    out[t].mean_ncc = consistency.mean_ncc;
    out[t].pairs = consistency.scored_pairs;
    out[t].per_pair = consistency.pairs;
    out[t].mosaic = std::move(mosaics[t]);
  }
  return out;
}

namespace {

// The mosaic along `trajectory` drawn band by band from `swaths`, its files written as it goes
// (mosaic::StreamMosaicFiles): its stage without the mosaic (draw_s includes the files).
// `band_drawn` as StreamMosaicFiles'.
MosaicStage StreamMosaic(const std::string& base, const Survey& survey, const std::vector<Trajectory>& trajectory,
                         const mosaic::SwathSource& swaths, const image::CanonicalOptions& canonical_options,
                         const mosaic::MosaicOptions& options, const io::GeoTiffOptions& tiff,
                         const std::function<void(int rows_done, int rows)>& band_drawn) {
  const auto start = std::chrono::steady_clock::now();
  const mosaic::StreamedMosaic streamed = mosaic::StreamMosaicFiles(
      base, swaths, MosaicGeoreferences(survey, trajectory, canonical_options), options, survey, tiff, band_drawn);
  MosaicStage stage;
  stage.draw_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto measured = std::chrono::steady_clock::now();
  const mosaic::ConsistencyReport consistency = mosaic::MeasureConsistency(streamed.mosaic, {});
  stage.consistency_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - measured).count();
  stage.mean_ncc = consistency.mean_ncc;
  stage.pairs = consistency.scored_pairs;
  stage.per_pair = consistency.pairs;
  return stage;
}

}  // namespace

MosaicStage BuildMosaic(const Survey& survey, const std::vector<Trajectory>& trajectories,
                        const std::vector<image::CanonicalSwath>& canonical,
                        const image::CanonicalOptions& canonical_options, const mosaic::MosaicOptions& options) {
  return std::move(BuildMosaics(survey, {&trajectories}, canonical, canonical_options, options)[0]);
}

RunResult Run(const RunRequest& request, const RunCallbacks& callbacks) {
  const auto start = std::chrono::steady_clock::now();
  RunResult r;
  r.input = request.source.input;
  r.options = request.options;
  RunOptions& options = r.options;
  options.relative.threads = options.graph.threads = options.matching.threads = options.mosaic.threads =
      options.threads;
  if (const std::string e = options.Check(); !e.empty()) throw InputError("", "", e);
  // Without keep_features each swath's keypoints go as soon as its pairs are matched.
  options.matching.keep_features = request.keep_features;
  // The folder is checked (and its temporary sibling made) before any work.
  std::optional<RunFolder> folder;
  if (!request.out.empty()) folder.emplace(request.out, /*flush_on_a_thread=*/options.threads != 1);

  Stages stages(callbacks);
  stages.Progress("reading", 0.0);
  input::SurveySource source = request.source;  // the recording's conversion on `threads` too
  source.xtf.options.waterfall.threads = source.xtf.options.bottom_track.threads = source.threads = options.threads;
  // A flat-seabed run never reads the bathymetry grid; unless the survey is kept whole, it is not loaded.
  if (options.front_end.seabed == "flat" && !request.keep_waterfalls) source.bathymetry = false;
  // A folder's waterfalls are read below: all at once, or group by group when the canonical
  // images go to disk.
  source.defer_waterfalls = !request.keep_waterfalls && fs::is_directory(request.source.input);
  auto survey_owned = std::make_shared<Survey>(input::LoadSurvey(source, &r.notes, &r.recorded_every_ping));
  r.survey = survey_owned;
  const Survey& survey = *survey_owned;
  r.dr = input::ChooseTrajectories(survey, request.source, &r.trajectory_label);
  options.matching.canonical = ResolveCanonicalOptions(options.front_end, survey);
  if (const std::string e = options.matching.Check(); !e.empty()) throw InputError("", "", e);
  if (options.oracle && !survey.truth)
    throw InputError(request.source.input, "--oracle", "the survey has no truth/correspondences.csv");
  std::vector<std::string> fix_files = request.fix_files;
  const fs::path folder_fixes = fs::path(request.source.input) / "fixes.csv";
  if (fix_files.empty() && request.folder_fixes && fs::is_directory(request.source.input) && fs::exists(folder_fixes))
    fix_files.push_back(folder_fixes.string());
  r.fixes = LoadFixes(fix_files, survey, request.source.xtf.crs);
  // Canonical images too large to hold together are made and detected a few swaths at a time
  // (their waterfalls read and released as they go), then go to disk until the mosaics read them
  // back (or are dropped when there are no mosaics).
  const double canonical_bytes =
      CanonicalImageBytes(survey, image::CanonicalGroundAxis(survey.sonar, options.matching.canonical),
                          options.mosaics && options.mosaic.turns == mosaic::TurnPings::kExclude);
  const bool in_groups = !request.keep_canonical && !request.keep_waterfalls &&
                         canonical_bytes > options.canonical_memory_mib * 1024.0 * 1024.0;
  std::unique_ptr<CanonicalScratch> scratch;
  if (in_groups && options.mosaics)
    scratch = std::make_unique<CanonicalScratch>(static_cast<int>(survey.swaths.size()), options.mosaic.turns);
  const int group = in_groups ? (options.threads > 0 ? options.threads : HardwareThreads()) : 0;
  // A folder's waterfalls: group by group then, else all of them now (a recording's are decoded whole).
  if (source.defer_waterfalls && !in_groups)
    ReadWaterfalls(source, survey_owned.get(), 0, static_cast<int>(survey.swaths.size()), options.threads);
  std::function<void(int, int)> group_needed;
  if (source.defer_waterfalls && in_groups)
    group_needed = [&](int first, int last) { ReadWaterfalls(source, survey_owned.get(), first, last, options.threads); };
  stages.Done("read", fmt::format("{} swaths, {} pings{}", survey.swaths.size(), survey.NumPings(),
                                  r.fixes.files.empty() ? "" : fmt::format(", {} position fixes", r.fixes.fixes.size())));

  stages.Progress("canonical images, keypoints, matching", 0.1);
  // Without keep_features, the mask is released as soon as the swath's
  // keypoints are detected (the mosaics draw turn pings with mask_with_turns; `mask` stays only
  // for mosaics that leave turns out).
  const bool mosaics_use_mask = options.mosaics && options.mosaic.turns == mosaic::TurnPings::kExclude;
  auto release_mask = [mosaics_use_mask](image::CanonicalSwath& c) {
    if (!mosaics_use_mask) c.mask.release();
  };
  const bool drop_after_detection = !options.mosaics && !request.keep_canonical;  // nothing draws them
  std::function<void(int, image::CanonicalSwath&)> detected = [&](int s, image::CanonicalSwath& c) {
    if (!request.keep_features) release_mask(c);
    if (scratch) scratch->Put(s, c);
    if (scratch || drop_after_detection) c = {};
  };
  if (options.loop_closures) {
    r.match = request.keep_waterfalls ? MatchSwaths(survey, r.dr, options)
                                      : MatchSwathsReleasingWaterfalls(survey_owned.get(), r.dr, options, detected, group,
                                                                       group_needed);
  } else if (options.mosaics && scratch) {  // the canonical images only, for the mosaics, one by one to disk
    const BathymetryGrid* bathymetry = survey.bathymetry ? &*survey.bathymetry : nullptr;
    image::CanonicalOptions canonical_options = options.matching.canonical;
    canonical_options.threads = options.threads;
    for (size_t s = 0; s < survey.swaths.size(); ++s) {
      if (group_needed) group_needed(static_cast<int>(s), static_cast<int>(s) + 1);
      const image::SwathGeoreference geo =
          image::MakeCanonicalGeoreference(r.dr[s], survey.sonar, canonical_options, bathymetry);
      image::CanonicalSwath c = image::MakeCanonical(survey.swaths[s], survey.sonar, geo, canonical_options);
      survey_owned->swaths[s].waterfall.release();
      detected(static_cast<int>(s), c);
    }
  } else if (options.mosaics) {  // the canonical images only, for the mosaics
    r.match.matched.canonical = CanonicalImages(survey, r.dr, options.matching.canonical);
  }
  if (scratch) r.canonical_on_disk_mib = scratch->bytes_written() / (1024.0 * 1024.0);
  if (!request.keep_features) {  // the matches are taken: keypoints and descriptors are not needed again
    r.match.matched.features = {};
    r.match.matched.pairs = {};
    for (image::CanonicalSwath& c : r.match.matched.canonical) release_mask(c);  // (if not yet)
    ReturnFreedMemory();
  }
  if (!options.mosaics && !request.keep_canonical) {  // nothing draws them
    r.match.matched.canonical = {};
    ReturnFreedMemory();
  }
  const std::string on_disk =
      scratch ? fmt::format(", canonical images held on disk ({:.0f} MiB)", r.canonical_on_disk_mib) : "";
  stages.Done("match", !options.loop_closures
                           ? "skipped (--no-loop-closures)" + on_disk
                           : fmt::format("{} overlapping pairs, {} {}{}", r.match.matched.overlapping_pairs.size(),
                                         r.match.matches.size(), options.oracle ? "oracle correspondences" : "matches",
                                         on_disk),
              {{"canonical images", r.match.matched.canonical_s},
               {"keypoints", r.match.matched.features_s},
               {"matching", r.match.matched.matching_s}});

  // The DR mosaic needs nothing of the back end: with two or more threads it is drawn and its
  // files written on one more thread while the relative poses, the pose graph and the SLAM
  // mosaic keep the others (those stages leave a core idle for about a third of their time). Its
  // swaths stay in memory until the SLAM mosaic has drawn them; `dr_drawn` says when this one
  // has (and `dr_stage` is complete: the files only read it).
  const int workers = options.threads > 0 ? options.threads : HardwareThreads();
  auto dr_stage = std::make_shared<MosaicStage>();
  std::promise<void> dr_drawn_promise;
  std::shared_future<void> dr_drawn = dr_drawn_promise.get_future().share();
  std::future<double> dr_files;  // the DR mosaic's files' wall time, s
  // With the canonical images on disk (a large survey) and the mosaics not kept, each mosaic is
  // drawn band by band from there and its files written as it goes (its memory is one band's,
  // not the survey's): the DR mosaic alongside, the SLAM mosaic when it is done.
  const bool streamed = scratch && folder && !request.keep_mosaics;
  const bool dr_from_memory = !scratch && !r.match.matched.canonical.empty();
  const bool dr_from_disk = streamed;
  if (options.mosaics && workers > 1 && (dr_from_memory || dr_from_disk)) {
    dr_files = std::async(std::launch::async, [&, dr_stage, promise = std::move(dr_drawn_promise)]() mutable {
      try {
        mosaic::MosaicOptions one = options.mosaic;
        one.threads = 1;
        std::function<void(int)> cancel_point = [&](int) {
          if (callbacks.cancel_requested && callbacks.cancel_requested()) throw Cancelled();
        };
        if (streamed) {
          *dr_stage = StreamMosaic((folder->staging() / "mosaic_dr").string(), survey, r.dr, scratch->Source(),
                                   options.matching.canonical, one, TiffWith(options.geotiff, 1),
                                   [&](int, int) { cancel_point(0); });
        } else {
          const mosaic::SwathSource source = mosaic::InMemory(r.match.matched.canonical, one.turns);
          *dr_stage = std::move(BuildMosaics(survey, {&r.dr}, source, options.matching.canonical, one, cancel_point)[0]);
        }
      } catch (...) {
        promise.set_value();
        throw;
      }
      promise.set_value();
      if (!folder || streamed) return 0.0;  // (streamed: the files are in draw_s)
      const auto files_start = std::chrono::steady_clock::now();
      mosaic::WriteMosaicFiles((folder->staging() / "mosaic_dr").string(), *dr_stage->mosaic, survey,
                               TiffWith(options.geotiff, 1));
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - files_start).count();
    });
  }
  // With the DR mosaic drawn alongside from memory, the run's files and the SLAM mosaic's are
  // written last, together, the longest first (the two GeoTIFF/GeoPackage writers are
  // single-threaded: this way one does not finish alone). From disk the run files come first, as
  // without: they keep a core busy while the DR mosaic finishes.
  const bool files_in_one_pool = folder && dr_files.valid() && !scratch;

  stages.Progress("relative poses", 0.4);
  r.closures = EstimateClosures(r.match.matches, r.dr, survey.sonar, options.relative);
  const slam::ClosureReport& cr = r.closures.report;
  stages.Done("relative poses",
              fmt::format("{} problems, {} loop closures accepted ({} not converged, {} without covariance, {} too "
                          "uncertain, {} inconsistent with the DR, {} with their pair, {} not reducing the "
                          "disagreement)",
                          cr.problems, cr.accepted, cr.not_converged, cr.no_covariance, cr.too_uncertain,
                          cr.inconsistent_with_dr, cr.inconsistent_with_pair, cr.disagreement_not_reduced));

  stages.Progress("pose graph", 0.6);
  r.graph = SolveGraph(r.dr, &r.closures, r.fixes.fixes, options.graph);
  ReturnFreedMemory();  // the solver's problem and factorisation (campaign: ~430 MiB stayed in the heap)
  if (r.graph.report.solves == 0) {  // nothing in the graph: the trajectory is the DR's
    r.graph.why_unchanged = !options.loop_closures                       ? "--no-loop-closures"
                            : r.match.matched.overlapping_pairs.empty() ? "no overlapping swath pairs, so no loop closures"
                            : r.match.matches.empty()                   ? "no matches between the overlapping swaths"
                                                                        : "no relative pose passed the acceptance tests";
    if (!r.fixes.fixes.empty()) r.graph.why_unchanged += ", and no position fix inside the survey's time span";
  }
  {
    const std::vector<double>& solve_s = r.graph.report.solve_s;
    const auto incremental_end = solve_s.begin() + std::min<size_t>(r.graph.report.incremental_solves, solve_s.size());
    stages.Done("pose graph", GraphSummary(r.graph),
                {{"incremental solves", std::accumulate(solve_s.begin(), incremental_end, 0.0)},
                 {"final solves", std::accumulate(incremental_end, solve_s.end(), 0.0)}});
  }
  {  // Fixes the graph could not use.
    std::map<slam::FixOutcome, int> count;
    for (const slam::FixOutcome o : r.graph.report.fix_outcomes) ++count[o];
    if (count[slam::FixOutcome::kOutsideSpan] > 0)
      r.notes.push_back(fmt::format("{} of {} position fixes are outside the survey's time span ({} .. {} s) and were "
                                    "ignored",
                                    count[slam::FixOutcome::kOutsideSpan], r.fixes.fixes.size(),
                                    io::FormatCsvNumber(survey.swaths.front().nav.front().time_s),
                                    io::FormatCsvNumber(survey.swaths.back().nav.back().time_s)));
    if (count[slam::FixOutcome::kInGap] > 0)
      r.notes.push_back(fmt::format("{} position fixes fall between pings more than {} s apart (turns cut out of the "
                                    "survey) and were ignored",
                                    count[slam::FixOutcome::kInGap], io::FormatCsvNumber(options.graph.max_fix_gap_s)));
  }
  // The correction carried through the turns to every recorded ping.
  try {
    r.every_ping = slam::CorrectedNavigationForEveryPing(r.recorded_every_ping, r.graph.corrected);
  } catch (const std::invalid_argument& e) {
    r.notes.push_back(std::string("trajectory_slam_all.csv not written: ") + e.what());
  }
  if (survey.truth) {
    r.ate_dr = slam::AbsoluteTrajectoryError(r.dr, survey.truth->trajectory);
    r.ate_slam = slam::AbsoluteTrajectoryError(r.graph.corrected, survey.truth->trajectory);
  }

  // With the files in one pool, the run's files (largest first) are written by this thread while
  // it would otherwise wait for the DR mosaic to be drawn (`paper`: ~0.2 s with a core idle); the
  // rest go into the pool below.
  std::vector<RunFileTask> run_files;
  size_t run_files_early = 0;  // of run_files' reverse order (the largest first), written already
  double run_files_early_s = 0.0;
  if (files_in_one_pool) run_files = RunFileTasks(r);
  if (folder && !files_in_one_pool) {
    stages.Progress("writing", 0.75);
    r.files_written = WriteRunFiles(r, folder->staging());
    stages.Done("write", fmt::format("{} files", r.files_written.size()));
  }
  if (options.mosaics) {
    stages.Progress("mosaics", 0.8);
    const char* const bases[] = {"mosaic_dr", "mosaic_slam"};
    const std::vector<const std::vector<Trajectory>*> along = {&r.dr, &r.graph.corrected};
    std::vector<MosaicStage> m(2);
    double files_s = 0.0;
    auto since = [](std::chrono::steady_clock::time_point t) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
    };
    double draw_alongside_s = 0.0;  // the DR mosaic's, on its own thread
    // A streamed mosaic's progress: its share of the stage as its bands are drawn.
    auto band_progress = [&](int k) {
      return [&, k](int rows_done, int rows) {
        stages.Progress("mosaics", 0.8 + 0.1 * (k + static_cast<double>(rows_done) / std::max(rows, 1)) / 2.0);
      };
    };
    // Removing the scratch files frees their page cache (on `campaign`, 1.2 GB: ~1 s of the main
    // thread at the end of the run, 21 files of ~50 ms): on a thread of its own as soon as the last
    // mosaic has read them, while that mosaic's files are written (with --threads 1, below).
    std::future<void> scratch_removed;
    auto remove_scratch_meanwhile = [&] {
      if (options.threads != 1)
        scratch_removed = std::async(std::launch::async, [held = std::move(scratch)]() mutable { held.reset(); });
    };
    if (streamed && dr_files.valid()) {  // the DR mosaic streamed alongside; it may not be done
      dr_drawn.wait();
      m[1] = StreamMosaic((folder->staging() / bases[1]).string(), survey, *along[1], scratch->Source(),
                          options.matching.canonical, options.mosaic, TiffWith(options.geotiff, options.threads),
                          band_progress(1));
      remove_scratch_meanwhile();
      dr_files.get();  // rethrows its error
      m[0] = std::move(*dr_stage);
      draw_alongside_s = m[0].draw_s;
      ReturnFreedMemory();
    } else if (streamed) {  // one after the other (one thread)
      double draw_s = 0.0;
      for (int k = 0; k < 2; ++k) {
        m[k] = StreamMosaic((folder->staging() / bases[k]).string(), survey, *along[k], scratch->Source(),
                            options.matching.canonical, options.mosaic, TiffWith(options.geotiff, options.threads),
                            band_progress(k));
        if (k == 1) remove_scratch_meanwhile();
        draw_s += m[k].draw_s;
      }
      for (MosaicStage& stage : m) stage.draw_s = draw_s;
    } else if (dr_files.valid()) {  // the DR mosaic drawn alongside: the SLAM one now (files below)
      const auto early_start = std::chrono::steady_clock::now();
      while (run_files_early < run_files.size() &&
             dr_drawn.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
        const RunFileTask& file = run_files[run_files.size() - 1 - run_files_early];
        file.write(folder->staging() / file.name);
        ++run_files_early;
      }
      run_files_early_s = since(early_start);
      dr_drawn.wait();
      m[1] = std::move(BuildMosaics(survey, {along[1]}, r.match.matched.canonical, options.matching.canonical,
                                    options.mosaic, request.keep_canonical ? nullptr : &r.match.matched.canonical)[0]);
      if (!folder) {
        dr_files.get();  // rethrows the DR mosaic's error
        m[0] = std::move(*dr_stage);
      } else {  // the DR mosaic's numbers now (its files still read it)
        m[0].draw_s = dr_stage->draw_s;
        m[0].consistency_s = dr_stage->consistency_s;
        m[0].mean_ncc = dr_stage->mean_ncc;
        m[0].pairs = dr_stage->pairs;
        m[0].per_pair = dr_stage->per_pair;
      }
      draw_alongside_s = m[0].draw_s;
    } else {
      m = scratch ? BuildMosaics(survey, along, scratch->Source(), options.matching.canonical, options.mosaic)
                  : BuildMosaics(survey, along, r.match.matched.canonical, options.matching.canonical, options.mosaic,
                                 request.keep_canonical ? nullptr : &r.match.matched.canonical);
      const auto files_start = std::chrono::steady_clock::now();
      if (folder) {  // the two mosaics' files are independent: one thread each
        ParallelFor(0, 2, [&](int k) {
          mosaic::WriteMosaicFiles((folder->staging() / bases[k]).string(), *m[k].mosaic, survey,
                                   TiffWith(options.geotiff, 1));
        }, options.threads);
        if (!request.keep_mosaics)
          for (MosaicStage& stage : m) stage.mosaic.reset();
      }
      files_s = since(files_start);
    }
    scratch.reset();  // the files are removed (if not on their thread)
    if (scratch_removed.valid()) scratch_removed.get();
    if (folder && !files_in_one_pool)
      for (const char* base : bases)
        for (const char* suffix : {".tif", "_coverage.tif", ".png", "_coverage.png"})
          r.files_written.push_back(std::string(base) + suffix);
    r.mosaic_dr = std::move(m[0]);
    r.mosaic_slam = std::move(m[1]);
    std::vector<std::pair<std::string, double>> parts;
    // (Streamed, a mosaic's files are written as it is drawn: no part of their own.)
    if (draw_alongside_s > 0.0) {
      parts = {{streamed ? "DR mosaic drawn and written alongside the back end" : "DR mosaic drawn alongside the back end",
                draw_alongside_s},
               {streamed ? "SLAM mosaic drawn and written" : "SLAM mosaic drawn", r.mosaic_slam->draw_s}};
      if (run_files_early > 0) parts.emplace_back("run files written meanwhile", run_files_early_s);
      if (!files_in_one_pool && !streamed) parts.emplace_back("files", files_s);
    } else {
      parts = {{streamed ? "drawn and written" : "draw", r.mosaic_dr->draw_s},
               {"consistency", r.mosaic_dr->consistency_s + r.mosaic_slam->consistency_s}};
      if (!streamed) parts.emplace_back("files", files_s);
    }
    stages.Done("mosaics",
                fmt::format("consistency DR {:.3f} -> SLAM {:.3f}", r.mosaic_dr->mean_ncc, r.mosaic_slam->mean_ncc),
                std::move(parts));
  }
  if (files_in_one_pool) {
    stages.Progress("writing", 0.9);
    // The longest first, whichever thread is free taking the next: the SLAM mosaic's GeoTIFF, the
    // largest run file not written yet (the GeoPackage, ~0.3 s, when the DR mosaic's wait was too
    // short for it), the mosaic's PNG overview, the other run files largest first, the coverage files.
    const std::vector<mosaic::MosaicFileTask> slam_files = mosaic::MosaicFileTasks(
        (folder->staging() / "mosaic_slam").string(), *r.mosaic_slam->mosaic, survey, TiffWith(options.geotiff, 1));
    std::vector<std::function<void()>> pool = {slam_files[0].write};
    for (auto it = run_files.rbegin() + static_cast<std::ptrdiff_t>(run_files_early); it != run_files.rend(); ++it)
      pool.push_back([&, it] { it->write(folder->staging() / it->name); });
    pool.insert(pool.begin() + static_cast<std::ptrdiff_t>(std::min<size_t>(2, pool.size())), slam_files[1].write);
    for (size_t k = 2; k < slam_files.size(); ++k) pool.push_back(slam_files[k].write);
    ParallelFor(0, static_cast<int>(pool.size()), [&](int k) { pool[k](); }, options.threads);
    const double dr_files_s = dr_files.get();  // rethrows the DR mosaic's error
    if (!request.keep_mosaics) r.mosaic_slam->mosaic.reset();
    r.mosaic_dr = std::move(*dr_stage);
    if (!request.keep_mosaics) r.mosaic_dr->mosaic.reset();
    for (const RunFileTask& file : run_files) r.files_written.push_back(file.name);
    for (const char* base : {"mosaic_dr", "mosaic_slam"})
      for (const char* suffix : {".tif", "_coverage.tif", ".png", "_coverage.png"})
        r.files_written.push_back(std::string(base) + suffix);
    // (How many of the run's files the DR mosaic's wait took depends on timing: not in the
    // summary, which is the same for the same input, only in the parts' seconds.)
    stages.Done("write",
                fmt::format("{} files (the run's, the largest first while the DR mosaic was still being drawn, and "
                            "the SLAM mosaic's; the DR mosaic's alongside the back end)",
                            r.files_written.size()),
                {{"DR mosaic's files", dr_files_s}});
  }
  r.stages = stages.Take();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.peak_rss_mib = PeakRssMib();
  if (folder) {
    io::WriteFileAtomically(folder->staging() / "run.json", RunJson(r).dump(2) + "\n");
    r.files_written.push_back("run.json");
    folder->Commit();
    r.out = request.out;
  }
  return r;
}

}  // namespace sss::pipeline
