#include "sss/gis/geopackage.h"

#include <cpl_conv.h>
#include <cpl_string.h>
#include <gdal_priv.h>
#include <ogr_feature.h>
#include <ogr_geometry.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <functional>
#include <optional>
#include <regex>
#include <stdexcept>
#include <system_error>

#include "sss/core/error.h"
#include "sss/io/atomic_file.h"
#include "sss/io/gdal_util.h"

namespace sss::gis {
namespace {

namespace fs = std::filesystem;

// Sets a GDAL configuration option for this thread while in scope.
class ScopedThreadConfigOption {
 public:
  ScopedThreadConfigOption(const char* key, const std::string& value) : key_(key) {
    if (const char* old = CPLGetThreadLocalConfigOption(key, nullptr)) old_ = old;
    CPLSetThreadLocalConfigOption(key, value.c_str());
  }
  ~ScopedThreadConfigOption() {
    CPLSetThreadLocalConfigOption(key_, old_ ? old_->c_str() : nullptr);
  }
  ScopedThreadConfigOption(const ScopedThreadConfigOption&) = delete;
  ScopedThreadConfigOption& operator=(const ScopedThreadConfigOption&) = delete;

 private:
  const char* key_;
  std::optional<std::string> old_;
};

OGRFieldType OgrTypeOf(FieldType type) {
  switch (type) {
    case FieldType::kInteger:
      return OFTInteger;
    case FieldType::kReal:
      return OFTReal;
    case FieldType::kString:
      return OFTString;
  }
  return OFTString;
}

bool Matches(const FieldValue& value, FieldType type) {
  switch (type) {
    case FieldType::kInteger:
      return std::holds_alternative<int>(value);
    case FieldType::kReal:
      return std::holds_alternative<double>(value);
    case FieldType::kString:
      return std::holds_alternative<std::string>(value);
  }
  return false;
}

void CheckLayer(const Layer& layer) {
  for (const Feature& feature : layer.features) {
    const std::size_t positions = feature.positions.size();
    const bool geometry_ok =
        layer.geometry == GeometryType::kPoint ? positions == 1 : positions >= 2;
    bool values_ok = feature.values.size() == layer.fields.size();
    for (std::size_t k = 0; values_ok && k < layer.fields.size(); ++k) {
      values_ok = Matches(feature.values[k], layer.fields[k].type);
    }
    if (!geometry_ok || !values_ok) {
      throw std::invalid_argument("WriteGeoPackage: layer '" + layer.name +
                                  "': a feature's positions or values do not match the layer");
    }
  }
}

void SetField(OGRFeature* feature, int index, const FieldValue& value) {
  if (const double* d = std::get_if<double>(&value)) {
    if (std::isfinite(*d)) {
      feature->SetField(index, *d);
    } else {
      feature->SetFieldNull(index);
    }
  } else if (const int* i = std::get_if<int>(&value)) {
    feature->SetField(index, *i);
  } else {
    feature->SetField(index, std::get<std::string>(value).c_str());
  }
}

std::unique_ptr<OGRGeometry> GeometryOf(GeometryType type, const std::vector<LonLat>& positions) {
  if (type == GeometryType::kPoint) {
    return std::make_unique<OGRPoint>(positions[0].longitude_deg, positions[0].latitude_deg);
  }
  auto line = std::make_unique<OGRLineString>();
  line->setNumPoints(static_cast<int>(positions.size()));
  for (std::size_t i = 0; i < positions.size(); ++i) {
    line->setPoint(static_cast<int>(i), positions[i].longitude_deg, positions[i].latitude_deg);
  }
  return line;
}

// Adds one table to `dataset`; `fail` throws.
template <typename Fail>
void WriteLayer(GDALDataset* dataset, const Layer& layer, OGRSpatialReference& wgs84,
                const Fail& fail) {
  const OGRwkbGeometryType type = layer.geometry == GeometryType::kPoint ? wkbPoint : wkbLineString;
  // GDAL 3.6 takes a non-const SRS (it only references it).
  OGRLayer* table = dataset->CreateLayer(layer.name.c_str(), &wgs84, type, nullptr);
  if (table == nullptr) fail("cannot create layer " + layer.name);
  for (const Field& field : layer.fields) {
    OGRFieldDefn definition(field.name.c_str(), OgrTypeOf(field.type));
    if (table->CreateField(&definition) != OGRERR_NONE) {
      fail("cannot create field " + layer.name + "." + field.name);
    }
  }
  // One transaction per table: a transaction per feature (the default) is ~100x slower.
  if (table->StartTransaction() != OGRERR_NONE) fail("cannot start a transaction");
  for (const Feature& feature : layer.features) {
    OGRFeature row(table->GetLayerDefn());
    for (std::size_t k = 0; k < layer.fields.size(); ++k) {
      SetField(&row, static_cast<int>(k), feature.values[k]);
    }
    row.SetGeometryDirectly(GeometryOf(layer.geometry, feature.positions).release());
    if (table->CreateFeature(&row) != OGRERR_NONE) fail("cannot add a feature to " + layer.name);
  }
  if (table->CommitTransaction() != OGRERR_NONE) fail("cannot commit layer " + layer.name);
}

void RemoveSqliteSidecars(const fs::path& path) {
  std::error_code ignored;
  for (const char* suffix : {"-journal", "-wal", "-shm"}) {
    fs::remove(fs::path(path.string() + suffix), ignored);
  }
}

// Creates the GeoPackage at `temp_path`; GDAL errors become an InputError naming `path`.
void WriteWithGdal(const fs::path& temp_path, const fs::path& path, int count,
                   const std::function<std::vector<Layer>(int k)>& layers_of) {
  io::ScopedGdalErrors errors;
  auto fail = [&](const std::string& what) {
    throw InputError(path.string(), "", "cannot write GeoPackage: " + errors.Describe(what));
  };
  GDALDriver* driver = GetGDALDriverManager()->GetDriverByName("GPKG");
  if (driver == nullptr) fail("GDAL has no GPKG driver");
  OGRSpatialReference wgs84;
  if (wgs84.importFromEPSG(4326) != OGRERR_NONE) fail("cannot build EPSG:4326");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);  // x = longitude, y = latitude

