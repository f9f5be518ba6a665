#pragma once
// The whole run as a library call: a survey (folder, XTF or JSF) and optional position fixes in,
// canonical images, matches, loop closures, the corrected trajectory and the DR and SLAM mosaics
// out — the job of `sss-slam run`, which is a thin shell over Run(). Each stage is also a
// function of its own with a typed result, for front ends that run single stages.
//
// Stages: read -> match (canonical images, keypoints, matches) -> relative poses (loop
// closures) -> pose graph -> mosaics. With RunRequest::out set, Run() writes the run folder
// (docs/formats.md) through a temporary sibling folder renamed at the end, so a run killed
// half-way leaves no folder that looks complete.

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sss/core/position_fix.h"
#include "sss/core/survey.h"
#include "sss/image/canonical.h"
#include "sss/input/survey_source.h"
#include "sss/io/geotiff.h"
#include "sss/match/survey_matcher.h"
#include "sss/mosaic/mosaic.h"
#include "sss/slam/correction_through_gaps.h"
#include "sss/slam/loop_closure.h"
#include "sss/slam/pose_graph.h"
#include "sss/slam/relative_pose.h"
#include "sss/slam/trajectory_error.h"

namespace sss::pipeline {

// The front end's seabed model: "flat" (depth + altitude per ping) or "bathymetry" (the
// survey's grid, ray casting).
struct FrontEndOptions {
  std::string seabed = "flat";
  image::CanonicalOptions canonical;
};

// Canonical options with the seabed model resolved against the survey (bathymetry needs a grid).
// Throws sss::InputError when the survey cannot provide it or the options are invalid.
image::CanonicalOptions ResolveCanonicalOptions(const FrontEndOptions& options, const Survey& survey);

struct RunOptions {
  FrontEndOptions front_end;
  match::SurveyMatchOptions matching;  // its `canonical` is set from front_end against the survey
  slam::RelativePoseOptions relative;
  slam::PoseGraphOptions graph;
  mosaic::MosaicOptions mosaic;
  io::GeoTiffOptions geotiff;  // the mosaics' GeoTIFFs (its `threads` is set per file from `threads`)
  bool oracle = false;         // the survey's truth/correspondences.csv instead of detected matches
  bool loop_closures = true;   // false: no matching, the graph holds odometry and fixes only
  bool mosaics = true;         // build (and write) the DR and SLAM mosaics
  int threads = 0;             // worker threads of every stage, 0 = all cores
  // When the canonical images of all swaths would take more than this, they are made and matched
  // `threads` swaths at a time (a survey folder's waterfalls read group by group) and held on disk
  // until the mosaics draw them (CanonicalScratch), MiB; 0 = always. Not with
  // RunRequest::keep_canonical or keep_waterfalls (then everything stays in memory). The mosaics
  // are then drawn band by band and written as they go (mosaic::StreamMosaicFiles; bands of
  // mosaic.band_memory_mib), unless RunRequest::keep_mosaics.
  double canonical_memory_mib = 1024.0;

  // "" when valid, else what is wrong (one line).
  std::string Check() const;
};

struct RunRequest {
  input::SurveySource source;          // survey folder, XTF or JSF; trajectory choice
  std::vector<std::string> fix_files;  // position-fix CSVs; none = the survey folder's fixes.csv if any
  bool folder_fixes = true;            // false: ignore the survey folder's fixes.csv
  RunOptions options;
  std::string out;                     // run folder to write; "" = keep the results in memory only
  bool keep_mosaics = false;           // with `out`: also keep the mosaics in RunResult (memory)
  // Keep the keypoints, descriptors and per-pair match details (MatchStage::matched.features and
  // .pairs), and the canonical images' 8-bit image and matching mask (also released when the
  // mosaics draw turn pings, which use mask_with_turns) after matching; by default they are
  // released once the matches are taken (memory).
  bool keep_features = false;
  // Keep the survey's waterfalls (and a bathymetry grid the flat-seabed run does not use) in
  // RunResult::survey; by default each swath's waterfall is released once its canonical image is
  // made, as nothing after reads it, and a flat-seabed run does not load the grid (memory).
  bool keep_waterfalls = false;
  // Keep the canonical images (MatchStage::matched.canonical) to the end; by default each swath's
  // is released once it is drawn into the mosaics (or after matching when there are none).
  bool keep_canonical = false;
};

// Progress and cancellation. All members may be empty.
struct RunCallbacks {
  std::function<void(const std::string& stage, double fraction)> progress;  // fraction of the run, 0..1
  std::function<void(const struct StageTiming&)> stage_done;
  std::function<bool()> cancel_requested;  // polled between stages; true = stop (throws Cancelled)
};

class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("the run was cancelled") {}
};

