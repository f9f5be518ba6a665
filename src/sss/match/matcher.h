#pragma once
// Matching keypoints between two overlapping swaths (paper Sec. 3.2): geo near-neighbour search,
// descriptor choice with ratio test and absolute bound, and the sliding compatibility check
// (RANSAC), run in both directions and merged.

#include <cstdint>
#include <string>
#include <vector>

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
  double drift_fraction = 0.012;  // DR error bound per metre travelled between the two pings, 1
  double ratio = 0.8;             // best / second-best descriptor distance (the reference: 0.35)
  double max_descriptor_distance = 350.0;  // absolute bound (L2 for SIFT, Hamming for ORB)
  SlidingModel sliding = SlidingModel::kGeoOffset;
  double row_threshold = 2.5;     // kRowOffset inlier threshold, rows
  double geo_threshold_m = 1.0;   // kGeoOffset inlier threshold, m
  int ransac_iterations = 1000;
  uint64_t seed = 1;              // RANSAC seed (results are deterministic)
  int min_inliers = 8;            // fewer inliers than this: the pair yields no matches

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
  int tentative_ab = 0, tentative_ba = 0;  // after the descriptor tests, per direction
  int inliers_ab = 0, inliers_ba = 0;      // after the sliding check, per direction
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

PairMatches MatchSwathPair(const SwathForMatching& a, const SwathForMatching& b, const MatchOptions& options);

}  // namespace sss::match
