// sss-slam match INPUT --out DIR: detect keypoints on every swath and match every overlapping
// pair; writes matches.csv, a picture per pair, and (simulated surveys) the match quality.

#include <chrono>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "commands.h"
#include "front_end_args.h"
#include "progress.h"
#include "survey_input.h"
#include "sss/io/image_file.h"
#include "sss/core/error.h"
#include "sss/io/atomic_file.h"
#include "sss/io/csv.h"
#include "sss/io/matches_csv.h"
#include "sss/match/evaluate.h"
#include "sss/match/survey_matcher.h"

namespace sss::app {
namespace {

namespace fs = std::filesystem;

struct MatchArgs {
  SurveyInputArgs input;
  FrontEndArgs front_end;
  match::SurveyMatchOptions options;
  std::string sliding = "geo";
  bool fixed_radius = false;
  bool pictures = true;
  std::string out;
};

// The two canonical images side by side, a line between the pixels of every match.
cv::Mat MatchPicture(const image::CanonicalSwath& a, const image::CanonicalSwath& b, const match::PairMatches& pair,
                     const image::CanonicalOptions& options) {
  cv::Mat left, right, canvas;
  cv::cvtColor(image::Image8(a, options), left, cv::COLOR_GRAY2BGR);
  cv::cvtColor(image::Image8(b, options), right, cv::COLOR_GRAY2BGR);
  const int rows = std::max(left.rows, right.rows);
  cv::copyMakeBorder(left, left, 0, rows - left.rows, 0, 20, cv::BORDER_CONSTANT);
  cv::copyMakeBorder(right, right, 0, rows - right.rows, 0, 0, cv::BORDER_CONSTANT);
  cv::hconcat(left, right, canvas);
  const int shift = left.cols;
  for (const match::KeypointMatch& m : pair.matches) {
    const cv::Point pa(static_cast<int>(m.column_a), static_cast<int>(m.ping_a));
    const cv::Point pb(static_cast<int>(m.column_b) + shift, static_cast<int>(m.ping_b));
    cv::line(canvas, pa, pb, cv::Scalar(60, 220, 60), 1, cv::LINE_AA);
    cv::circle(canvas, pa, 4, cv::Scalar(40, 40, 230), 1, cv::LINE_AA);
    cv::circle(canvas, pb, 4, cv::Scalar(40, 40, 230), 1, cv::LINE_AA);
  }
  // Keep pictures a reasonable size.
  const double scale = std::min(1.0, 2400.0 / canvas.cols);
  if (scale < 1.0) cv::resize(canvas, canvas, cv::Size(), scale, scale, cv::INTER_AREA);
  return canvas;
}

int RunMatch(MatchArgs args) {
  const auto start = std::chrono::steady_clock::now();
  args.options.matching.sliding = args.sliding == "row" ? match::SlidingModel::kRowOffset : match::SlidingModel::kGeoOffset;
  if (args.fixed_radius) args.options.matching.search = match::SearchRadius::kFixed;
  Progress progress;
  progress.Update("reading", 0.0);
  std::vector<std::string> notes;
  const Survey survey = LoadSurveyInput(args.input, &notes);
  std::string label;
  const std::vector<Trajectory> trajectories = ChooseTrajectories(survey, args.input, &label);
  args.options.canonical = ResolveCanonicalOptions(args.front_end, survey);
  if (const std::string e = args.options.Check(); !e.empty()) throw InputError("", "", e);
  progress.Update("canonical images, features, matching", 0.1);
  const match::SurveyMatches result = match::MatchSurvey(survey, trajectories, args.options);

  progress.Update("writing", 0.9);
  io::CreateOutputFolder(args.out);
  io::WriteMatchesCsv(fs::path(args.out) / "matches.csv", result.pixel_matches);
  if (args.pictures) {
    io::CreateOutputFolder(fs::path(args.out) / "pairs");
    for (const match::PairMatches& pair : result.pairs)
      io::WriteImageFile((fs::path(args.out) / "pairs" / fmt::format("matches_{}_{}.jpg", pair.swath_a, pair.swath_b)).string(),
                     MatchPicture(result.canonical[pair.swath_a], result.canonical[pair.swath_b], pair, args.options.canonical));
  }
  std::vector<match::MatchQuality> quality;
  if (survey.truth && survey.bathymetry) {
    std::vector<std::pair<int, int>> pairs;
    for (const image::SwathOverlap& p : result.overlapping_pairs) pairs.emplace_back(p.swath_a, p.swath_b);
    quality = match::EvaluateMatches(result.pixel_matches, survey, pairs);
    io::CsvWriter w({"swath_a", "swath_b", "matches", "correct", "precision", "epe_u_median", "epe_v_median"});
    for (const match::MatchQuality& q : quality)
      w.Add(q.swath_a).Add(q.swath_b).Add(q.matches).Add(q.correct).Add(q.precision).Add(q.epe_u_median).Add(q.epe_v_median).EndRow();
    io::WriteFileAtomically(fs::path(args.out) / "match_quality.csv", w.text());
  }
  progress.Done();

  int keypoints = 0;
  for (const match::SwathFeatures& f : result.features) keypoints += static_cast<int>(f.keypoints.size());
  std::printf("match: %zu swaths, %d keypoints, %zu overlapping pairs, %zu matches (along %s)\n",
              survey.swaths.size(), keypoints, result.overlapping_pairs.size(), result.pixel_matches.size(),
              label.c_str());
  std::printf("  wrote %s/matches.csv%s%s\n", args.out.c_str(), args.pictures ? ", pairs/matches_A_B.jpg" : "",
              quality.empty() ? "" : ", match_quality.csv");
  for (const match::PairMatches& p : result.pairs)
    spdlog::debug("match {}-{}: coarse tentative {} / {}, coarse inliers {} / {}, guided inliers {} / {}, merged {}",
                  p.swath_a, p.swath_b, p.tentative_ab, p.tentative_ba, p.inliers_ab, p.inliers_ba, p.guided_ab,
                  p.guided_ba, p.matches.size());
  if (!quality.empty()) {
    std::printf("  %-6s %8s %8s %10s %12s %12s\n", "pair", "matches", "correct", "precision", "EPE u [ping]", "EPE v [bin]");
    int total = 0, correct = 0;
    for (const match::MatchQuality& q : quality) {
      std::printf("  %d-%-4d %8d %8d %9.1f%% %12.2f %12.2f\n", q.swath_a, q.swath_b, q.matches, q.correct,
                  100 * q.precision, q.epe_u_median, q.epe_v_median);
      total += q.matches;
      correct += q.correct;
    }
    std::printf("  all    %8d %8d %9.1f%%\n", total, correct, total ? 100.0 * correct / total : 0.0);
  } else {
    for (const match::PairMatches& p : result.pairs)
      std::printf("  %d-%d: %zu matches\n", p.swath_a, p.swath_b, p.matches.size());
  }
  PrintNotes(notes);
  std::printf("  time: %.1f s (canonical %.1f s; features %.1f s, matching %.1f s of the threads' time)\n",
              std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), result.canonical_s,
              result.features_s, result.matching_s);
  return 0;
}

}  // namespace

