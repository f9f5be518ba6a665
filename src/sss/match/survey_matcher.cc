#include "sss/match/survey_matcher.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "sss/core/parallel.h"

namespace sss::match {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

double MeanHeading(const Trajectory& nav) {
  double s = 0.0, c = 0.0;
  for (const PingNav& p : nav) s += std::sin(p.rpy_rad.z()), c += std::cos(p.rpy_rad.z());
  return std::atan2(s, c);
}

}  // namespace

std::string SurveyMatchOptions::Check() const {
  if (std::string e = canonical.Check(); !e.empty()) return "canonical." + e;
  if (std::string e = footprint.Check(); !e.empty()) return "footprint." + e;
  if (std::string e = features.Check(); !e.empty()) return "features." + e;
  if (std::string e = matching.Check(); !e.empty()) return "matching." + e;
  return threads >= 0 ? "" : "threads: expected an integer >= 0";
}

CanonicalSwaths MakeCanonicalSwaths(const Survey& survey, const std::vector<Trajectory>& trajectories,
                                    const SurveyMatchOptions& o, const std::function<void(int swath)>& swath_done) {
  CanonicalSwaths out;
  const auto t = std::chrono::steady_clock::now();
  image::CanonicalOptions canonical_options = o.canonical;
  canonical_options.threads = o.threads;
  const BathymetryGrid* bathymetry = survey.bathymetry ? &*survey.bathymetry : nullptr;
  for (size_t s = 0; s < survey.swaths.size(); ++s) {
    out.georeferences.push_back(
        image::MakeCanonicalGeoreference(trajectories[s], survey.sonar, canonical_options, bathymetry));
    out.canonical.push_back(
        image::MakeCanonical(survey.swaths[s], survey.sonar, out.georeferences.back(), canonical_options));
    if (swath_done) swath_done(static_cast<int>(s));
  }
  out.seconds = SecondsSince(t);
  return out;
}

SurveyMatches MatchSurvey(const Survey& survey, const std::vector<Trajectory>& trajectories,
                          const SurveyMatchOptions& o) {
  return MatchSurveyInGroups(survey, trajectories, o, /*group=*/0);
}

namespace {

// The pairs of `out` (georeferences and features made) matched.
void MatchPairs(SurveyMatches& out, const std::vector<Trajectory>& trajectories, const SurveyMatchOptions& o) {
  const int n = static_cast<int>(out.georeferences.size());
  const auto t = std::chrono::steady_clock::now();
  // Pairs are matched where their *usable* footprints overlap: by default out to the outer
  // range mask, beyond which no keypoint is detected.
  image::FootprintOptions footprint = o.footprint;
  if (footprint.max_ground_range_m == 0.0 && n > 0) {
    const RangeAxis& axis = out.georeferences.front().ground_axis();
    footprint.max_ground_range_m = std::max(axis.bins_per_side - o.canonical.masks.outer_mask_bins, 1) * axis.bin_size_m;
  }
  std::vector<std::vector<Eigen::Vector2d>> footprints;
  for (const image::SwathGeoreference& g : out.georeferences) footprints.push_back(image::SwathFootprint(g, footprint));
  out.overlapping_pairs = image::MeasureOverlaps(footprints, footprint).Overlapping(footprint.min_overlap_fraction);
  const std::vector<std::vector<double>> distance = DistanceAlongSurvey(trajectories);
  std::vector<SwathForMatching> swaths(n);
  for (int s = 0; s < n; ++s) swaths[s] = {s, &out.features[s], &distance[s], MeanHeading(trajectories[s])};
  out.pairs.resize(out.overlapping_pairs.size());
  ParallelFor(0, static_cast<int>(out.overlapping_pairs.size()), [&](int k) {
    const image::SwathOverlap& p = out.overlapping_pairs[k];
    out.pairs[k] = MatchSwathPair(swaths[p.swath_a], swaths[p.swath_b], o.matching);
  }, o.threads);
  for (const PairMatches& pair : out.pairs)
    for (const KeypointMatch& m : pair.matches) {
      const image::SwathGeoreference& ga = out.georeferences[pair.swath_a];
      const image::SwathGeoreference& gb = out.georeferences[pair.swath_b];
      out.pixel_matches.push_back({pair.swath_a, m.ping_a, ga.RawColumnOfGroundPixel(m.ping_a, m.column_a),
                                   pair.swath_b, m.ping_b, gb.RawColumnOfGroundPixel(m.ping_b, m.column_b),
                                   m.descriptor_distance});
    }
  out.matching_s = SecondsSince(t);
}

// Keypoints of swaths [first, last) of `out`, one swath per core.
void DetectGroup(SurveyMatches& out, int first, int last, const SurveyMatchOptions& o,
                 const std::function<void(int swath, image::CanonicalSwath& canonical)>& detected) {
  const auto t = std::chrono::steady_clock::now();
  ParallelFor(first, last, [&](int s) {
    out.features[s] = DetectFeatures(out.canonical[s], out.georeferences[s], o.features);
    if (detected) detected(s, out.canonical[s]);
  }, o.threads);
  out.features_s += SecondsSince(t);
}

}  // namespace

