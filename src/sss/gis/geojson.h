#pragma once
// RFC 7946 GeoJSON of a run's trajectories and loop closures (docs/formats.md, "GIS outputs"):
// a FeatureCollection, positions [longitude, latitude] in WGS 84 degrees rounded to 1e-9 deg
// (0.1 mm), no "crs" member; a foreign member "name" (GDAL reads it as the layer name). One
// feature per line; the text depends only on the input (byte-deterministic).

#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sss/gis/layers.h"

namespace sss::gis {

// The features of all `layers`, in order, each with its layer's fields as properties.
std::string GeoJson(const std::vector<Layer>& layers, const std::string& name);

// trajectories.geojson: TrajectoryLayers(trajectories, frame) as one FeatureCollection named
// "trajectories" (per trajectory: its swath line strings, then its ping points).
std::string TrajectoriesGeoJson(const std::vector<NamedTrajectory>& trajectories,
                                const geo::LocalFrame& frame);

// The same written to `path` atomically, one trajectory's layers at a time and a megabyte of text
// at a time (`campaign`'s file is 74 MB), byte for byte TrajectoriesGeoJson's text. Throws
// sss::InputError naming `path` when it cannot be written.
void WriteTrajectoriesGeoJsonFile(const std::filesystem::path& path, const std::vector<NamedTrajectory>& trajectories,
                                  const geo::LocalFrame& frame);

// loop_closures.geojson: LoopClosureLayer(closures, trajectory, frame), named "loop_closures".
std::string LoopClosuresGeoJson(std::span<const slam::LoopClosure> closures,
                                std::span<const Trajectory> trajectory,
                                const geo::LocalFrame& frame);

// Writes `geojson` to `path` atomically; throws sss::InputError naming `path` when it cannot.
void WriteGeoJsonFile(const std::filesystem::path& path, std::string_view geojson);

}  // namespace sss::gis
