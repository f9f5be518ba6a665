#include "xtf_args.h"

#include "commands.h"

namespace sss::app {

void AddXtfOptions(CLI::App& app, XtfArgs& args) {
  xtf::LineSplitOptions& split = args.options.line_split;
  app.add_option("--frequency", args.frequency,
                 "XTF: side-scan channel pair when the file has two (low|high frequency); default low")
      ->check(CLI::IsMember({"low", "high"}));
  app.add_option("--navigation", args.navigation,
                 "XTF: position source: auto (ping headers, navigation packets where a ping has none), "
                 "header, packets; default auto")
      ->check(CLI::IsMember({"auto", "header", "packets"}));
  app.add_option("--altitude", args.altitude,
                 "XTF: altitude source: auto (the file's when plausible, else bottom tracking), file, "
                 "bottom-track; default auto")
      ->check(CLI::IsMember({"auto", "file", "bottom-track"}));
  app.add_option("--split", args.split, "XTF: cut the recording into lines at turns and gaps (turns) or not (none); default turns")
      ->check(CLI::IsMember({"turns", "none"}));
  app.add_option("--turn-window", split.turn_window_s, "XTF: window over which the heading change is measured, s; default 20")
      ->check(PositiveNumber());
  app.add_option("--max-turn", args.max_turn_deg, "XTF: heading change over the window that marks a turn, deg; default 30")
      ->check(PositiveNumber());
  app.add_option("--crs", args.crs,
                 "XTF: projected CRS of files with easting/northing navigation (NavUnits 0), e.g. EPSG:32632; "
                 "default none (such files are refused)");
  app.add_option("--max-gap", split.max_time_gap_s, "XTF: a longer pause between pings ends a line, s; default 5")
      ->check(PositiveNumber());
  app.add_option("--min-line", split.min_line_duration_s, "XTF: shorter lines are dropped, s; default 10")
      ->check(NonNegativeNumber());
  app.add_option("--min-line-pings", split.min_line_pings, "XTF: lines with fewer pings are dropped; default 20")
      ->check(CLI::Range(2, 1 << 30));
}

}  // namespace sss::app