SurveyMatches MatchCanonicalSwaths(std::vector<image::SwathGeoreference> georeferences,
                                   std::vector<image::CanonicalSwath> canonical,
                                   const std::vector<Trajectory>& trajectories, const SurveyMatchOptions& o,
                                   const std::function<void(int swath, image::CanonicalSwath& canonical)>& detected) {
  if (georeferences.size() != canonical.size() || canonical.size() != trajectories.size())
    throw std::invalid_argument("MatchCanonicalSwaths: one georeference, canonical image and trajectory per swath");
  SurveyMatches out;
  const int n = static_cast<int>(canonical.size());
  out.georeferences = std::move(georeferences);
  out.canonical = std::move(canonical);
  out.features.resize(n);
  DetectGroup(out, 0, n, o, detected);
  MatchPairs(out, trajectories, o);
  return out;
}

SurveyMatches MatchSurveyInGroups(const Survey& survey, const std::vector<Trajectory>& trajectories,
                                  const SurveyMatchOptions& o, int group,
                                  const std::function<void(int first, int last)>& group_needed,
                                  const std::function<void(int swath)>& swath_done,
                                  const std::function<void(int swath, image::CanonicalSwath& canonical)>& detected) {
  const int n = static_cast<int>(survey.swaths.size());
  if (static_cast<int>(trajectories.size()) != n)
    throw std::invalid_argument("MatchSurveyInGroups: one trajectory per swath");
  image::CanonicalOptions canonical_options = o.canonical;
  canonical_options.threads = o.threads;
  const BathymetryGrid* bathymetry = survey.bathymetry ? &*survey.bathymetry : nullptr;
  SurveyMatches out;
  out.canonical.resize(n);
  out.features.resize(n);
  for (int s = 0; s < n; ++s)
    out.georeferences.push_back(
        image::MakeCanonicalGeoreference(trajectories[s], survey.sonar, canonical_options, bathymetry));
  const int size = group > 0 ? group : std::max(n, 1);
  for (int first = 0; first < n; first += size) {
    const int last = std::min(n, first + size);
    if (group_needed) group_needed(first, last);
    const auto t = std::chrono::steady_clock::now();
    for (int s = first; s < last; ++s) {
      out.canonical[s] = image::MakeCanonical(survey.swaths[s], survey.sonar, out.georeferences[s], canonical_options);
      if (swath_done) swath_done(s);
    }
    out.canonical_s += SecondsSince(t);
    DetectGroup(out, first, last, o, detected);
  }
  MatchPairs(out, trajectories, o);
  return out;
}

}  // namespace sss::match
