// sss-slam: one binary, a table of subcommands.
//
// Exit codes: 0 success, 2 bad input or usage (one line naming the file, the record or line, and
// what was expected), 1 internal failure.

#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include <CLI/CLI.hpp>
#include <spdlog/cfg/env.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "commands.h"
#include "sss/core/error.h"
#include "sss/core/huge_pages.h"

int main(int argc, char** argv) {
  // Logs go to stderr; SPDLOG_LEVEL=debug shows more.
  spdlog::set_default_logger(spdlog::stderr_color_mt("sss"));
  spdlog::set_pattern("%^%l%$: %v");
  spdlog::cfg::load_env_levels();
  sss::UseHugePagesForLargeImages();  // fewer page faults on the large images (sss/core/huge_pages.h)

  CLI::App app{"sss-slam: side-scan sonar SLAM - corrected trajectories and mosaics from SSS surveys"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("sss-slam 0.1.0"));
  struct Entry {
    const char* name;
    const char* help;
    sss::app::CommandRunner (*registrar)(CLI::App&);
  };
  const Entry commands[] = {
      {"simulate", "simulate a side-scan survey with ground truth", &sss::app::RegisterSimulate},
      {"info", "summarise XTF or JSF files: sonar, channels, pings, navigation, lines, problems", &sss::app::RegisterInfo},
      {"import", "convert XTF or JSF files into a survey folder (one swath per line)", &sss::app::RegisterImport},
      {"export-xtf", "copy an XTF file with its navigation replaced by a run's corrected trajectory", &sss::app::RegisterExportXtf},
      {"write-xtf", "write a survey folder (e.g. simulated) as an XTF file", &sss::app::RegisterWriteXtf},
      {"preview", "draw waterfall previews of XTF/JSF files or survey folders", &sss::app::RegisterPreview},
      {"canonical", "write canonical images (ground range, corrected intensity) and masks", &sss::app::RegisterCanonical},
      {"mosaic", "render a geo-referenced mosaic (PNG + GeoTIFF) and score its consistency", &sss::app::RegisterMosaic},
      {"match", "detect keypoints and match every overlapping swath pair", &sss::app::RegisterMatch},
      {"run", "all stages: matches, loop closures, pose graph -> corrected trajectory and mosaics", &sss::app::RegisterRun},
      {"evaluate", "measure a run against truth or annotations: ATE, RPE, landmark consistency, match quality -> metrics.json", &sss::app::RegisterEvaluate},
  };
  std::map<CLI::App*, sss::app::CommandRunner> runners;
  for (const Entry& entry : commands) {
    CLI::App* sub = app.add_subcommand(entry.name, entry.help);
    runners[sub] = entry.registrar(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "error: %s (see --help)\n", e.what());
    return 2;
  }
  try {
    for (auto& [sub, run] : runners)
      if (sub->parsed()) return run();
  } catch (const sss::InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return 1;
  }
  return 1;
}
