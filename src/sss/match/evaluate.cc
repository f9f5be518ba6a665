#include "sss/match/evaluate.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <stdexcept>

#include "sss/core/statistics.h"
#include "sss/image/georeference.h"

namespace sss::match {
std::vector<MatchQuality> EvaluateMatches(const std::vector<PixelMatch>& matches, const Survey& survey,
                                          const std::vector<std::pair<int, int>>& pairs,
                                          const EvaluationOptions& o, std::vector<MatchError>* per_match) {
  if (!survey.truth || !survey.bathymetry)
    throw std::invalid_argument("EvaluateMatches needs the survey's truth and bathymetry");
  std::vector<image::SwathGeoreference> truth;
  const RangeAxis axis = survey.sonar.SlantAxis();
  for (const Trajectory& t : survey.truth->trajectory)
    truth.emplace_back(t, survey.sonar, axis, image::SeabedModel::kBathymetry, &*survey.bathymetry);

  struct Accumulator {
    int matches = 0, correct = 0;
    std::vector<double> u, v, along, across;
  };
  std::map<std::pair<int, int>, Accumulator> acc;
  for (const auto& p : pairs) acc[p];
  if (per_match) per_match->assign(matches.size(), MatchError{});
  for (const PixelMatch& m : matches) {
    Accumulator& a = acc[{m.swath_a, m.swath_b}];
    ++a.matches;
    const std::optional<Eigen::Vector3d> pa = truth[m.swath_a].WorldOfRawPixel(m.ping_a, m.bin_a);
    const std::optional<Eigen::Vector3d> pb = truth[m.swath_b].WorldOfRawPixel(m.ping_b, m.bin_b);
    if (pa && pb) {
      const bool correct = (*pa - *pb).norm() < o.correct_distance_m;
      const Eigen::Isometry3d world_from_a = WorldFromBodyAtPing(survey.truth->trajectory[m.swath_a], m.ping_a);
      const Eigen::Vector3d d = world_from_a.linear().transpose() * (*pb - *pa);
      if (correct) {
        ++a.correct;
        a.along.push_back(d.x());
        a.across.push_back(d.y());
      }
      if (per_match) {
        MatchError& e = (*per_match)[&m - matches.data()];
        const Eigen::Vector2d look_a = (*pa - world_from_a.translation()).head<2>();
        const Eigen::Vector2d look_b = (*pa - WorldFromBodyAtPing(survey.truth->trajectory[m.swath_b], m.ping_b).translation()).head<2>();
        e.cast = true, e.correct = correct;
        e.along_m = d.x(), e.across_m = d.y();
        e.ground_range_a_m = look_a.norm(), e.ground_range_b_m = look_b.norm();
        e.opposite_sides = look_a.dot(look_b) < 0.0;
        if (e.ground_range_a_m > 0.0) e.along_look_a_m = (*pb - *pa).head<2>().dot(look_a) / e.ground_range_a_m;
      }
    }
    if (!pa) continue;
    // End-point error: where the first pixel's seabed point really appears in swath b.
    const std::vector<PixelObservation> seen = truth[m.swath_b].RawPixelsOfWorld(*pa);
    if (seen.empty()) continue;
    const PixelObservation& nearest = *std::min_element(seen.begin(), seen.end(), [&](const auto& x, const auto& y) {
      return std::abs(x.ping - m.ping_b) < std::abs(y.ping - m.ping_b);
    });
    a.u.push_back(std::abs(nearest.ping - m.ping_b));
    a.v.push_back(std::abs(nearest.column - m.bin_b));
  }
  std::vector<MatchQuality> out;
  for (const auto& [pair, a] : acc) {
    MatchQuality q;
    q.swath_a = pair.first;
    q.swath_b = pair.second;
    q.matches = a.matches;
    q.correct = a.correct;
    q.precision = a.matches > 0 ? static_cast<double>(a.correct) / a.matches : 0.0;
    q.epe_u_median = Median(a.u);
    q.epe_v_median = Median(a.v);
    q.epe_u_mean = Mean(a.u);
    q.epe_v_mean = Mean(a.v);
    q.displacement_along_median_m = Median(a.along);
    q.displacement_across_median_m = Median(a.across);
    out.push_back(q);
  }
  return out;
}

}  // namespace sss::match
