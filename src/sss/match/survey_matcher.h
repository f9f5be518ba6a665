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

  std::string Check() const;
};

struct SurveyMatches {
  std::vector<image::SwathGeoreference> georeferences;  // along the given trajectories
  std::vector<image::CanonicalSwath> canonical;
  std::vector<SwathFeatures> features;
  std::vector<image::SwathOverlap> overlapping_pairs;
  std::vector<PairMatches> pairs;        // one per overlapping pair
  std::vector<PixelMatch> pixel_matches;  // all pairs, in raw waterfall coordinates
  double canonical_s = 0.0, features_s = 0.0, matching_s = 0.0;  // wall time per stage, s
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

// The same as MakeCanonicalSwaths then MatchCanonicalSwaths, `group` swaths at a time (0 = all
// swaths in one group): each group's canonical images are made (one swath after another, each on
// every core), then its keypoints (one swath per core), and `detected` is called for each of its
// swaths before the next group is made, so a caller that moves the canonical images away there
// (e.g. to disk) holds one group's images at most. `group_needed(first, last)`, when given, is
// called before swaths [first, last) are made (e.g. to read their waterfalls); `swath_done` as in
// MakeCanonicalSwaths. The matches do not depend on `group`.
SurveyMatches MatchSurveyInGroups(const Survey& survey, const std::vector<Trajectory>& trajectories,
                                  const SurveyMatchOptions& options, int group,
                                  const std::function<void(int first, int last)>& group_needed = {},
                                  const std::function<void(int swath)>& swath_done = {},
                                  const std::function<void(int swath, image::CanonicalSwath& canonical)>& detected = {});

}  // namespace sss::match
