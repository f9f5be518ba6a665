// Matching benchmark: detection and matching of every overlapping swath pair (in-process, timed
// per stage, best of 3 runs), and the per-pair match quality against the simulator's truth
// (paper Table 2 and Fig. 11), for the presets and seeds given.
//
// Usage: bench_match SSS_SLAM_BINARY PRESET SEED [SEED...]

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>

#include "child_process.h"
#include "sss/io/survey_io.h"
#include "sss/match/evaluate.h"
#include "sss/match/survey_matcher.h"

namespace {

// Zhang et al. 2023, Table 2: annotated and detected correspondences on their 5-line survey.
struct PaperPair {
  int a, b, annotated, detected;
};
constexpr PaperPair kPaperTable2[] = {{0, 1, 413, 43}, {0, 2, 289, 25}, {0, 3, 274, 54}, {0, 4, 275, 23},
                                      {1, 2, 462, 49}, {1, 3, 337, 22}, {1, 4, 306, 24}, {2, 3, 391, 53},
                                      {2, 4, 340, 45}, {3, 4, 420, 38}};

const PaperPair* PaperRow(int a, int b) {
  for (const PaperPair& p : kPaperTable2)
    if (p.a == a && p.b == b) return &p;
  return nullptr;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: %s SSS_SLAM_BINARY PRESET SEED [SEED...]\n", argv[0]);
    return 2;
  }
  const std::string binary = argv[1], preset = argv[2];
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("sss-bench-match-" + std::to_string(getpid()));
  int failures = 0;
  for (int k = 3; k < argc; ++k) {
    const std::string seed = argv[k];
    const std::string survey_dir = (dir / ("survey-" + seed)).string();
    if (sss::bench::RunChild({binary, "simulate", "--preset", preset, "--seed", seed, "--no-previews", "--out",
                              survey_dir}).exit_code != 0) {
      std::fprintf(stderr, "simulate --preset %s --seed %s failed\n", preset.c_str(), seed.c_str());
      ++failures;
      continue;
    }
    const sss::Survey survey = sss::io::ReadSurvey(survey_dir);
    const std::vector<sss::Trajectory> dr = sss::LoggedNavigation(survey);
    const sss::match::SurveyMatchOptions options;
    sss::match::SurveyMatches best;
    double best_s = 1e30;
    for (int run = 0; run < 3; ++run) {
      sss::match::SurveyMatches m = sss::match::MatchSurvey(survey, dr, options);
      if (m.features_s + m.matching_s < best_s) {
        best_s = m.features_s + m.matching_s;
        best = std::move(m);
      }
    }
    std::vector<std::pair<int, int>> pairs;
    for (const sss::image::SwathOverlap& p : best.overlapping_pairs) pairs.emplace_back(p.swath_a, p.swath_b);
    const std::vector<sss::match::MatchQuality> quality = sss::match::EvaluateMatches(best.pixel_matches, survey, pairs);
    int keypoints = 0;
    for (const sss::match::SwathFeatures& f : best.features) keypoints += static_cast<int>(f.keypoints.size());

    std::printf("matching on '%s' seed %s: %zu swaths, %d keypoints, %zu overlapping pairs, DR (2 cores)\n",
                preset.c_str(), seed.c_str(), survey.swaths.size(), keypoints, best.overlapping_pairs.size());
    const bool paper = preset == "paper";
    std::printf("  %-5s %8s %8s %9s %9s %11s %10s%s\n", "pair", "oracle", "matches", "correct", "precision",
                "EPE u", "EPE v", paper ? "   paper: annotated detected" : "");
    std::vector<int> oracle_count(quality.size(), 0);
    for (const sss::Correspondence& c : survey.truth->correspondences)
      for (size_t q = 0; q < quality.size(); ++q)
        if (quality[q].swath_a == c.swath_a && quality[q].swath_b == c.swath_b) ++oracle_count[q];
    int total = 0, correct = 0, min_correct = 1 << 30;
    for (size_t q = 0; q < quality.size(); ++q) {
      const sss::match::MatchQuality& m = quality[q];
      std::printf("  %d-%-3d %8d %8d %9d %8.2f%% %6.2f pings %5.2f bins", m.swath_a, m.swath_b, oracle_count[q], m.matches,
                  m.correct, 100.0 * m.precision, m.epe_u_median, m.epe_v_median);
      if (const PaperPair* p = paper ? PaperRow(m.swath_a, m.swath_b) : nullptr)
        std::printf("   %15d %8d", p->annotated, p->detected);
      std::printf("\n");
      total += m.matches;
      correct += m.correct;
      min_correct = std::min(min_correct, m.correct);
    }
    std::printf("  all   %8s %8d %9d %8.2f%%   (fewest correct on a pair: %d)\n", "", total, correct,
                total ? 100.0 * correct / total : 0.0, quality.empty() ? 0 : min_correct);
    std::printf("  time, best of 3: features %.2f s + matching %.2f s = %.2f s of the threads' time (canonical images before: %.2f s)\n",
                best.features_s, best.matching_s, best.features_s + best.matching_s, best.canonical_s);
    std::printf("  (EPE: median end-point error against the true correspondent, in pings (u) and raw bins (v))\n\n");
  }
  fs::remove_all(dir);
  return failures == 0 ? 0 : 1;
}