struct StageTiming {
  std::string name;
  double seconds = 0.0;       // wall time of the stage, s
  double cpu_s = 0.0;         // the process's user + system time during the stage, s (all threads)
  double peak_rss_mib = 0.0;  // the process's peak resident memory at its end, MiB
  std::string summary;        // one line
  std::vector<std::pair<std::string, double>> parts;  // its steps' wall times, s (match: canonical images, ...)
};

struct LoadedFixes {
  std::vector<std::string> files;
  std::vector<PositionFix> fixes;  // in the survey's world frame, time order
};

// The fixes of `files`, in the survey's world frame (a projected `crs` for easting/northing
// files). Bad files are sss::InputErrors naming the file and line.
LoadedFixes LoadFixes(const std::vector<std::string>& files, const Survey& survey, const std::string& crs);

// Stage results.
struct MatchStage {
  match::SurveyMatches matched;      // canonical images, overlapping pairs, matches (features: see RunRequest)
  std::vector<PixelMatch> matches;   // used by the relative poses (detected, or the oracle's)
};
struct ClosureStage {
  std::vector<slam::LoopClosure> problems;  // every relative-pose problem with its outcome
  std::vector<slam::LoopClosure> closures;  // the accepted ones (the graph's input)
  slam::ClosureReport report;               // counts by outcome (after the graph's test)
};
struct GraphStage {
  std::vector<Trajectory> corrected;  // the SLAM trajectory (= DR when nothing was solved)
  slam::PoseGraphReport report;
  std::string why_unchanged;          // non-empty when the graph had nothing to solve
};
struct MosaicStage {
  std::optional<mosaic::Mosaic> mosaic;  // kept when the request says so (or without `out`)
  double draw_s = 0.0, consistency_s = 0.0;  // wall time drawing all mosaics (the same for each), measuring this one
  double mean_ncc = 0.0;
  int pairs = 0;
  std::vector<mosaic::PairConsistency> per_pair;
};

// The canonical images along `dr` only (for mosaics without matching).
std::vector<image::CanonicalSwath> CanonicalImages(const Survey& survey, const std::vector<Trajectory>& dr,
                                                   const image::CanonicalOptions& options);
MatchStage MatchSwaths(const Survey& survey, const std::vector<Trajectory>& dr, const RunOptions& options);
// The same, releasing each swath's waterfall once its canonical image is made (and the
// bathymetry grid when the canonical images assume a flat seabed); `detected` as in
// match::MatchCanonicalSwaths (e.g. to release the images keypoints were detected on).
// `group`: swaths whose canonical images are made and detected at a time (0 = all), and
// `group_needed` (e.g. ReadWaterfalls) called before each group: see match::MatchSurveyInGroups.
MatchStage MatchSwathsReleasingWaterfalls(
    Survey* survey, const std::vector<Trajectory>& dr, const RunOptions& options,
    const std::function<void(int swath, image::CanonicalSwath& canonical)>& detected = {}, int group = 0,
    const std::function<void(int first, int last)>& group_needed = {});
