#include "sss/eval/run_checks.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include <fmt/format.h>

#include "sss/eval/closure_error.h"

namespace sss::eval {
namespace {

double Normalized(const ClosureError& e, const ClosureResidualOptions& o) {
  auto over = [](double error, double sigma, double floor) { return error / std::sqrt(sigma * sigma + floor * floor); };
  const double a = over(e.along_m, e.sigma_along_m, o.min_sigma_m);
  const double c = over(e.across_m, e.sigma_across_m, o.min_sigma_m);
  const double y = over(e.yaw_rad, e.sigma_yaw_rad, o.min_sigma_rad);
  return std::sqrt(a * a + c * c + y * y);
}

std::string PairName(int a, int b) { return fmt::format("{}-{}", a, b); }

}  // namespace

Correction MeasureCorrection(const std::vector<Trajectory>& dr, const std::vector<Trajectory>& slam) {
  Correction c;
  double travelled = 0.0;
  const PingNav* previous = nullptr;
  for (size_t s = 0; s < dr.size() && s < slam.size(); ++s) {
    c.swath_start_m.push_back(travelled + (previous && !dr[s].empty()
                                               ? (dr[s].front().position_m - previous->position_m).head<2>().norm()
                                               : 0.0));
    for (size_t p = 0; p < dr[s].size() && p < slam[s].size(); ++p) {
      if (previous) travelled += (dr[s][p].position_m - previous->position_m).head<2>().norm();
      previous = &dr[s][p];
      const Eigen::Vector3d d = slam[s][p].position_m - dr[s][p].position_m;
      c.travelled_m.push_back(travelled);
      c.horizontal_m.push_back(d.head<2>().norm());
      c.vertical_m.push_back(d.z());
    }
  }
  return c;
}

std::vector<ClosureResidual> MeasureClosureResiduals(const std::vector<slam::LoopClosure>& problems,
                                                     const std::vector<Trajectory>& dr,
                                                     const std::vector<Trajectory>& slam,
                                                     const ClosureResidualOptions& o) {
  std::vector<ClosureResidual> out;
  out.reserve(problems.size());
  for (const slam::LoopClosure& c : problems) {
    ClosureResidual r;
    r.swath_a = c.swath_a, r.ping_a = c.ping_a, r.swath_b = c.swath_b, r.ping_b = c.ping_b;
    r.outcome = c.outcome;
    r.before = Normalized(MeasureClosureError(c, dr), o);
    r.after = Normalized(MeasureClosureError(c, slam), o);
    out.push_back(r);
  }
  return out;
}

std::vector<RunWarning> FindRunWarnings(const std::vector<slam::LoopClosure>& problems,
                                        const std::vector<ClosureResidual>& residuals,
                                        const std::vector<PixelMatch>& matches, const std::vector<Trajectory>& dr,
                                        const std::vector<Trajectory>& slam, const RunCheckOptions& o) {
  std::vector<RunWarning> warnings;
  // Pairs with many matches and no accepted closure.
  std::map<std::pair<int, int>, int> matches_of;
  for (const PixelMatch& m : matches) ++matches_of[{std::min(m.swath_a, m.swath_b), std::max(m.swath_a, m.swath_b)}];
  std::map<std::pair<int, int>, std::map<std::string, int>> outcomes_of;
  for (const slam::LoopClosure& c : problems)
    ++outcomes_of[{std::min(c.swath_a, c.swath_b), std::max(c.swath_a, c.swath_b)}][slam::OutcomeName(c.outcome)];
  for (const auto& [pair, n] : matches_of) {
    if (n < o.min_matches_for_a_closure) continue;
    const auto& outcomes = outcomes_of[pair];
    const auto accepted = outcomes.find("accepted");
    if (accepted != outcomes.end() && accepted->second > 0) continue;
    std::string why;
    for (const auto& [name, count] : outcomes) why += fmt::format("{}{} {}", why.empty() ? "" : ", ", count, name);
    warnings.push_back({"no_closure_for_pair",
                        fmt::format("pair {}: {} matches but no accepted loop closure ({})", PairName(pair.first, pair.second),
                                    n, why.empty() ? "no relative-pose problem" : "problems: " + why)});
  }
  // Accepted closures the solution does not satisfy, worst first.
  std::vector<const ClosureResidual*> unsatisfied;
  for (const ClosureResidual& r : residuals)
    if (r.outcome == slam::ProblemOutcome::kAccepted && r.after > o.max_residual_after) unsatisfied.push_back(&r);
  std::sort(unsatisfied.begin(), unsatisfied.end(),
            [](const ClosureResidual* a, const ClosureResidual* b) { return a->after > b->after; });
  for (size_t k = 0; k < unsatisfied.size() && static_cast<int>(k) < o.max_listed; ++k) {
    const ClosureResidual& r = *unsatisfied[k];
    warnings.push_back({"closure_not_satisfied",
                        fmt::format("pair {}: the closure between pings {} and {} is not satisfied by the solution "
                                    "(normalised residual {:.1f} after the solve, {:.1f} before; threshold {:.2f})",
                                    PairName(r.swath_a, r.swath_b), r.ping_a, r.ping_b, r.after, r.before,
                                    o.max_residual_after)});
  }
  if (static_cast<int>(unsatisfied.size()) > o.max_listed)
    warnings.push_back({"closure_not_satisfied", fmt::format("... and {} more accepted closures not satisfied",
                                                             unsatisfied.size() - o.max_listed)});
  // Corrections beyond the DR's uncertainty.
  if (o.check_correction) {
    const Correction c = MeasureCorrection(dr, slam);
    int worst = -1;
    double worst_ratio = 0.0;
    for (size_t k = 0; k < c.travelled_m.size(); ++k) {
      const double sigma = std::max(o.dr_min_sigma_m, o.dr_sigma_fraction * c.travelled_m[k]);
      const double ratio = c.horizontal_m[k] / sigma;
      if (ratio > worst_ratio) worst_ratio = ratio, worst = static_cast<int>(k);
    }
    if (worst >= 0 && worst_ratio > o.correction_sigmas)
      warnings.push_back({"correction_too_large",
                          fmt::format("SLAM moved the trajectory by {:.2f} m at {:.0f} m along the survey, {:.1f} x the "
                                      "DR's uncertainty there (max({} m, {} x distance)); expected at most {} x",
                                      c.horizontal_m[worst], c.travelled_m[worst], worst_ratio, o.dr_min_sigma_m,
                                      o.dr_sigma_fraction, o.correction_sigmas)});
  }
  // Swaths matched to no other.
  if (dr.size() > 1)
    for (size_t s = 0; s < dr.size(); ++s) {
      bool matched = false;
      for (const auto& [pair, n] : matches_of)
        if (n > 0 && (pair.first == static_cast<int>(s) || pair.second == static_cast<int>(s))) matched = true;
      if (!matched)
        warnings.push_back({"swath_unmatched",
                            fmt::format("swath {} has no match with any other swath (no overlap, or nothing "
                                        "matched): its trajectory is corrected only through its neighbours",
                                        s)});
    }
  return warnings;
}

}  // namespace sss::eval
