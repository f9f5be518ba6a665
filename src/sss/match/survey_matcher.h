#pragma once
// Data association for a whole survey: canonical images and features per swath, then every
// overlapping pair matched. The front half of the pipeline, shared by `sss-slam match` and later
// `sss-slam run`.

#include <functional>
#include <string>
#include <vector>

#include "sss/core/survey.h"
#include "sss/image/canonical.h"
#include "sss/image/footprint.h"
#include "sss/match/features.h"
#include "sss/match/matcher.h"

namespace sss::match {

struct SurveyMatchOptions {
  image::CanonicalOptions canonical;
  // Which pairs overlap; max_ground_range_m 0 = out to the outer range mask (the usable swath).
  image::FootprintOptions footprint;
  FeatureOptions features;
  MatchOptions matching;
  int threads = 0;  // 0 = all cores
  // false: each swath's keypoints and descriptors are let go as soon as every pair it is in is
  // matched (SurveyMatches::features then empty), and the swaths are detected in an order that
  // brings each swath's partners soon after it (so that a survey's keypoints are held for the
  // overlap being matched, not for the survey; the matches are the same in any order).
  bool keep_features = true;

  std::string Check() const;
};

struct SurveyMatches {
  std::vector<image::SwathGeoreference> georeferences;  // along the given trajectories
  std::vector<image::CanonicalSwath> canonical;
  std::vector<SwathFeatures> features;
  std::vector<image::SwathOverlap> overlapping_pairs;
  std::vector<PairMatches> pairs;        // one per overlapping pair
  std::vector<PixelMatch> pixel_matches;  // all pairs, in raw waterfall coordinates
  // Time per part, s: canonical_s wall (made all at once) or summed over the workers (one swath
  // per task, see MatchSurveyInGroups); features_s and matching_s summed over the workers (tasks).
  double canonical_s = 0.0, features_s = 0.0, matching_s = 0.0;
};

SurveyMatches MatchSurvey(const Survey& survey, const std::vector<Trajectory>& trajectories,
                          const SurveyMatchOptions& options);

// The geo-references and canonical images of every swath along `trajectories` (with
// options.canonical on options.threads), in swath order; `swath_done(s)`, when given, is called
// as soon as swath s's image is made (its waterfall is not read again, so it may be released).
struct CanonicalSwaths {
  std::vector<image::SwathGeoreference> georeferences;
  std::vector<image::CanonicalSwath> canonical;
  double seconds = 0.0;  // wall time
};
CanonicalSwaths MakeCanonicalSwaths(const Survey& survey, const std::vector<Trajectory>& trajectories,
                                    const SurveyMatchOptions& options,
                                    const std::function<void(int swath)>& swath_done = {});

// The same from canonical images made already (along `trajectories`, with options.canonical),
// which it keeps in the result: the survey's waterfalls are not read (the caller may have
// released them). canonical_s is 0. `detected`, when given, is called once per swath, on a worker
// thread, as soon as its keypoints are detected: the matching does not read that swath's mask
// again, so the callback may release them.
SurveyMatches MatchCanonicalSwaths(
    std::vector<image::SwathGeoreference> georeferences, std::vector<image::CanonicalSwath> canonical,
    const std::vector<Trajectory>& trajectories, const SurveyMatchOptions& options,
    const std::function<void(int swath, image::CanonicalSwath& canonical)>& detected = {});

// The same as MakeCanonicalSwaths then MatchCanonicalSwaths, holding at most `group` swaths
// between their waterfall and their keypoints at a time. With 0 (or `group` >= the swaths) the
// canonical images are made first, each on every core; with 0 < `group` < swaths each swath's
// waterfall, canonical image, keypoints and `detected` are one task on one core, started in
// swath order while fewer than `group` are in flight, so a caller that moves the canonical
// images away in `detected` (e.g. to disk) holds `group` of them at most. Either way the
// keypoints are one task per swath and each pair is matched as soon as both its swaths'
// keypoints are: no core waits for the slowest swath. `group_needed(first, last)`, when given, is
// called before swaths [first, last) are made (e.g. to read their waterfalls; all at once in the
// first form, one swath at a time on a worker thread in the second); `swath_done` as in
// MakeCanonicalSwaths; `detected` on a worker thread. The result does not depend on `group` or
// the threads.
SurveyMatches MatchSurveyInGroups(const Survey& survey, const std::vector<Trajectory>& trajectories,
                                  const SurveyMatchOptions& options, int group,
                                  const std::function<void(int first, int last)>& group_needed = {},
                                  const std::function<void(int swath)>& swath_done = {},
                                  const std::function<void(int swath, image::CanonicalSwath& canonical)>& detected = {});

}  // namespace sss::match