// Reads the waterfalls of swaths [first, last) of a survey LoadSurvey read with defer_waterfalls
// (input::LoadWaterfall), `threads` at a time; of several bad files, the first swath's InputError.
void ReadWaterfalls(const input::SurveySource& source, Survey* survey, int first, int last, int threads);
ClosureStage EstimateClosures(const std::vector<PixelMatch>& matches, const std::vector<Trajectory>& dr,
                              const SonarDescription& sonar, const slam::RelativePoseOptions& options);
// Marks the closures the graph's test rejects on `closures` (problems and report).
GraphStage SolveGraph(const std::vector<Trajectory>& dr, ClosureStage* closures, const std::vector<PositionFix>& fixes,
                      const slam::PoseGraphOptions& options);
// The mosaic of the canonical images (made along DR: their ground-range pixels are relative to
// the sensor, so only the geo-referencing follows `trajectories`) and its seams' consistency.
MosaicStage BuildMosaic(const Survey& survey, const std::vector<Trajectory>& trajectories,
                        const std::vector<image::CanonicalSwath>& canonical,
                        const image::CanonicalOptions& canonical_options, const mosaic::MosaicOptions& options);
// The mosaics along several trajectories (e.g. DR and SLAM) in one pass over the canonical
// images (mosaic::BuildMosaics); each equals BuildMosaic's. `release`, when given, is
// `canonical` itself, writable: each swath's images are released once they are drawn.
std::vector<MosaicStage> BuildMosaics(const Survey& survey, const std::vector<const std::vector<Trajectory>*>& trajectories,
                                      const std::vector<image::CanonicalSwath>& canonical,
                                      const image::CanonicalOptions& canonical_options,
                                      const mosaic::MosaicOptions& options,
                                      std::vector<image::CanonicalSwath>* release = nullptr);
// The same from swaths that need not be in memory together (e.g. CanonicalScratch::Source()).
std::vector<MosaicStage> BuildMosaics(const Survey& survey, const std::vector<const std::vector<Trajectory>*>& trajectories,
                                      const mosaic::SwathSource& swaths,
                                      const image::CanonicalOptions& canonical_options,
                                      const mosaic::MosaicOptions& options,
                                      const std::function<void(int swath)>& swath_drawn = {});

struct RunResult {
  std::shared_ptr<const Survey> survey;
  std::string input, trajectory_label;  // the request's input, and "dead reckoning", "truth" or a CSV
  RunOptions options;                   // as used (canonical options resolved)
  std::vector<Trajectory> dr;
  LoadedFixes fixes;
  MatchStage match;
  ClosureStage closures;
  GraphStage graph;
  std::optional<MosaicStage> mosaic_dr, mosaic_slam;
  double canonical_on_disk_mib = 0.0;  // canonical images held on disk (RunOptions::canonical_memory_mib), MiB
  std::optional<slam::TrajectoryError> ate_dr, ate_slam;  // when the survey has truth
  Trajectory recorded_every_ping;           // the recorded navigation of every ping (turns too), time order
  std::optional<slam::EveryPingNavigation> every_ping;  // its correction (trajectory_slam_all.csv)
  std::vector<std::string> notes;                        // conversion notes, fixes ignored
  std::vector<StageTiming> stages;
  double seconds = 0.0, peak_rss_mib = 0.0;  // whole run
  std::string out;                           // the folder written, "" = none
  std::vector<std::string> files_written;    // in `out`

  const std::vector<Trajectory>& corrected() const { return graph.corrected; }
};

// Every stage, from reading the survey to the mosaics; writes the run folder when request.out is
// set. Errors: sss::InputError for bad input (named file, line or option), Cancelled.
RunResult Run(const RunRequest& request, const RunCallbacks& callbacks = {});

// The process's peak resident memory, MiB.
double PeakRssMib();
// Hands memory freed by released stage data back to the system (glibc keeps freed blocks below
// its mmap threshold in the heap); a no-op elsewhere.
void ReturnFreedMemory();

}  // namespace sss::pipeline