  io::GdalDatasetPtr dataset(driver->Create(temp_path.c_str(), 0, 0, 0, GDT_Unknown, nullptr));
  if (dataset == nullptr) fail("GDAL cannot create the file (does the directory exist?)");
  for (int k = 0; k < count; ++k)  // the layers made a group at a time (the run's: per trajectory)
    for (const Layer& layer : layers_of(k)) {
      CheckLayer(layer);
      WriteLayer(dataset.get(), layer, wgs84, fail);
    }
  dataset.reset();  // GDALClose finalises the file; its errors are collected too
  if (errors.Failed()) fail("GDAL reported errors while writing");
}

}  // namespace

std::string GeoPackageOptions::Check() const {
  static const std::regex kTimestamp(R"(\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}\.\d{3}Z)");
  if (!last_change_utc.empty() && !std::regex_match(last_change_utc, kTimestamp)) {
    return "last_change_utc must be empty or YYYY-MM-DDTHH:MM:SS.SSSZ, got '" + last_change_utc +
           "'";
  }
  return "";
}

namespace {

// WriteGeoPackage of the layers `layers_of(k)`, k = 0 .. count - 1, each group made when written.
void WriteGeoPackageOf(const fs::path& path, int count, const std::function<std::vector<Layer>(int k)>& layers_of,
                       const GeoPackageOptions& options) {
  if (const std::string error = options.Check(); !error.empty()) {
    throw std::invalid_argument("WriteGeoPackage: " + error);
  }
  io::RegisterGdalAndCodecsOnce();
  std::optional<ScopedThreadConfigOption> timestamp;
  if (!options.last_change_utc.empty())
    timestamp.emplace("OGR_CURRENT_DATE", options.last_change_utc);
  io::WriteFileAtomicallyWith(path, [&](const fs::path& temp_path) {
    try {
      WriteWithGdal(temp_path, path, count, layers_of);
    } catch (...) {
      RemoveSqliteSidecars(temp_path);
      throw;
    }
    return true;
  });
}

}  // namespace

void WriteGeoPackage(const fs::path& path, const std::vector<Layer>& layers,
                     const GeoPackageOptions& options) {
  for (const Layer& layer : layers) CheckLayer(layer);
  WriteGeoPackageOf(path, 1, [&](int) { return layers; }, options);
}

void WriteRunGeoPackage(const fs::path& path, const std::vector<NamedTrajectory>& trajectories,
                        std::span<const slam::LoopClosure> closures,
                        std::span<const Trajectory> closure_trajectory,
                        const geo::LocalFrame& frame, const GeoPackageOptions& options) {
  // One trajectory's layers at a time (`campaign`'s ping points take ~50 MB per trajectory as layers).
  const int n = static_cast<int>(trajectories.size());
  WriteGeoPackageOf(path, n + 1, [&](int k) {
    return k < n ? TrajectoryLayers({trajectories[k]}, frame)
                 : std::vector<Layer>{LoopClosureLayer(closures, closure_trajectory, frame)};
  }, options);
}

}  // namespace sss::gis
