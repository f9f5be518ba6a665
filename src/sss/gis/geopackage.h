#pragma once
// The run's GeoPackage (docs/formats.md, "GIS outputs"): the same layers as the GeoJSON files,
// one table each, EPSG:4326 (longitude, latitude), written with GDAL's GPKG driver.

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "sss/gis/layers.h"

namespace sss::gis {

struct GeoPackageOptions {
  // The layers' gpkg_contents.last_change, "YYYY-MM-DDTHH:MM:SS.SSSZ" (UTC); empty: the time of
  // writing (GDAL's default). With it set, the same layers give a byte-identical file.
  std::string last_change_utc;

  // "" when valid, else what is wrong.
  std::string Check() const;
};

// Writes `layers` (point or line string tables with their fields, in order, with spatial
// indices) to a GeoPackage at `path`: built in a temporary sibling and renamed over `path` at
// the end, so `path` never holds half a file. Throws sss::InputError naming `path` (with GDAL's
// message) when the file cannot be written, std::invalid_argument for invalid options or a
// feature whose values do not match its layer's fields.
void WriteGeoPackage(const std::filesystem::path& path, const std::vector<Layer>& layers,
                     const GeoPackageOptions& options = {});

// run.gpkg: TrajectoryLayers(trajectories, frame) followed by
// LoopClosureLayer(closures, closure_trajectory, frame).
void WriteRunGeoPackage(const std::filesystem::path& path,
                        const std::vector<NamedTrajectory>& trajectories,
                        std::span<const slam::LoopClosure> closures,
                        std::span<const Trajectory> closure_trajectory,
                        const geo::LocalFrame& frame, const GeoPackageOptions& options = {});

}  // namespace sss::gis
