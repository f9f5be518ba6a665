#include "sss/match/survey_matcher.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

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

// What matching the pairs needs beyond the features: which pairs overlap, and per swath its
// distance along the survey and mean heading.
struct PairPlan {
  std::vector<std::vector<double>> distance;
  std::vector<SwathForMatching> swaths;
};

// Finds the overlapping pairs of `out` (georeferences made; features may still be missing) and
// sizes out.pairs for them.
PairPlan PlanPairs(SurveyMatches& out, const std::vector<Trajectory>& trajectories, const SurveyMatchOptions& o) {
  const int n = static_cast<int>(out.georeferences.size());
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
  out.pairs.assign(out.overlapping_pairs.size(), {});
  PairPlan plan;
  plan.distance = DistanceAlongSurvey(trajectories);
  plan.swaths.resize(n);
  for (int s = 0; s < n; ++s) plan.swaths[s] = {s, &out.features[s], &plan.distance[s], MeanHeading(trajectories[s])};
  return plan;
}

void MatchPlannedPair(SurveyMatches& out, const PairPlan& plan, int k, const SurveyMatchOptions& o) {
  const image::SwathOverlap& p = out.overlapping_pairs[k];
  out.pairs[k] = MatchSwathPair(plan.swaths[p.swath_a], plan.swaths[p.swath_b], o.matching);
}

// The order the swaths are detected in when their keypoints are let go as their pairs are done:
// first the swath in most pairs, then each time the one with most partners detected before it
// (ties: the lower index), so that partners come soon after each other. `campaign`: its cross
// line (in every line's pairs) first, then the lines in turn, so the keypoints of the cross line
// and about two lines are held at a time instead of every line's until the cross line, flown last.
std::vector<int> DetectionOrder(const std::vector<std::vector<int>>& partners) {
  const int n = static_cast<int>(partners.size());
  std::vector<int> order, earlier(n, 0);  // earlier[s]: partners of s already in the order
  std::vector<bool> placed(n, false);
  for (int k = 0; k < n; ++k) {
    int best = -1;
    for (int s = 0; s < n; ++s) {
      if (placed[s]) continue;
      const auto key = [&](int t) { return std::pair(k == 0 ? partners[t].size() : size_t(earlier[t]), -t); };
      if (best < 0 || key(s) > key(best)) best = s;
    }
    placed[best] = true;
    order.push_back(best);
    for (const int t : partners[best]) ++earlier[t];
  }
  return order;
}

// All pairs' matches in raw waterfall coordinates, pair by pair.
void CollectPixelMatches(SurveyMatches& out) {
  for (const PairMatches& pair : out.pairs)
    for (const KeypointMatch& m : pair.matches) {
      const image::SwathGeoreference& ga = out.georeferences[pair.swath_a];
      const image::SwathGeoreference& gb = out.georeferences[pair.swath_b];
      out.pixel_matches.push_back({pair.swath_a, m.ping_a, ga.RawColumnOfGroundPixel(m.ping_a, m.column_a),
                                   pair.swath_b, m.ping_b, gb.RawColumnOfGroundPixel(m.ping_b, m.column_b),
                                   m.descriptor_distance});
    }
}

