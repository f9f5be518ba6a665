#include "sss/eval/closure_error.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "sss/core/pose.h"

namespace sss::eval {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(), v.begin() + mid));
}

SignedErrorStats Summarize(const std::vector<double>& errors, const std::vector<double>& sigmas) {
  SignedErrorStats s;
  s.count = static_cast<int>(errors.size());
  if (errors.empty()) return s;
  double sum_sq = 0.0;
  std::vector<double> normalized;
  for (size_t k = 0; k < errors.size(); ++k) {
    sum_sq += errors[k] * errors[k];
    if (sigmas[k] > 0.0) normalized.push_back(std::abs(errors[k]) / sigmas[k]);
  }
  s.median = Median(errors);
  s.rms = std::sqrt(sum_sq / static_cast<double>(errors.size()));
  s.median_abs_normalized = Median(normalized);
  return s;
}

struct Axes {
  std::vector<double> along, across, yaw, sigma_along, sigma_across, sigma_yaw;
  void Add(const ClosureError& e) {
    along.push_back(e.along_m), across.push_back(e.across_m), yaw.push_back(e.yaw_rad);
    sigma_along.push_back(e.sigma_along_m), sigma_across.push_back(e.sigma_across_m), sigma_yaw.push_back(e.sigma_yaw_rad);
  }
  void Fill(PairClosureQuality& q) const {
    q.along_m = Summarize(along, sigma_along);
    q.across_m = Summarize(across, sigma_across);
    q.yaw_rad = Summarize(yaw, sigma_yaw);
  }
};

}  // namespace

ClosureError MeasureClosureError(const slam::LoopClosure& c, const std::vector<Trajectory>& truth) {
  auto inside = [&](int swath, int ping) {
    return swath >= 0 && swath < static_cast<int>(truth.size()) && ping >= 0 &&
           ping < static_cast<int>(truth[swath].size());
  };
  if (!inside(c.swath_a, c.ping_a) || !inside(c.swath_b, c.ping_b))
    throw std::invalid_argument(fmt::format("closure swath {} ping {} -> swath {} ping {}: not a ping of the truth",
                                            c.swath_a, c.ping_a, c.swath_b, c.ping_b));
  const Eigen::Isometry3d true_a_from_b =
      truth[c.swath_a][c.ping_a].WorldFromBody().inverse() * truth[c.swath_b][c.ping_b].WorldFromBody();
  ClosureError e;
  e.swath_a = c.swath_a, e.ping_a = c.ping_a, e.swath_b = c.swath_b, e.ping_b = c.ping_b;
  e.outcome = c.outcome;
  const Eigen::Vector3d d = c.a_from_b.translation() - true_a_from_b.translation();
  e.along_m = d.x(), e.across_m = d.y(), e.vertical_m = d.z();
  e.yaw_rad = WrapAngle(RollPitchYawFromRotation(c.a_from_b.linear()).z() -
                        RollPitchYawFromRotation(true_a_from_b.linear()).z());
  e.sigma_along_m = std::sqrt(std::max(c.covariance(0, 0), 0.0));
  e.sigma_across_m = std::sqrt(std::max(c.covariance(1, 1), 0.0));
  e.sigma_yaw_rad = std::sqrt(std::max(c.covariance(5, 5), 0.0));
  return e;
}

ClosureQuality SummarizeClosureErrors(const std::vector<ClosureError>& errors) {
  std::map<std::pair<int, int>, std::pair<PairClosureQuality, Axes>> pairs;
  ClosureQuality out;
  out.overall.swath_a = out.overall.swath_b = -1;
  Axes all;
  for (const ClosureError& e : errors) {
    const int a = std::min(e.swath_a, e.swath_b), b = std::max(e.swath_a, e.swath_b);
    auto& [q, axes] = pairs[{a, b}];
    q.swath_a = a, q.swath_b = b;
    ++q.problems, ++out.overall.problems;
    if (e.outcome == slam::ProblemOutcome::kAccepted) {
      ++q.accepted, ++out.overall.accepted;
      axes.Add(e);
      all.Add(e);
    } else {
      ++q.rejected[slam::OutcomeName(e.outcome)];
      ++out.overall.rejected[slam::OutcomeName(e.outcome)];
    }
  }
  for (auto& [key, entry] : pairs) {
    entry.second.Fill(entry.first);
    out.pairs.push_back(entry.first);
  }
  all.Fill(out.overall);
  return out;
}

}  // namespace sss::eval
