// sss-slam export-xtf RUN_DIR --source ORIGINAL.xtf --out CORRECTED.xtf: a copy of a recorded XTF
// file with its navigation replaced by the corrected trajectory of a run, for every ping: those
// not in the trajectory (turns, gaps) move with the correction of its neighbouring pings
// (sss/slam/correction_through_gaps.h).
// sss-slam write-xtf SURVEY --out FILE.xtf: a survey folder (e.g. a simulated one) as XTF.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "sss/core/error.h"
#include "sss/io/survey_io.h"
#include "sss/io/trajectory_csv.h"
#include "sss/slam/correction_through_gaps.h"
#include "sss/xtf/xtf_survey.h"
#include "sss/xtf/xtf_writer.h"
#include "survey_input.h"

namespace sss::app {
namespace {

namespace fs = std::filesystem;

struct ExportArgs {
  std::string run_dir;
  std::string source;
  std::string out;
  std::string trajectory;  // default RUN_DIR/trajectory_slam.csv
  std::string survey;      // survey folder whose survey.json holds the origin
};

// The geodetic origin stored in `survey_json` (docs/formats.md); nullopt when the file is absent.
std::optional<GeodeticOrigin> OriginFromSurveyJson(const fs::path& survey_json) {
  if (!fs::is_regular_file(survey_json)) return std::nullopt;
  std::ifstream in(survey_json);
  const nlohmann::json json = nlohmann::json::parse(in, nullptr, false);
  if (json.is_discarded()) throw InputError(survey_json.string(), "", "invalid JSON");
  if (!json.contains("origin") || !json["origin"].is_object()) {
    throw InputError(survey_json.string(), "origin",
                     "missing: a geodetic origin is needed to write latitude/longitude");
  }
  const nlohmann::json& o = json["origin"];
  for (const char* key : {"latitude_deg", "longitude_deg", "height_m"}) {
    if (!o.contains(key) || !o[key].is_number())
      throw InputError(survey_json.string(), std::string("origin.") + key, "expected a number");
  }
  return GeodeticOrigin{o["latitude_deg"].get<double>(), o["longitude_deg"].get<double>(),
                        o["height_m"].get<double>()};
}

int RunExport(const ExportArgs& args) {
  const fs::path trajectory_path =
      args.trajectory.empty() ? fs::path(args.run_dir) / "trajectory_slam.csv" : fs::path(args.trajectory);
  if (!fs::is_regular_file(trajectory_path))
    throw InputError(trajectory_path.string(), "", "missing file: expected the run's corrected trajectory CSV");
  if (fs::exists(args.out) && fs::equivalent(args.out, args.source))
    throw InputError(args.out, "--out", "is the source file; write the corrected copy elsewhere");
  const std::vector<Trajectory> trajectories = io::ReadTrajectoryCsv(trajectory_path, {});

  std::string origin_from;
  std::optional<GeodeticOrigin> origin;
  if (!args.survey.empty()) {
    origin = OriginFromSurveyJson(fs::path(args.survey) / "survey.json");
    if (!origin) throw InputError(args.survey, "--survey", "no survey.json in this folder");
    origin_from = (fs::path(args.survey) / "survey.json").string();
  } else if ((origin = OriginFromSurveyJson(fs::path(args.run_dir) / "survey.json"))) {
    origin_from = (fs::path(args.run_dir) / "survey.json").string();
  } else {
    origin_from = "the first fix of " + args.source + " (as import sets it)";
  }

  // The recorded navigation of every ping, turns included, in the trajectory's world frame (the
  // first valid fix when no origin is given: the rule import uses); the trajectory's correction
  // is carried through the pings it does not hold.
  xtf::XtfSurveyOptions read_options;
  read_options.origin = origin;
  xtf::XtfSurveyReport read_report;
  const Survey recorded = xtf::SurveyFromXtf(xtf::ReadXtf(args.source), read_options, &read_report);
  origin = recorded.origin;
  const slam::EveryPingNavigation every_ping =
      slam::CorrectedNavigationForEveryPing(read_report.navigation, trajectories);

  const xtf::XtfNavigationExportReport report =
      xtf::WriteXtfWithNavigation(args.source, args.out, {every_ping.nav}, *origin);
  std::printf("export-xtf: wrote %s: navigation of %d of %d ping(s) replaced from %s (origin from %s): "
              "%d in the trajectory, %d between its pings (turns, gaps) and %d before or after it corrected "
              "as their neighbours; %d ping(s) the reader does not use kept as recorded\n",
              args.out.c_str(), report.pings_updated, report.pings_in_file, trajectory_path.c_str(),
              origin_from.c_str(), every_ping.in_graph, every_ping.interpolated, every_ping.held,
              report.pings_unchanged);
  std::vector<std::string> notes;
  for (const std::string& w : report.warnings) notes.push_back(args.source + ": " + w);
  if (every_ping.in_graph == 0) {
    notes.push_back("no ping time of the source is in the trajectory: is it the right file? Navigation kept as "
                    "recorded");
  } else if (every_ping.corrected_unmatched > 0) {
    notes.push_back(fmt::format("{} pose(s) of the trajectory match no ping of the source (other files of the "
                                "survey?)",
                                every_ping.corrected_unmatched));
  }
  PrintNotes(notes);
  return 0;
}

struct WriteArgs {
  std::string survey;
  std::string out;
};

int RunWrite(const WriteArgs& args) {
  const Survey survey = io::ReadSurvey(args.survey);
  if (!survey.origin)
    throw InputError((fs::path(args.survey) / "survey.json").string(), "origin",
                     "missing: XTF needs a geodetic origin for latitude/longitude");
  xtf::WriteXtf(survey, args.out);
  std::printf("write-xtf: wrote %s: %d pings of %zu swath(s), 2 channels x %d float32 samples\n",
              args.out.c_str(), survey.NumPings(), survey.swaths.size(), survey.sonar.bins_per_side);
  return 0;
}

}  // namespace

CommandRunner RegisterExportXtf(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  app.add_option("run_dir", args->run_dir, "run folder holding trajectory_slam.csv")->required()->check(CLI::ExistingDirectory);
  app.add_option("--source", args->source, "the original XTF file")->required()->check(CLI::ExistingFile);
  app.add_option("--out", args->out, "the corrected copy to write")->required();
  app.add_option("--trajectory", args->trajectory, "trajectory CSV to use instead of RUN_DIR/trajectory_slam.csv")
      ->check(CLI::ExistingFile);
  app.add_option("--survey", args->survey,
                 "survey folder whose survey.json holds the world origin; default RUN_DIR/survey.json, else the source's first fix")
      ->check(CLI::ExistingDirectory);
  return [args] { return RunExport(*args); };
}

CommandRunner RegisterWriteXtf(CLI::App& app) {
  auto args = std::make_shared<WriteArgs>();
  app.add_option("survey", args->survey, "survey folder")->required()->check(CLI::ExistingDirectory);
  app.add_option("--out", args->out, "XTF file to write")->required();
  return [args] { return RunWrite(*args); };
}

}  // namespace sss::app
