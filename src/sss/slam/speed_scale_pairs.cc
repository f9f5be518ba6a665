#include "sss/slam/speed_scale_pairs.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "sss/core/statistics.h"

namespace sss::slam {

std::string SpeedScalePairsOptions::Check() const {
  if (min_closures_per_pair < 2) return "min_closures_per_pair: expected an integer >= 2";
  if (min_pairs < 2) return "min_pairs: expected an integer >= 2";
  if (!(min_t > 0.0) || !std::isfinite(min_t)) return "min_t: expected a number > 0";
  if (!(min_across_m >= 0.0) || !std::isfinite(min_across_m)) return "min_across_m: expected a number >= 0";
  if (!(outlier_mads > 0.0)) return "outlier_mads: expected a number > 0";
  if (!(min_outlier_m >= 0.0) || !std::isfinite(min_outlier_m)) return "min_outlier_m: expected a number >= 0";
  return "";
}

namespace {

struct Sample {
  double across_m;   // b's offset across track in a's frame, as the closure measures it
  double disagreement_m;  // the DR's offset minus the closure's
  double dt_s;       // time between the two pings
};

// Least squares d = k y + beta dt over `samples` (normal equations of two unknowns); false when
// y and dt are proportional (k and the drift inseparable).
bool FitScaleAndDrift(const std::vector<Sample>& samples, double* k, double* beta) {
  double yy = 0.0, yt = 0.0, tt = 0.0, yd = 0.0, td = 0.0;
  for (const Sample& s : samples) {
    yy += s.across_m * s.across_m, yt += s.across_m * s.dt_s, tt += s.dt_s * s.dt_s;
    yd += s.across_m * s.disagreement_m, td += s.dt_s * s.disagreement_m;
  }
  const double det = yy * tt - yt * yt;
  if (!(std::abs(det) > 1e-9 * yy * tt)) return false;
  *k = (yd * tt - td * yt) / det;
  *beta = (td * yy - yd * yt) / det;
  return true;
}

}  // namespace

SpeedScaleFromPairs EstimateSpeedScaleFromPairs(const std::vector<Trajectory>& dr,
                                                const std::vector<LoopClosure>& closures,
                                                const SpeedScalePairsOptions& o) {
  std::map<std::pair<int, int>, std::vector<Sample>> by_pair;
  const int swaths = static_cast<int>(dr.size());
  for (const LoopClosure& c : closures) {
    if (std::abs(c.swath_a - c.swath_b) != 1 || std::min(c.swath_a, c.swath_b) < 0 ||
        std::max(c.swath_a, c.swath_b) >= swaths)
      continue;
    if (c.ping_a < 0 || c.ping_b < 0 || c.ping_a >= static_cast<int>(dr[c.swath_a].size()) ||
        c.ping_b >= static_cast<int>(dr[c.swath_b].size()))
      continue;
    // The earlier swath as a, so that a pair's drift has one sign.
    const bool flip = c.swath_a > c.swath_b;
    const PingNav& a = flip ? dr[c.swath_b][c.ping_b] : dr[c.swath_a][c.ping_a];
    const PingNav& b = flip ? dr[c.swath_a][c.ping_a] : dr[c.swath_b][c.ping_b];
    const Eigen::Isometry3d measured = flip ? c.a_from_b.inverse() : c.a_from_b;
    const Eigen::Isometry3d dr_a_from_b = a.WorldFromBody().inverse() * b.WorldFromBody();
    const double across = measured.translation().y();
    by_pair[{flip ? c.swath_b : c.swath_a, flip ? c.swath_a : c.swath_b}].push_back(
        {across, dr_a_from_b.translation().y() - across, std::abs(b.time_s - a.time_s)});
  }
  SpeedScaleFromPairs out;
  for (const auto& [pair, samples] : by_pair) {
    if (static_cast<int>(samples.size()) < o.min_closures_per_pair) continue;
    double farthest_m = 0.0;
    for (const Sample& s : samples) farthest_m = std::max(farthest_m, std::abs(s.across_m));
    if (farthest_m < o.min_across_m) continue;
    PairSpeedScale p;
    if (!FitScaleAndDrift(samples, &p.speed_scale, &p.drift_mps)) continue;
    std::vector<double> residual;
    for (const Sample& s : samples) residual.push_back(std::abs(s.disagreement_m - p.speed_scale * s.across_m - p.drift_mps * s.dt_s));
    const double limit = std::max(o.outlier_mads * 1.4826 * Median(residual), o.min_outlier_m);
    std::vector<Sample> kept;
    for (size_t i = 0; i < samples.size(); ++i)
      if (residual[i] <= limit) kept.push_back(samples[i]);
    if (static_cast<int>(kept.size()) < o.min_closures_per_pair) continue;
    if (kept.size() < samples.size() && !FitScaleAndDrift(kept, &p.speed_scale, &p.drift_mps)) continue;
    p.swath_a = pair.first, p.swath_b = pair.second;
    p.closures = static_cast<int>(kept.size());
    p.outliers = static_cast<int>(samples.size() - kept.size());
    std::vector<double> across;
    for (const Sample& s : kept) across.push_back(s.across_m);
    p.median_across_m = Median(across);
    out.pairs.push_back(p);
  }
  const int n = static_cast<int>(out.pairs.size());
  if (n == 0) return out;
  for (const PairSpeedScale& p : out.pairs) out.mean += p.speed_scale / n;
  if (n > 1) {
    double ss = 0.0;
    for (const PairSpeedScale& p : out.pairs) ss += (p.speed_scale - out.mean) * (p.speed_scale - out.mean);
    out.sd = std::sqrt(ss / (n - 1));
    out.t = out.sd > 0.0 ? out.mean / (out.sd / std::sqrt(static_cast<double>(n)))
                         : (out.mean == 0.0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), out.mean));
  }
  out.significant = n >= o.min_pairs && std::abs(out.t) >= o.min_t;
  return out;
}

}  // namespace sss::slam
