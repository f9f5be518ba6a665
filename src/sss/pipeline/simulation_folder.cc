#include "sss/pipeline/simulation_folder.h"

#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "sss/geo/local_frame.h"
#include "sss/io/csv.h"
#include "sss/io/fixes_csv.h"
#include "sss/io/gdal_util.h"
#include "sss/io/survey_io.h"
#include "sss/sim/sim_config.h"
#include "sss/viz/preview.h"

namespace sss::pipeline {
namespace {

std::string EncodePng(const cv::Mat& image, const std::string& what) {
  std::vector<uchar> buffer;
  io::RegisterGdalAndCodecsOnce();
  if (!cv::imencode(".png", image, buffer)) throw std::runtime_error("cannot encode " + what);
  return std::string(buffer.begin(), buffer.end());
}

// truth/fix_errors.csv (docs/formats.md): what each fix of fixes.csv got wrong, row by row.
std::string FixErrorsCsvText(const sim::SimulationResult& result) {
  io::CsvWriter csv({"time", "source", "error_north_m", "error_east_m", "outlier"});
  for (size_t i = 0; i < result.fixes.size(); ++i) {
    const sim::FixTruth& truth = result.fix_truth[i];
    csv.Add(result.fixes[i].time_s).AddText(result.fixes[i].source);
    csv.Add(truth.error_m.x()).Add(truth.error_m.y()).Add(truth.outlier ? 1 : 0).EndRow();
  }
  return csv.text();
}

// What the simulation produced; deterministic (no timings), so identical runs give identical files.
nlohmann::json ReportJson(const sim::SimulationResult& result) {
  const sim::SimulationReport& r = result.report;
  nlohmann::json j;
  j["pings"] = r.pings;
  j["swaths"] = result.survey.swaths.size();
  j["glitch_pings"] = r.glitch_pings;
  j["seabed"] = {{"trawl_marks", r.trawl_marks}, {"boulders", r.boulders}, {"debris", r.debris},
                 {"rows", result.seabed.bathymetry.Rows()}, {"cols", result.seabed.bathymetry.Cols()},
                 {"cell_size_m", result.seabed.bathymetry.cell_size_m}};
  j["dead_reckoning"] = {{"distance_m", r.drift.distance_m},
                         {"final_error_m", r.drift.final_error_m},
                         {"final_error_percent", r.drift.final_error_percent},
                         {"rms_error_m", r.drift.rms_error_m},
                         {"max_error_m", r.drift.max_error_m}};
  j["correspondences_per_pair"] = CorrespondencesPerPair(result.survey);
  if (!result.fixes.empty()) {  // only then, so that surveys without fixes keep their report
    const FixCounts counts = CountFixes(result);
    j["fixes"] = {{"per_source", counts.per_source}, {"outliers", counts.outliers}};
  }
  return j;
}

}  // namespace

// Correspondence counts per swath pair, "a-b" -> count.
std::map<std::string, int> CorrespondencesPerPair(const Survey& survey) {
  std::map<std::string, int> counts;
  if (!survey.truth) return counts;
  for (const Correspondence& c : survey.truth->correspondences)
    ++counts[fmt::format("{}-{}", c.swath_a, c.swath_b)];
  return counts;
}

FixCounts CountFixes(const sim::SimulationResult& result) {
  FixCounts counts;
  for (size_t i = 0; i < result.fixes.size(); ++i) {
    ++counts.per_source[result.fixes[i].source];
    counts.outliers += result.fix_truth[i].outlier ? 1 : 0;
  }
  return counts;
}

void WriteSimulationFolder(const sim::SimulationResult& result, const sim::SimulatorOptions& options,
                           const std::filesystem::path& out, const SimulationFolderOptions& folder,
                           const std::function<void(const std::string&, double)>& progress) {
  io::SurveyWriteOptions write;
  write.extra_text_files["simulation.yaml"] = sim::SimulatorConfigYaml(options);
  if (folder.previews) {
    if (progress) progress("previews", 0.95);
    for (const Swath& swath : result.survey.swaths)
      write.extra_text_files["previews/" + swath.name + ".png"] =
          EncodePng(viz::RenderWaterfallPreview(swath.waterfall), swath.name);
    const std::vector<Trajectory> dead_reckoning = LoggedNavigation(result.survey);
    viz::SeabedMapOptions map_options;
    map_options.max_size_px = folder.map_size_px;
    const cv::Mat map = viz::RenderSeabedMap(
        result.seabed.bathymetry, result.seabed.reflectivity,
        {{"truth", cv::Scalar(60, 200, 60), result.survey.truth->trajectory},
         {"dead reckoning", cv::Scalar(40, 40, 230), dead_reckoning}},
        map_options);
    write.extra_text_files["previews/seabed_map.png"] = EncodePng(map, "seabed map");
  }
  if (progress) progress("writing", 0.97);
  write.extra_text_files["truth/simulation_report.json"] = ReportJson(result).dump(2) + "\n";
  if (!result.fixes.empty()) {
    const geo::LocalFrame frame(*result.survey.origin);
    write.extra_text_files["fixes.csv"] = io::FixesCsvText(result.fixes, frame);
    write.extra_text_files["truth/fix_errors.csv"] = FixErrorsCsvText(result);
  }
  io::WriteSurvey(result.survey, out, write);
}

}  // namespace sss::pipeline
