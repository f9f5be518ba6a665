#include "sss/sim/fixes.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "sss/sim/random.h"

namespace sss::sim {
namespace {

enum Stream : int64_t { kGnssStream = 401, kUsblStream };

const PingNav& FirstPing(const std::vector<Trajectory>& truth) {
  for (const Trajectory& swath : truth)
    if (!swath.empty()) return swath.front();
  assert(false && "no pings");
  return truth.front().front();
}

const PingNav& LastPing(const std::vector<Trajectory>& truth) {
  for (auto swath = truth.rbegin(); swath != truth.rend(); ++swath)
    if (!swath->empty()) return swath->back();
  assert(false && "no pings");
  return truth.back().back();
}

PositionFix MakeFix(double time_s, const Eigen::Vector2d& position_m, double sigma_m,
                    const char* source) {
  PositionFix fix;
  fix.time_s = time_s;
  fix.position_m = position_m;
  fix.sigma_m = sigma_m;
  fix.source = source;
  return fix;
}

Eigen::Vector2d GaussianError(Rng& rng, double sigma_m) {
  const double north = rng.Normal();
  const double east = rng.Normal();
  return sigma_m * Eigen::Vector2d(north, east);
}

// A USBL fix's error: Gaussian, or with probability outlier_fraction a multipath outlier of
// random direction and uniform magnitude. Every draw is made whatever the outcome, so changing
// the outlier fraction changes which fixes are outliers and nothing else.
FixTruth UsblError(Rng& rng, const FixOptions& o) {
  const bool outlier = rng.Uniform() < o.usbl_outlier_fraction;
  const Eigen::Vector2d gaussian = GaussianError(rng, o.usbl_sigma_m);
  const double direction_rad = rng.Uniform(0.0, 2.0 * std::numbers::pi);
  const double magnitude_m = rng.Uniform(o.usbl_outlier_min_m, o.usbl_outlier_max_m);
  if (!outlier) return {gaussian, false};
  return {magnitude_m * Eigen::Vector2d(std::cos(direction_rad), std::sin(direction_rad)), true};
}

}  // namespace

Eigen::Vector2d TruePositionAt(const std::vector<Trajectory>& truth, double time_s) {
  const PingNav* before = nullptr;
  for (const Trajectory& swath : truth) {
    // The first ping at or after time_s in this swath.
    auto after = std::lower_bound(swath.begin(), swath.end(), time_s,
                                  [](const PingNav& p, double t) { return p.time_s < t; });
    if (after != swath.begin()) before = &*(after - 1);
    if (after == swath.end()) continue;
    if (!before || after->time_s == time_s) return after->position_m.head<2>();
    const double w = (time_s - before->time_s) / (after->time_s - before->time_s);
    return (1.0 - w) * before->position_m.head<2>() + w * after->position_m.head<2>();
  }
  assert(before && "no pings");
  return before->position_m.head<2>();
}

SimulatedFixes SimulateFixes(const std::vector<Trajectory>& truth, const FixOptions& o,
                             uint64_t seed) {
  SimulatedFixes out;
  const bool any_ping =
      std::any_of(truth.begin(), truth.end(), [](const Trajectory& s) { return !s.empty(); });
  if (!any_ping || !o.Enabled()) return out;
  const PingNav& first = FirstPing(truth);
  const PingNav& last = LastPing(truth);
  auto add = [&out](PositionFix fix, const FixTruth& error) {
    fix.position_m += error.error_m;
    out.fixes.push_back(std::move(fix));
    out.truth.push_back(error);
  };

  if (o.surface_gnss) {
    int index = 0;
    for (const PingNav* ping : {&first, &last}) {
      Rng rng(HashSeed(seed, {kGnssStream, index++}));
      add(MakeFix(ping->time_s, ping->position_m.head<2>(), o.gnss_sigma_m, kGnssSource),
          {GaussianError(rng, o.gnss_sigma_m), false});
    }
  }
  if (o.usbl_interval_s > 0.0) {
    // Times as first + k x interval (not a running sum), so they do not accumulate rounding.
    for (int64_t k = 1;; ++k) {
      const double time_s = first.time_s + static_cast<double>(k) * o.usbl_interval_s;
      if (time_s > last.time_s) break;
      Rng rng(HashSeed(seed, {kUsblStream, k}));
      add(MakeFix(time_s, TruePositionAt(truth, time_s), o.usbl_sigma_m, kUsblSource),
          UsblError(rng, o));
    }
  }

  // Sort by time, carrying the truth along (stable: the first GNSS fix stays first).
  std::vector<size_t> order(out.fixes.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&out](size_t a, size_t b) {
    return out.fixes[a].time_s < out.fixes[b].time_s;
  });
  SimulatedFixes sorted;
  for (size_t i : order) {
    sorted.fixes.push_back(std::move(out.fixes[i]));
    sorted.truth.push_back(out.truth[i]);
  }
  return sorted;
}

void ShiftHorizontally(std::vector<Trajectory>& navigation, const Eigen::Vector2d& offset_m) {
  for (Trajectory& swath : navigation)
    for (PingNav& ping : swath) ping.position_m.head<2>() += offset_m;
}

}  // namespace sss::sim