// The keypoints and the pairs' matches of `out` (georeferences made; canonical images too unless
// `survey` is given to make them from), as tasks on o.threads workers, at most `group` swaths in
// flight: a swath's chain (with `survey` its waterfall by `group_needed`, its canonical image on
// one core and `swath_done`; then its keypoints and `detected`) is one task, taken in swath order while
// fewer than `group` are in flight; a pair is matched as soon as both its swaths' keypoints are,
// before any further swath is started. So no core waits for the slower swath of a group, and the
// pairs fill the gaps. Each task writes only its own slots, so the result is the same whatever
// the order and the threads; the first error (lowest swath, then lowest pair) is rethrown after
// the workers stop.
void MatchPipelined(const Survey* survey, const std::vector<Trajectory>& trajectories, const SurveyMatchOptions& o,
                    int group, const std::function<void(int first, int last)>& group_needed,
                    const std::function<void(int swath)>& swath_done,
                    const std::function<void(int swath, image::CanonicalSwath& canonical)>& detected,
                    SurveyMatches& out) {
  const int n = static_cast<int>(out.georeferences.size());
  const bool make_canonical = survey != nullptr;
  image::CanonicalOptions one_core = o.canonical;
  one_core.threads = 1;
  const PairPlan plan = PlanPairs(out, trajectories, o);
  const int pairs = static_cast<int>(out.overlapping_pairs.size());
  std::vector<std::vector<int>> pairs_of(n);  // pair indices per swath
  for (int k = 0; k < pairs; ++k) {
    pairs_of[out.overlapping_pairs[k].swath_a].push_back(k);
    pairs_of[out.overlapping_pairs[k].swath_b].push_back(k);
  }
  // Without keep_features, a swath's keypoints go once its last pair is matched (`unmatched`).
  std::vector<int> unmatched(n), order(n);
  for (int s = 0; s < n; ++s) unmatched[s] = static_cast<int>(pairs_of[s].size()), order[s] = s;
  if (!o.keep_features) {
    std::vector<std::vector<int>> partners(n);
    for (const image::SwathOverlap& p : out.overlapping_pairs)
      partners[p.swath_a].push_back(p.swath_b), partners[p.swath_b].push_back(p.swath_a);
    order = DetectionOrder(partners);
  }
  std::mutex mutex;
  std::condition_variable changed;
  int next_swath = 0, in_flight = 0;  // next_swath: of `order`
  std::vector<bool> swath_detected(n, false);
  std::set<int> ready_pairs;
  std::vector<std::exception_ptr> swath_error(n), pair_error(pairs);
  bool failed = false;
  double canonical_s = 0.0, features_s = 0.0, matching_s = 0.0;  // summed over the workers

  FeatureOptions features = o.features;
  features.threads = o.threads;  // --threads 1: one core for everything
  auto work = [&]() {
    std::unique_lock<std::mutex> lock(mutex);
    for (;;) {
      if (failed) return;
      if (!ready_pairs.empty()) {
        const int k = *ready_pairs.begin();
        ready_pairs.erase(ready_pairs.begin());
        lock.unlock();
        const auto t = std::chrono::steady_clock::now();
        std::exception_ptr error;
        try {
          MatchPlannedPair(out, plan, k, o);
        } catch (...) {
          error = std::current_exception();
        }
        const double seconds = SecondsSince(t);
        SwathFeatures released[2];
        lock.lock();
        matching_s += seconds;
        if (error) pair_error[k] = error, failed = true;
        if (!o.keep_features) {
          const image::SwathOverlap& p = out.overlapping_pairs[k];
          int r = 0;
          for (const int s : {p.swath_a, p.swath_b})
            if (--unmatched[s] == 0) released[r++] = std::move(out.features[s]);
        }
        changed.notify_all();
        lock.unlock();  // (the keypoints freed outside the lock)
        for (SwathFeatures& f : released) f = {};
        lock.lock();
        continue;
      }
      if (next_swath < n && in_flight < group) {
        const int s = order[next_swath++];
        ++in_flight;
        lock.unlock();
        std::exception_ptr error;
        double made_s = 0.0, detected_s = 0.0;
        try {
          const auto t = std::chrono::steady_clock::now();
          if (make_canonical) {
            if (group_needed) group_needed(s, s + 1);
            out.canonical[s] = image::MakeCanonical(survey->swaths[s], survey->sonar, out.georeferences[s], one_core);
            if (swath_done) swath_done(s);
          }
          made_s = SecondsSince(t);
          const auto u = std::chrono::steady_clock::now();
          out.features[s] = DetectFeatures(out.canonical[s], out.georeferences[s], features);
          if (detected) detected(s, out.canonical[s]);
          detected_s = SecondsSince(u);
        } catch (...) {
          error = std::current_exception();
        }
        lock.lock();
        --in_flight;
        if (make_canonical) canonical_s += made_s;
        features_s += detected_s;
        if (error) {
          swath_error[s] = error, failed = true;
        } else {
          swath_detected[s] = true;
          if (!o.keep_features && unmatched[s] == 0) out.features[s] = {};  // in no pair
          for (const int k : pairs_of[s]) {
            const image::SwathOverlap& p = out.overlapping_pairs[k];
            if (swath_detected[p.swath_a] && swath_detected[p.swath_b]) ready_pairs.insert(k);
          }
        }
        changed.notify_all();
        continue;
      }
      if (next_swath == n && in_flight == 0) return;  // every pair was made ready by its later swath
      changed.wait(lock);
    }
  };
  const int workers = std::max(1, o.threads > 0 ? o.threads : HardwareThreads());
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : swath_error)
    if (e) std::rethrow_exception(e);
  for (const std::exception_ptr& e : pair_error)
    if (e) std::rethrow_exception(e);
  CollectPixelMatches(out);
  if (make_canonical) out.canonical_s = canonical_s;
  out.features_s = features_s, out.matching_s = matching_s;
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
  MatchPipelined(/*survey=*/nullptr, trajectories, o, std::max(n, 1), {}, {}, detected, out);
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
  if (group > 0 && group < n) {
    MatchPipelined(&survey, trajectories, o, group, group_needed, swath_done, detected, out);
    return out;
  }
  if (group_needed) group_needed(0, n);
  const auto t = std::chrono::steady_clock::now();
  for (int s = 0; s < n; ++s) {
    out.canonical[s] = image::MakeCanonical(survey.swaths[s], survey.sonar, out.georeferences[s], canonical_options);
    if (swath_done) swath_done(s);
  }
  out.canonical_s = SecondsSince(t);
  MatchPipelined(/*survey=*/nullptr, trajectories, o, std::max(n, 1), {}, {}, detected, out);  // (made above)
  return out;
}

}  // namespace sss::match
