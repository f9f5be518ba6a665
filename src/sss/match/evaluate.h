#pragma once
// Match quality against the simulator's truth (paper Fig. 11 and Table 2): per swath pair, how
// many matches, how many correct (both pixels, cast with the true poses onto the true seabed,
// meet within a distance), precision, and the end-point error in ping (u) and bin (v) against the
// true correspondent of the first pixel.

#include <string>
#include <vector>

#include "sss/core/survey.h"

namespace sss::match {

struct EvaluationOptions {
  double correct_distance_m = 1.0;  // a match is correct when its seabed points are this close, m
};

struct MatchQuality {
  int swath_a = 0, swath_b = 0;
  int matches = 0;
  int correct = 0;
  double precision = 0.0;     // correct / matches (0 when there are none)
  double epe_u_median = 0.0;  // |ping_b - true ping_b|, pings (median over matches)
  double epe_v_median = 0.0;  // |bin_b - true bin_b|, bins
  double epe_u_mean = 0.0;
  double epe_v_mean = 0.0;
  // Signed displacement of b's seabed point from a's (both cast with the true poses onto the
  // true seabed), in the true body frame of a's ping: along track (x) and across track (y),
  // median over the correct matches, m. Zero for unbiased matches; view-dependent appearance
  // (highlights and shadows seen from opposite sides) shows here as a consistent across offset.
  double displacement_along_median_m = 0.0;
  double displacement_across_median_m = 0.0;
};

// One match against the truth (its pixels cast with the true poses onto the true seabed).
struct MatchError {
  bool cast = false;     // both pixels meet the true seabed (else the fields below are 0)
  bool correct = false;  // ... within correct_distance_m
  // b's seabed point minus a's, in the true body frame of a's ping, m.
  double along_m = 0.0, across_m = 0.0;
  // The same displacement along a's horizontal look direction (from a's vehicle to the point), m.
  // Positive when b sees the point further from a than a does: seen from opposite sides, the
  // two sonars each see it nearer themselves (the closure then shortens the line spacing).
  double along_look_a_m = 0.0;
  // Horizontal distance of the seabed point (a's) from each ping's vehicle position, m.
  double ground_range_a_m = 0.0, ground_range_b_m = 0.0;
  // The two sonars look at the point from opposite directions (horizontal look vectors at more
  // than 90 degrees): its near faces, highlights and shadows differ between the two images.
  bool opposite_sides = false;
};

// Preconditions: survey.truth and survey.bathymetry are present. `pairs` lists the swath pairs to
// report (pairs without matches get zeros), e.g. every overlapping pair.
std::vector<MatchQuality> EvaluateMatches(const std::vector<PixelMatch>& matches, const Survey& survey,
                                          const std::vector<std::pair<int, int>>& pairs,
                                          const EvaluationOptions& options = {},
                                          std::vector<MatchError>* per_match = nullptr);

}  // namespace sss::match
