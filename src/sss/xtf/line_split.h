#pragma once
// Line splitting: a continuous recording (straight lines joined by turns, maybe with pauses)
// becomes one swath per straight line.
//
// A ping is "turning" when the heading changes by more than max_heading_change_rad between the
// pings turn_window_s / 2 before and after it. A line is a maximal run of pings that are not
// turning and have no time gap longer than max_time_gap_s between neighbours. Lines shorter than
// min_line_duration_s or with fewer than min_line_pings pings are dropped.

#include <numbers>
#include <string>
#include <vector>

#include "sss/core/survey.h"

namespace sss::xtf {

enum class LineSplitMode {
  kNone,         // the whole recording is one line
  kTurnsAndGaps  // split at turns and at time gaps
};

struct LineSplitOptions {
  LineSplitMode mode = LineSplitMode::kTurnsAndGaps;
  double turn_window_s = 20.0;  // heading change is measured over this window, s
  double max_heading_change_rad = std::numbers::pi / 6.0;  // more than this is a turn (30 deg)
  double max_time_gap_s = 5.0;        // a longer pause between pings ends a line, s
  double min_line_duration_s = 10.0;  // shorter lines are dropped, s
  int min_line_pings = 20;            // lines with fewer pings are dropped

  // Empty when valid, else a description of the first invalid field.
  std::string Check() const;
};

// A line: pings [begin, end) of the trajectory.
struct LineSegment {
  int begin = 0;
  int end = 0;
};

struct LineSplitResult {
  std::vector<LineSegment> lines;    // in time order
  std::vector<LineSegment> dropped;  // runs too short to be lines
  int turning_pings = 0;             // pings cut out as part of turns
  int gaps = 0;                      // time gaps longer than max_time_gap_s
};

// Splits `nav` (time increasing). Throws std::invalid_argument when `options` is invalid.
LineSplitResult SplitLines(const Trajectory& nav, const LineSplitOptions& options = {});

}  // namespace sss::xtf
