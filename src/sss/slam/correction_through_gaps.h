#pragma once
// Corrected navigation for every recorded ping, also for those that were not in the pose graph
// (turns cut out between lines, time gaps, runs too short to be lines).
//
// A ping in the graph takes its corrected pose unchanged. Every other ping takes its recorded
// pose moved by the correction of the graph pings around it. The correction at a graph ping k is
// the rigid horizontal transform that takes its recorded pose r_k to its corrected pose c_k,
//   T_k(p) = c_k + R(dyaw_k) (p - r_k),   dyaw_k = yaw(c_k) - yaw(r_k)   (north/east plane),
// with additive offsets of depth, roll and pitch beside it. It rotates the track that follows
// about the corrected ping, as a heading error rotates dead reckoning about where it began.
// Between two graph pings a and b (e.g. the end of one line and the start of the next) a ping
// p at time t, s = (t - t_a) / (t_b - t_a), is placed at
//   (1 - s) T_a(p) + s T_b(p),   yaw = yaw(p) + dyaw_a + s * wrap(dyaw_b - dyaw_a),
// the depth, roll and pitch offsets likewise linear in s. Both ends are met exactly; the blend
// does not depend on where the world origin is; and a step of the result is at most the
// recorded step plus |T_b(p) - T_a(p)| / (pings between a and b), so the corrected track has no
// jump where a line ends. Pings before the first or after the last graph ping keep the nearest
// one's correction. Altitude and speed stay as recorded.

#include <string>
#include <vector>

#include "sss/core/ping_index.h"
#include "sss/core/survey.h"

namespace sss::slam {

struct CorrectionThroughGapsOptions {
  // A corrected pose belongs to the recorded ping whose time is within this of its own, s. XTF
  // pings are >= 10 ms apart (the XTF clock), and the times of a run's trajectory are the
  // recorded ones, so any value well below 5 ms pairs each pose with its own ping.
  double time_tolerance_s = 1e-3;

  // Empty when valid, else a description of the first invalid field.
  std::string Check() const;
};

// How a ping's corrected navigation was found.
enum class PingCorrection {
  kInGraph,       // the ping's own corrected pose
  kInterpolated,  // between two graph pings (turn, gap, short run)
  kHeld,          // before the first or after the last graph ping: the nearest one's correction
  kRecorded       // no corrected pose matches any ping: as recorded
};

struct EveryPingNavigation {
  Trajectory nav;                     // one entry per recorded ping, same order and times
  std::vector<PingCorrection> how;    // per ping
  std::vector<PingIndex> graph_ping;  // per ping: its pose in `corrected`, or {-1, -1}
  int in_graph = 0;                   // pings with kInGraph
  int interpolated = 0;               // pings with kInterpolated
  int held = 0;                       // pings with kHeld
  int recorded = 0;                   // pings with kRecorded (all or none)
  // Corrected poses whose time matches no recorded ping (another file of the survey, or a
  // trajectory of another recording), or a ping already matched: ignored.
  int corrected_unmatched = 0;
};

// The corrected navigation of every ping of `recorded` (every ping of a recording, in time
// order, time strictly increasing: e.g. sss::xtf::XtfSurveyReport::navigation) from the pose
// graph's trajectories `corrected` (one per swath, e.g. trajectory_slam.csv), paired by time.
// With no corrected pose matching a ping, the result is `recorded`, every ping kRecorded.
// Throws std::invalid_argument when `recorded` is not in strictly increasing time or `options`
// is invalid.
EveryPingNavigation CorrectedNavigationForEveryPing(
    const Trajectory& recorded, const std::vector<Trajectory>& corrected,
    const CorrectionThroughGapsOptions& options = {});

// The largest horizontal distance between consecutive pings of `nav`, m (0 for < 2 pings).
double MaxHorizontalStep(const Trajectory& nav);

}  // namespace sss::slam
