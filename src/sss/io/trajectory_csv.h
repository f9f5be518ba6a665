#pragma once
// The trajectory CSV schema, used for every trajectory (logged DR navigation, truth, SLAM output):
// a header line, then one row per ping with the columns
//   swath,ping,time,x,y,z,roll,pitch,yaw,altitude,speed
// world NED position (x north, y east, z down), m; Euler ZYX angles, rad; time, s (survey
// clock); altitude above the seabed, m; speed over ground, m/s. See docs/formats.md.

#include <filesystem>
#include <vector>

#include "sss/core/ping_index.h"
#include "sss/core/survey.h"
#include "sss/io/csv.h"

namespace sss::io {

// Whether the altitude and speed columns must be present.
enum class AltitudeSpeedColumns {
  kOptional,  // absent columns read as 0
  kRequired,  // absent columns are an InputError
};

// Whether swath k must start after swath k - 1 ended.
enum class SwathTimeOrder {
  kAny,            // only time within a swath must increase
  kChronological,  // the first ping of swath k is after the last ping of swath k - 1
};

struct TrajectoryCsvOptions {
  // Treatment of the altitude and speed columns.
  AltitudeSpeedColumns altitude_speed = AltitudeSpeedColumns::kOptional;
  // If >= 0, the number of swaths: a swath index >= it is an error, and the result has exactly
  // this many entries (swaths without rows are empty). If -1, the result has max index + 1.
  int expected_swaths = -1;
  // Cross-swath time order check.
  SwathTimeOrder swath_time_order = SwathTimeOrder::kAny;
};

// The column names in written order.
const std::vector<std::string>& TrajectoryCsvColumns();

// Writes one row per ping, swath by swath, numbers in shortest exact form. Atomic (temp file +
// rename); throws sss::InputError when `path` cannot be written.
void WriteTrajectoryCsv(const std::filesystem::path& path,
                        const std::vector<Trajectory>& per_swath);

// The columns of trajectory_slam_all.csv, in written order: those above, then
//   in_graph,graph_swath,graph_ping
// (1 and the ping's swath and ping index in trajectory_slam.csv when the ping was in the pose
// graph; 0, -1, -1 for turn and gap pings).
const std::vector<std::string>& EveryPingTrajectoryCsvColumns();

// Writes trajectory_slam_all.csv: every ping of the recording(s), in time order, as the one
// trajectory swath 0 (ping = the index over every ping), so ReadTrajectoryCsv reads it back as
// one trajectory; `graph_ping` (one per ping) fills the last three columns. Atomic; throws
// std::invalid_argument when the sizes differ, sss::InputError when `path` cannot be written.
void WriteEveryPingTrajectoryCsv(const std::filesystem::path& path, const Trajectory& every_ping,
                                 const std::vector<PingIndex>& graph_ping);

// Reads a trajectory CSV; columns are found by header name in any order, extra columns are
// ignored. Rows are grouped by swath index; within a swath ping indices must run 0, 1, 2, ... in
// file order, values must be finite and time strictly increasing. Violations throw
// sss::InputError naming the file and line.
std::vector<Trajectory> ReadTrajectoryCsv(const std::filesystem::path& path,
                                          const TrajectoryCsvOptions& options = {});
// The same for an already parsed table.
std::vector<Trajectory> ParseTrajectoryCsv(const CsvTable& table,
                                           const TrajectoryCsvOptions& options = {});

}  // namespace sss::io
