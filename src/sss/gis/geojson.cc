#include "sss/gis/geojson.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "sss/io/atomic_file.h"

namespace sss::gis {
namespace {

using Json = nlohmann::ordered_json;  // members in written order: "type" first

// 1e-9 deg is 0.1 mm on the ground; the rounding keeps the text short without losing anything a
// GIS can show.
double RoundDegrees(double deg) { return std::round(deg * 1e9) / 1e9; }

Json Position(const LonLat& p) {
  return Json::array({RoundDegrees(p.longitude_deg), RoundDegrees(p.latitude_deg)});
}

Json Geometry(GeometryType type, const std::vector<LonLat>& positions) {
  Json geometry;
  if (type == GeometryType::kPoint) {
    geometry["type"] = "Point";
    geometry["coordinates"] = Position(positions.at(0));
  } else {
    geometry["type"] = "LineString";
    Json coordinates = Json::array();
    for (const LonLat& p : positions) coordinates.push_back(Position(p));
    geometry["coordinates"] = std::move(coordinates);
  }
  return geometry;
}

Json Value(const FieldValue& value) {
  if (const double* d = std::get_if<double>(&value)) {
    return std::isfinite(*d) ? Json(*d) : Json(nullptr);
  }
  if (const int* i = std::get_if<int>(&value)) return Json(*i);
  return Json(std::get<std::string>(value));
}

}  // namespace

std::string GeoJson(const std::vector<Layer>& layers, const std::string& name) {
  std::string text =
      R"({"type":"FeatureCollection","name":)" + Json(name).dump() + R"(,"features":[)";
  bool first = true;
  for (const Layer& layer : layers) {
    for (const Feature& feature : layer.features) {
      Json json;
      json["type"] = "Feature";
      json["geometry"] = Geometry(layer.geometry, feature.positions);
      Json properties = Json::object();
      for (std::size_t k = 0; k < layer.fields.size(); ++k) {
        properties[layer.fields[k].name] = Value(feature.values.at(k));
      }
      json["properties"] = std::move(properties);
      text += first ? "\n" : ",\n";
      text += json.dump();
      first = false;
    }
  }
  text += "\n]}\n";
  return text;
}

std::string TrajectoriesGeoJson(const std::vector<NamedTrajectory>& trajectories,
                                const geo::LocalFrame& frame) {
  return GeoJson(TrajectoryLayers(trajectories, frame), "trajectories");
}

std::string LoopClosuresGeoJson(std::span<const slam::LoopClosure> closures,
                                std::span<const Trajectory> trajectory,
                                const geo::LocalFrame& frame) {
  return GeoJson({LoopClosureLayer(closures, trajectory, frame)}, "loop_closures");
}

void WriteGeoJsonFile(const std::filesystem::path& path, std::string_view geojson) {
  io::WriteFileAtomically(path, geojson);
}

}  // namespace sss::gis
