#include "sss/xtf/line_split.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sss/core/pose.h"

namespace sss::xtf {
namespace {

// The index of the last ping at or before `time_s` within [begin, end) (clamped to begin).
int PingAtOrBefore(const Trajectory& nav, int begin, int end, double time_s) {
  const auto it = std::upper_bound(nav.begin() + begin, nav.begin() + end, time_s,
                                   [](double t, const PingNav& p) { return t < p.time_s; });
  return std::max(begin, static_cast<int>(it - nav.begin()) - 1);
}

// Marks the turning pings of the gap-free run [begin, end).
void MarkTurns(const Trajectory& nav, int begin, int end, const LineSplitOptions& options,
               std::vector<bool>* turning) {
  const double half = 0.5 * options.turn_window_s;
  for (int i = begin; i < end; ++i) {
    const int before = PingAtOrBefore(nav, begin, end, nav[i].time_s - half);
    const int after = PingAtOrBefore(nav, begin, end, nav[i].time_s + half);
    // Sum the wrapped steps so that a 360-degree loop is not mistaken for no change.
    double change = 0.0;
    for (int k = before + 1; k <= after; ++k) {
      change += WrapAngle(nav[k].rpy_rad.z() - nav[k - 1].rpy_rad.z());
    }
    (*turning)[i] = std::abs(change) > options.max_heading_change_rad;
  }
}

}  // namespace

std::string LineSplitOptions::Check() const {
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!non_negative(turn_window_s) || turn_window_s == 0.0) return "turn_window_s must be > 0";
  if (!non_negative(max_heading_change_rad) || max_heading_change_rad == 0.0) {
    return "max_heading_change_rad must be > 0";
  }
  if (!non_negative(max_time_gap_s) || max_time_gap_s == 0.0) return "max_time_gap_s must be > 0";
  if (!non_negative(min_line_duration_s)) return "min_line_duration_s must be >= 0";
  if (min_line_pings < 2) return "min_line_pings must be >= 2";
  return "";
}

LineSplitResult SplitLines(const Trajectory& nav, const LineSplitOptions& options) {
  if (const std::string problem = options.Check(); !problem.empty()) {
    throw std::invalid_argument("LineSplitOptions: " + problem);
  }
  const int n = static_cast<int>(nav.size());
  LineSplitResult result;
  if (options.mode == LineSplitMode::kNone) {
    if (n > 0) result.lines.push_back({0, n});
    return result;
  }
  std::vector<bool> turning(n, false);
  std::vector<bool> gap_before(n, false);
  int run_begin = 0;
  for (int i = 1; i <= n; ++i) {
    if (i < n && nav[i].time_s - nav[i - 1].time_s <= options.max_time_gap_s) continue;
    MarkTurns(nav, run_begin, i, options, &turning);
    if (i < n) {
      gap_before[i] = true;
      ++result.gaps;
    }
    run_begin = i;
  }
  result.turning_pings = static_cast<int>(std::count(turning.begin(), turning.end(), true));

  auto keep = [&](LineSegment segment) {
    const bool long_enough =
        segment.end - segment.begin >= options.min_line_pings &&
        nav[segment.end - 1].time_s - nav[segment.begin].time_s >= options.min_line_duration_s;
    (long_enough ? result.lines : result.dropped).push_back(segment);
  };
  int begin = -1;
  for (int i = 0; i < n; ++i) {
    if (begin >= 0 && (turning[i] || gap_before[i])) {
      keep({begin, i});
      begin = -1;
    }
    if (begin < 0 && !turning[i]) begin = i;
  }
  if (begin >= 0) keep({begin, n});
  return result;
}

}  // namespace sss::xtf