CommandRunner RegisterMatch(CLI::App& app) {
  auto args = std::make_shared<MatchArgs>();
  AddSurveyInputOptions(app, args->input);
  AddFrontEndOptions(app, args->front_end);
  match::FeatureOptions& f = args->options.features;
  match::MatchOptions& m = args->options.matching;
  app.add_option("--across", f.across_factor,
                 "canonical ground bins averaged into one matching-image column; default 0 = automatic (square pixels)")
      ->check(NonNegativeNumber());
  app.add_option("--smoothing", f.smoothing_sigma_px, "Gaussian sigma on the matching image, px; default 1")
      ->check(NonNegativeNumber());
  app.add_option("--cell", f.grid_cell_px, "FAST grid cell, matching-image px; default 16")->check(CLI::Range(4, 4096));
  app.add_option("--per-cell", f.per_cell, "corners kept per cell; default 4")->check(PositiveNumber());
  app.add_option("--fast-threshold", f.fast_threshold, "FAST threshold, grey levels; default 6")->check(CLI::Range(1, 255));
  app.add_option("--min-corner-ratio", f.min_corner_ratio,
                 "keypoints whose structure tensor eigenvalue ratio (smaller/larger) is below this are dropped as edges; 0 = keep all; default 0.1")
      ->check(Fraction());
  app.add_option("--size", f.keypoint_size_px, "SIFT keypoint size (the descriptor spans ~6x), px; default 4")
      ->check(PositiveNumber());
  app.add_option("--radius", m.radius_m, "geo search radius (floor of the DR-uncertainty radius), m; default 8")
      ->check(PositiveNumber());
  app.add_option("--drift", m.drift_fraction,
                 "DR error bound per metre travelled between the two pings (radius growth), 1; default 0.01")
      ->check(NonNegativeNumber());
  app.add_flag("--fixed-radius", args->fixed_radius, "use --radius alone (the paper's reference)");
  app.add_option("--ratio", m.ratio, "coarse stage best/second-best descriptor distance; default 0.8 (reference 0.35)")
      ->check(CLI::Range(0.01, 1.0));
  app.add_option("--max-distance", m.max_descriptor_distance, "absolute descriptor distance bound; default 350")
      ->check(PositiveNumber());
  app.add_option("--coarse-rank", m.coarse_max_rank,
                 "coarse stage uses keypoints of this rank in their cell or better (0 = strongest), -1 = all; default 1")
      ->check(CLI::Range(-1, 1000));
  app.add_option("--sliding", args->sliding, "sliding check model: geo (offset in metres, linear along the survey) or row (the reference: one ping offset); default geo")
      ->check(CLI::IsMember({"geo", "row"}));
  app.add_option("--threshold", m.geo_threshold_m, "geo sliding check inlier threshold, m; default 0.7")->check(PositiveNumber());
  app.add_option("--row-threshold", m.row_threshold, "row sliding check inlier threshold, pings; default 2.5")
      ->check(PositiveNumber());
  app.add_option("--min-inliers", m.min_inliers, "fewer coarse inliers: the pair yields no matches; default 8")
      ->check(CLI::Range(2, 1000000));
  app.add_flag("!--no-guided", m.guided, "skip the guided stage (coarse matches only)");
  app.add_option("--guided-radius", m.guided_radius_m, "guided stage search radius around the prediction, m; default 2")
      ->check(PositiveNumber());
  app.add_option("--guided-ratio", m.guided_ratio, "guided stage best/second-best descriptor distance; default 0.9")
      ->check(CLI::Range(0.01, 1.0));
  app.add_option("--min-overlap", args->options.footprint.min_overlap_fraction,
                 "pairs sharing at least this share of the smaller usable footprint (out to the outer mask) are matched; default 0.05")
      ->check(Fraction());
  app.add_option("--threads", args->options.threads, "worker threads, 0 = all cores; default 0")->check(NonNegativeNumber());
  app.add_flag("!--no-pictures", args->pictures, "do not write pairs/*.jpg");
  app.add_option("--out", args->out, "output folder")->required();
  return [args] {
    BoundLibraryThreads(args->options.threads);
    return RunMatch(*args);
  };
}

}  // namespace sss::app
