// sss-slam mosaic INPUT [--trajectory FILE | --truth] [--resolution M] --out BASE
// Writes BASE.png, BASE.tif (GeoTIFF), BASE_coverage.tif/.png and BASE.json; prints the mosaic
// consistency and the swath overlaps.

#include <chrono>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "front_end_args.h"
#include "geotiff_args.h"
#include "progress.h"
#include "survey_input.h"
#include "sss/core/error.h"
#include "sss/core/parallel.h"
#include "sss/image/footprint.h"
#include "sss/io/atomic_file.h"
#include "sss/mosaic/mosaic.h"
#include "sss/mosaic/mosaic_files.h"

namespace sss::app {
namespace {

namespace fs = std::filesystem;

struct MosaicArgs {
  SurveyInputArgs input;
  FrontEndArgs front_end;
  mosaic::MosaicOptions mosaic;
  io::GeoTiffOptions geotiff;
  mosaic::ConsistencyOptions consistency;
  std::string blend = "best-range";
  image::FootprintOptions footprint;
  std::string out;
};

std::string Base(const std::string& out) {
  fs::path base(out);
  const std::string ext = base.extension().string();
  if (ext == ".png" || ext == ".tif" || ext == ".tiff") base.replace_extension();
  return base.string();
}

int RunMosaic(MosaicArgs args) {
  const auto start = std::chrono::steady_clock::now();
  args.mosaic.blend = args.blend == "average" ? mosaic::Blend::kAverage : mosaic::Blend::kBestRange;
  if (const std::string e = args.mosaic.Check(); !e.empty()) throw InputError("", "", e);
  if (const std::string e = args.consistency.Check(); !e.empty()) throw InputError("", "", e);
  Progress progress;
  progress.Update("reading", 0.0);
  std::vector<std::string> notes;
  const Survey survey = LoadSurveyInput(args.input, &notes);
  std::string trajectory_label;
  const std::vector<Trajectory> trajectories = ChooseTrajectories(survey, args.input, &trajectory_label);
  const image::CanonicalOptions canonical_options = ResolveCanonicalOptions(args.front_end, survey);
  const BathymetryGrid* bathymetry = survey.bathymetry ? &*survey.bathymetry : nullptr;

  std::vector<image::SwathGeoreference> geos;
  std::vector<image::CanonicalSwath> canonical;
  for (size_t s = 0; s < survey.swaths.size(); ++s) {
    progress.Update("canonical images", 0.1 + 0.4 * s / survey.swaths.size());
    geos.push_back(image::MakeCanonicalGeoreference(trajectories[s], survey.sonar, canonical_options, bathymetry));
    canonical.push_back(image::MakeCanonical(survey.swaths[s], survey.sonar, geos.back(), canonical_options));
  }
  progress.Update("mosaic", 0.5);
  const mosaic::Mosaic m = mosaic::BuildMosaic(canonical, geos, args.mosaic);
  progress.Update("consistency", 0.8);
  const mosaic::ConsistencyReport consistency = mosaic::MeasureConsistency(m, args.consistency);
  const image::FootprintOptions& footprint_options = args.footprint;
  std::vector<std::vector<Eigen::Vector2d>> footprints;
  for (const image::SwathGeoreference& geo : geos) footprints.push_back(image::SwathFootprint(geo, footprint_options));
  const image::OverlapReport overlaps = image::MeasureOverlaps(footprints, footprint_options);

  progress.Update("writing", 0.9);
  const std::string base = Base(args.out);
  if (fs::path(base).has_parent_path()) io::CreateOutputFolder(fs::path(base).parent_path());
  const mosaic::WrittenMosaic written = mosaic::WriteMosaicFiles(base, m, survey, args.geotiff);

  nlohmann::json j;
  j["input"] = args.input.input;
  j["trajectory"] = trajectory_label;
  j["resolution_m"] = m.grid.resolution_m;
  j["grid"] = {{"rows", m.grid.rows}, {"cols", m.grid.cols}, {"north_max_m", m.grid.north_max_m},
               {"east_min_m", m.grid.east_min_m}};
  j["crs"] = written.has_crs ? "local transverse Mercator at the survey origin" : "none (the survey has no geodetic origin)";
  j["consistency"]["mean_ncc"] = consistency.mean_ncc;
  j["consistency"]["cell_m"] = args.mosaic.consistency_cell_m;
  for (const mosaic::PairConsistency& p : consistency.pairs)
    j["consistency"]["pairs"].push_back({{"swath_a", p.swath_a}, {"swath_b", p.swath_b},
                                         {"ncc", p.ncc}, {"shared_area_m2", p.shared_area_m2}});
  for (const image::SwathOverlap& o : overlaps.pairs)
    j["overlaps"].push_back({{"swath_a", o.swath_a}, {"swath_b", o.swath_b}, {"area_m2", o.area_m2},
                             {"fraction", o.fraction},
                             {"overlapping", o.fraction >= footprint_options.min_overlap_fraction}});
  io::WriteFileAtomically(base + ".json", j.dump(2) + "\n");
  progress.Done();

  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("mosaic: %zu swaths along the %s trajectory, %.2f m cells (%d x %d)\n", survey.swaths.size(),
              trajectory_label.c_str(), m.grid.resolution_m, m.grid.cols, m.grid.rows);
  std::printf("  wrote %s.png, %s.tif (GeoTIFF, %s), %s_coverage.tif/.png, %s.json\n", base.c_str(),
              base.c_str(), written.crs_description.c_str(), base.c_str(),
              base.c_str());
  std::printf("  consistency (NCC of overlapping swaths at %.1f m): %.3f over %d pairs\n", args.mosaic.consistency_cell_m,
              consistency.mean_ncc, consistency.scored_pairs);
  for (const mosaic::PairConsistency& p : consistency.pairs)
    std::printf("    %d-%d: NCC %.3f over %.0f m2\n", p.swath_a, p.swath_b, p.ncc, p.shared_area_m2);
  std::printf("  overlapping pairs (>= %.0f %% of the smaller footprint): %zu of %zu\n",
              100 * footprint_options.min_overlap_fraction,
              overlaps.Overlapping(footprint_options.min_overlap_fraction).size(),
              survey.swaths.size() * (survey.swaths.size() - 1) / 2);
  PrintNotes(notes);
  std::printf("  time: %.1f s\n", seconds);
  return 0;
}

}  // namespace

CommandRunner RegisterMosaic(CLI::App& app) {
  auto args = std::make_shared<MosaicArgs>();
  AddSurveyInputOptions(app, args->input);
  AddFrontEndOptions(app, args->front_end);
  app.add_option("--resolution", args->mosaic.resolution_m, "mosaic cell, m; default 0.25")
      ->check(PositiveNumber());
  app.add_option("--blend", args->blend,
                 "best-range (each cell from the swath seeing it nearest the preferred range) or "
                 "average; default best-range")
      ->check(CLI::IsMember({"best-range", "average"}));
  app.add_flag("--exclude-turns", [args](int64_t) { args->mosaic.turns = mosaic::TurnPings::kExclude; },
               "leave out pings masked as turns; default: turns are drawn");
  app.add_option("--min-overlap", args->footprint.min_overlap_fraction,
                 "swath pairs sharing at least this share of the smaller footprint overlap; default 0.05")
      ->check(Fraction());
  app.add_option("--consistency-cell", args->mosaic.consistency_cell_m,
                 "cell for the consistency score, m; default 1")
      ->check(PositiveNumber());
  AddGeoTiffOptions(app, args->geotiff);
  app.add_option("--threads", args->mosaic.threads, "worker threads, 0 = all cores; default 0")
      ->check(NonNegativeNumber());
  app.add_option("--out", args->out, "output base name: BASE.png, BASE.tif, BASE_coverage.*, BASE.json")
      ->required();
  return [args] {
    args->front_end.canonical.threads = args->mosaic.threads;
    args->geotiff.threads = args->mosaic.threads;
    BoundLibraryThreads(args->mosaic.threads);
    return RunMosaic(*args);
  };
}

}  // namespace sss::app
