#pragma once
// Matching keypoints between two overlapping swaths (paper Sec. 3.2): geo near-neighbour search,
// descriptor choice with ratio test and absolute bound, and the sliding compatibility check
// (RANSAC), run in both directions and merged.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sss/core/survey.h"
#include "sss/match/features.h"

namespace sss::match {

enum class SearchRadius {
  kFixed,                     // radius_m (the paper's reference: 8 m)
  kDeadReckoningUncertainty,  // radius_m + drift_fraction x distance travelled between the pings
};

enum class SlidingModel {
  // The reference: all true pairs share one ping-row offset (rows of the target mirrored for
  // lines flown in opposite directions); 2-sample mean, threshold in rows.
  kRowOffset,
  // Ours: the geo-referenced offset between the two keypoints (the DR error difference of the two
  // pings) varies slowly and linearly with the along-survey distance of the source ping; 2-sample
  // exact line, threshold in metres. Crab angle, speed changes and non-parallel lines do not break
  // it, because DR positions already follow the actual motion.
  kGeoOffset,
};

struct MatchOptions {
  SearchRadius search = SearchRadius::kDeadReckoningUncertainty;
  double radius_m = 8.0;          // fixed radius, or the floor of the uncertainty radius, m
  double drift_fraction = 0.01;   // DR error bound per metre travelled between the two pings, 1
  // kDeadReckoningUncertainty: the coarse stage first searches at most this far; only a pair
  // that yields fewer than min_inliers there is searched again out to the full DR bound. Between
  // pings far apart in time (a cross line flown hours after the line it crosses) the bound grows
  // to hundreds of metres, and the candidates with its square, while the DR's actual error is
  // usually a fraction of it. 64 m covers the bound of every pair of a survey of up to 5.6 km of
  // track (all the presets but `campaign`), so those are matched exactly as without it. 0 = none.
  double first_radius_max_m = 64.0;
  double ratio = 0.8;             // best / second-best descriptor distance (the reference: 0.35)
  double max_descriptor_distance = 350.0;  // absolute bound (L2 for SIFT, Hamming for ORB)
  // Coarse stage: only keypoints of this rank in their grid cell or better take part (0 = the
  // strongest per cell); the guided stage then uses all of them. -1 = all keypoints in both.
  // (Fewer keypoints make the wide DR-uncertainty search cheap and its ratio test less crowded.)
  // When they yield fewer than min_inliers, the coarse stage is run again with all keypoints.
  int coarse_max_rank = 1;
  SlidingModel sliding = SlidingModel::kGeoOffset;
  double row_threshold = 2.5;     // kRowOffset inlier threshold, rows
  double geo_threshold_m = 0.7;   // kGeoOffset inlier threshold, m
  double min_slope_baseline_m = 20.0;  // kGeoOffset: two samples closer along the survey fit a constant, m
  int ransac_iterations = 1000;
  uint64_t seed = 1;              // RANSAC seed (results are deterministic)
  int min_inliers = 8;            // fewer coarse inliers than this: the pair yields no matches
  // Guided stage: every keypoint searched within this radius of where the coarse model (a geo
  // offset linear along the survey, fitted to the coarse inliers) predicts it; false = coarse only.
  bool guided = true;
  double guided_radius_m = 2.0;
  double guided_ratio = 0.9;      // best / second-best inside the guided radius
  // SIFT distances 32 bytes and the sliding check's inlier counts four matches at a time with
  // AVX2 where the CPU has it (exactly the same results; false: the scalar loops only, for
  // comparing the two).
  bool simd = true;

  std::string Check() const;
};

// A match between keypoint `keypoint_a` of swath a and `keypoint_b` of swath b, in canonical
// image coordinates.
struct KeypointMatch {
  int keypoint_a = 0, keypoint_b = 0;
  double ping_a = 0, column_a = 0, ping_b = 0, column_b = 0;
  double descriptor_distance = 0.0;
};

struct PairMatches {
  int swath_a = 0, swath_b = 0;
  int tentative_ab = 0, tentative_ba = 0;  // coarse stage, after the descriptor tests, per direction
  int inliers_ab = 0, inliers_ba = 0;      // coarse stage, after the sliding check, per direction
  int guided_ab = 0, guided_ba = 0;        // guided stage inliers, per direction
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();  // b's DR position minus a's at a match, mean, m
  std::vector<KeypointMatch> matches;      // merged, unique keypoint pairs
};

// Distance travelled from the start of the survey to every ping (DR), per swath, m.
std::vector<std::vector<double>> DistanceAlongSurvey(const std::vector<Trajectory>& trajectories);

struct SwathForMatching {
  int index = 0;
  const SwathFeatures* features = nullptr;
  const std::vector<double>* distance_m = nullptr;  // per ping, from DistanceAlongSurvey
  double heading_rad = 0.0;  // mean heading of the line (for the mirrored-row model)
};

// A candidate match from a source keypoint to a target keypoint, with its descriptor distance.
struct TentativeMatch {
  int from = 0, to = 0;  // keypoint indices in the source and the target swath
  double distance = 0.0;
};

// A geo offset (target DR position minus source DR position at a true match) linear in the
// source's along-survey distance.
struct GeoModel {
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();  // at mean_along_m
  Eigen::Vector2d slope = Eigen::Vector2d::Zero();     // per metre along
  double mean_along_m = 0.0;

  Eigen::Vector2d At(double along_m) const { return offset_m + (along_m - mean_along_m) * slope; }
};

struct SlidingFit {
  std::vector<int> inliers;  // indices into the tentative list
  GeoModel geo;              // kGeoOffset: the model; kRowOffset: fitted to the inliers (for guidance)
  double row_offset = 0.0;   // kRowOffset: target row (mirrored if `mirrored`) minus source row
};

// The sliding compatibility check: RANSAC on options.sliding's model (2 samples,
// options.ransac_iterations, options.seed), then a least-squares refit on the inliers.
// `mirrored`: the lines were flown in opposite directions (target rows counted backwards).
SlidingFit SlidingCheck(const std::vector<TentativeMatch>& tentative, const SwathForMatching& source,
                        const SwathForMatching& target, const MatchOptions& options, bool mirrored);

// Both directions (a -> b, b -> a), each a coarse stage (DR-uncertainty search, descriptor
// tests, sliding check) then a guided stage around its model, merged.
PairMatches MatchSwathPair(const SwathForMatching& a, const SwathForMatching& b, const MatchOptions& options);

}  // namespace sss::match
