#include "sss/io/trajectory_csv.h"

#include <fmt/format.h>

#include <stdexcept>

#include "sss/core/error.h"
#include "sss/io/atomic_file.h"

namespace sss::io {
namespace {

struct Columns {
  int swath, ping, time, x, y, z, roll, pitch, yaw;
  int altitude = -1, speed = -1;  // -1 when absent and optional
};

Columns FindColumns(const CsvTable& table, const TrajectoryCsvOptions& options) {
  Columns c{};
  c.swath = table.RequireColumn("swath");
  c.ping = table.RequireColumn("ping");
  c.time = table.RequireColumn("time");
  c.x = table.RequireColumn("x");
  c.y = table.RequireColumn("y");
  c.z = table.RequireColumn("z");
  c.roll = table.RequireColumn("roll");
  c.pitch = table.RequireColumn("pitch");
  c.yaw = table.RequireColumn("yaw");
  if (options.altitude_speed == AltitudeSpeedColumns::kRequired) {
    c.altitude = table.RequireColumn("altitude");
    c.speed = table.RequireColumn("speed");
  } else {
    c.altitude = table.FindColumn("altitude");
    c.speed = table.FindColumn("speed");
  }
  return c;
}

std::string Line(int line) { return fmt::format("line {}", line); }

// Line numbers of each swath's first and last row, for the cross-swath order check.
struct SwathLines {
  int first = 0;
  int last = 0;
};

void CheckChronological(const CsvTable& table, const std::vector<Trajectory>& per_swath,
                        const std::vector<SwathLines>& lines) {
  int previous = -1;
  for (std::size_t k = 0; k < per_swath.size(); ++k) {
    if (per_swath[k].empty()) continue;
    if (previous >= 0 && per_swath[k].front().time_s <= per_swath[previous].back().time_s) {
      throw InputError(
          table.file(), Line(lines[k].first),
          fmt::format("swath {} starts at {} s, not after swath {} ended at {} s (line {})", k,
                      FormatCsvNumber(per_swath[k].front().time_s), previous,
                      FormatCsvNumber(per_swath[previous].back().time_s), lines[previous].last));
    }
    previous = static_cast<int>(k);
  }
}

}  // namespace

const std::vector<std::string>& TrajectoryCsvColumns() {
  static const std::vector<std::string> columns = {
      "swath", "ping", "time", "x", "y", "z", "roll", "pitch", "yaw", "altitude", "speed"};
  return columns;
}

void WriteTrajectoryCsv(const std::filesystem::path& path,
                        const std::vector<Trajectory>& per_swath) {
  CsvWriter writer(TrajectoryCsvColumns());
  for (std::size_t swath = 0; swath < per_swath.size(); ++swath) {
    const Trajectory& trajectory = per_swath[swath];
    for (std::size_t ping = 0; ping < trajectory.size(); ++ping) {
      const PingNav& nav = trajectory[ping];
      writer.Add(static_cast<int>(swath)).Add(static_cast<int>(ping)).Add(nav.time_s);
      for (int i = 0; i < 3; ++i) writer.Add(nav.position_m[i]);
      for (int i = 0; i < 3; ++i) writer.Add(nav.rpy_rad[i]);
      writer.Add(nav.altitude_m).Add(nav.speed_mps);
      writer.EndRow();
    }
  }
  WriteFileAtomically(path, writer.text());
}

const std::vector<std::string>& EveryPingTrajectoryCsvColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c = TrajectoryCsvColumns();
    c.insert(c.end(), {"in_graph", "graph_swath", "graph_ping"});
    return c;
  }();
  return columns;
}

void WriteEveryPingTrajectoryCsv(const std::filesystem::path& path, const Trajectory& every_ping,
                                 const std::vector<PingIndex>& graph_ping) {
  if (graph_ping.size() != every_ping.size()) {
    throw std::invalid_argument("WriteEveryPingTrajectoryCsv: one graph index per ping expected");
  }
  CsvWriter writer(EveryPingTrajectoryCsvColumns());
  for (std::size_t ping = 0; ping < every_ping.size(); ++ping) {
    const PingNav& nav = every_ping[ping];
    writer.Add(0).Add(static_cast<int>(ping)).Add(nav.time_s);
    for (int i = 0; i < 3; ++i) writer.Add(nav.position_m[i]);
    for (int i = 0; i < 3; ++i) writer.Add(nav.rpy_rad[i]);
    writer.Add(nav.altitude_m).Add(nav.speed_mps);
    const PingIndex& k = graph_ping[ping];
    writer.Add(k.Valid() ? 1 : 0).Add(k.Valid() ? k.swath : -1).Add(k.Valid() ? k.ping : -1);
    writer.EndRow();
  }
  WriteFileAtomically(path, writer.text());
}

std::vector<Trajectory> ReadTrajectoryCsv(const std::filesystem::path& path,
                                          const TrajectoryCsvOptions& options) {
  return ParseTrajectoryCsv(CsvTable::Read(path), options);
}

std::vector<Trajectory> ParseTrajectoryCsv(const CsvTable& table,
                                           const TrajectoryCsvOptions& options) {
  const Columns c = FindColumns(table, options);
  std::vector<Trajectory> per_swath(std::max(options.expected_swaths, 0));
  std::vector<SwathLines> lines(per_swath.size());
  for (const CsvRow& row : table.rows()) {
    const int swath = table.Int(row, c.swath);
    if (swath < 0) {
      throw InputError(table.file(), Line(row.line),
                       fmt::format("column 'swath': expected an index >= 0, got {}", swath));
    }
    if (options.expected_swaths >= 0 && swath >= options.expected_swaths) {
      throw InputError(
          table.file(), Line(row.line),
          fmt::format("unknown swath {} (the survey has {})", swath, options.expected_swaths));
    }
    if (swath >= static_cast<int>(per_swath.size())) {
      per_swath.resize(swath + 1);
      lines.resize(swath + 1);
    }
    Trajectory& trajectory = per_swath[swath];
    const int ping = table.Int(row, c.ping);
    if (ping != static_cast<int>(trajectory.size())) {
      throw InputError(table.file(), Line(row.line),
                       fmt::format("swath {}: expected ping {} (pings run 0, 1, 2, ... in order), "
                                   "got {}",
                                   swath, trajectory.size(), ping));
    }
    PingNav nav;
    nav.time_s = table.FiniteDouble(row, c.time);
    nav.position_m = {table.FiniteDouble(row, c.x), table.FiniteDouble(row, c.y),
                      table.FiniteDouble(row, c.z)};
    nav.rpy_rad = {table.FiniteDouble(row, c.roll), table.FiniteDouble(row, c.pitch),
                   table.FiniteDouble(row, c.yaw)};
    nav.altitude_m = c.altitude >= 0 ? table.FiniteDouble(row, c.altitude) : 0.0;
    nav.speed_mps = c.speed >= 0 ? table.FiniteDouble(row, c.speed) : 0.0;
    if (!trajectory.empty() && nav.time_s <= trajectory.back().time_s) {
      throw InputError(
          table.file(), Line(row.line),
          fmt::format("time {} s is not after the previous ping's {} s",
                      FormatCsvNumber(nav.time_s), FormatCsvNumber(trajectory.back().time_s)));
    }
    if (trajectory.empty()) lines[swath].first = row.line;
    lines[swath].last = row.line;
    trajectory.push_back(nav);
  }
  if (options.swath_time_order == SwathTimeOrder::kChronological) {
    CheckChronological(table, per_swath, lines);
  }
  return per_swath;
}

}  // namespace sss::io
