// The GIS outputs (sss/gis): GeoJSON and GeoPackage written, then read back with GDAL/OGR.

#include <gdal_priv.h>
#include <gtest/gtest.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <cmath>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/io_test_util.h"
#include "sss/gis/geojson.h"
#include "sss/gis/geopackage.h"
#include "sss/gis/layers.h"

namespace sss::gis {
namespace {

namespace fs = std::filesystem;
using io::testing::Contains;
using io::testing::InputErrorMessage;
using io::testing::ReadText;
using io::testing::ScratchDir;

constexpr double kPi = std::numbers::pi;
constexpr double kDegTolerance = 1e-8;  // ~1 mm

GeodeticOrigin Origin() {
  GeodeticOrigin origin;
  origin.latitude_deg = 59.0;
  origin.longitude_deg = 18.0;
  origin.height_m = 2.0;
  return origin;
}

PingNav Ping(double time_s, double north_m, double east_m, double down_m, double yaw_rad) {
  PingNav p;
  p.time_s = time_s;
  p.position_m = {north_m, east_m, down_m};
  p.rpy_rad = {0.01, -0.02, yaw_rad};
  p.altitude_m = 8.5;
  p.speed_mps = 1.5;
  return p;
}

// Swath 0: 3 pings from the origin heading east; swath 1: 4 pings 1000 m north heading west.
std::vector<Trajectory> DrTrajectory() {
  return {{Ping(100.0, 0.0, 0.0, 12.0, kPi / 2), Ping(101.0, 0.0, 10.0, 12.5, kPi / 2),
           Ping(102.0, 0.0, 20.0, 13.0, kPi / 2)},
          {Ping(200.0, 1000.0, 0.0, 12.0, -kPi / 2), Ping(201.0, 1000.0, -10.0, 12.0, -kPi / 2),
           Ping(202.0, 1000.0, -20.0, 12.0, -kPi / 2), Ping(203.0, 1000.0, -30.0, 12.0, -kPi / 2)}};
}

// The DR moved 3 m north and 4 m east.
std::vector<Trajectory> SlamTrajectory() {
  std::vector<Trajectory> slam = DrTrajectory();
  for (Trajectory& swath : slam) {
    for (PingNav& p : swath) p.position_m += Eigen::Vector3d(3.0, 4.0, 0.0);
  }
  return slam;
}

std::vector<slam::LoopClosure> Closures() {
  slam::LoopClosure accepted;
  accepted.swath_a = 0, accepted.ping_a = 2, accepted.swath_b = 1, accepted.ping_b = 1;
  accepted.a_from_b.translation() = Eigen::Vector3d(1000.0, -30.0, 0.5);
  accepted.covariance.diagonal() << 0.04, 0.09, 0.16, 1e-4, 4e-4, 9e-4;
  accepted.matches = 17;
  accepted.disagreement_before_m = 3.5;
  accepted.disagreement_after_m = 0.25;
  slam::LoopClosure rejected = accepted;
  rejected.ping_a = 0, rejected.ping_b = 3;
  rejected.outcome = slam::ProblemOutcome::kInconsistentWithDr;
  rejected.covariance(0, 0) = -1.0;  // no usable variance: written as null
  return {accepted, rejected};
}

struct DatasetCloser {
  void operator()(GDALDataset* dataset) const { GDALClose(GDALDataset::ToHandle(dataset)); }
};
using DatasetPtr = std::unique_ptr<GDALDataset, DatasetCloser>;

DatasetPtr OpenVector(const fs::path& path) {
  GDALAllRegister();
  return DatasetPtr(GDALDataset::FromHandle(
      GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
}

using FeaturePtr = std::unique_ptr<OGRFeature, decltype(&OGRFeature::DestroyFeature)>;

// All features of `layer`, in order.
std::vector<FeaturePtr> Features(OGRLayer* layer) {
  std::vector<FeaturePtr> features;
  layer->ResetReading();
  while (OGRFeature* f = layer->GetNextFeature())
    features.emplace_back(f, &OGRFeature::DestroyFeature);
  return features;
}

// The first feature of `features` whose fields have the given values, or nullptr.
const OGRFeature* Find(const std::vector<FeaturePtr>& features,
                       const std::map<std::string, std::string>& fields) {
  for (const FeaturePtr& f : features) {
    bool all = true;
    for (const auto& [name, value] : fields) {
      const int index = f->GetFieldIndex(name.c_str());
      all = all && index >= 0 && f->IsFieldSetAndNotNull(index) &&
            value == f->GetFieldAsString(index);
    }
    if (all) return f.get();
  }
  return nullptr;
}

fs::path Files(const fs::path& dir, int* count) {
  *count = 0;
  fs::path last;
  for (const auto& entry : fs::directory_iterator(dir)) ++*count, last = entry.path();
  return last;
}

// Checks the ping point of DR swath 1, ping 0 (1000 m north of the origin, heading west) in a
// layer read back by GDAL: position, lon/lat order, attributes.
void ExpectNorthPing(const std::vector<FeaturePtr>& features) {
  const OGRFeature* f = Find(features, {{"trajectory", "dr"}, {"swath", "1"}, {"ping", "0"}});
  ASSERT_NE(f, nullptr);
  const OGRGeometry* geometry = f->GetGeometryRef();
  ASSERT_NE(geometry, nullptr);
  ASSERT_EQ(wkbFlatten(geometry->getGeometryType()), wkbPoint);
  const auto* point = geometry->toPoint();
  const geo::LocalFrame frame(Origin());
  const GeodeticOrigin expected = frame.ToGeodetic(Eigen::Vector3d(1000.0, 0.0, 12.0));
  EXPECT_NEAR(point->getX(), expected.longitude_deg, kDegTolerance);
  EXPECT_NEAR(point->getY(), expected.latitude_deg, kDegTolerance);
  // Lon first: due north of the origin, the longitude stays, the latitude grows (~0.009 deg).
  EXPECT_NEAR(point->getX(), 18.0, kDegTolerance);
  EXPECT_NEAR(point->getY(), 59.0 + 1000.0 / 111'000.0, 2e-4);
  EXPECT_DOUBLE_EQ(f->GetFieldAsDouble("time_s"), 200.0);
  EXPECT_DOUBLE_EQ(f->GetFieldAsDouble("depth_m"), 10.0);  // z 12 m, origin height 2 m
  EXPECT_DOUBLE_EQ(f->GetFieldAsDouble("altitude_m"), 8.5);
  EXPECT_NEAR(f->GetFieldAsDouble("heading_deg"), 270.0, 1e-12);
  EXPECT_NEAR(f->GetFieldAsDouble("roll_deg"), 0.01 * 180.0 / kPi, 1e-12);
  EXPECT_NEAR(f->GetFieldAsDouble("pitch_deg"), -0.02 * 180.0 / kPi, 1e-12);
  EXPECT_DOUBLE_EQ(f->GetFieldAsDouble("speed_mps"), 1.5);
}

// The east-heading ping of DR swath 0, ping 1: 10 m east of the origin, heading 90 deg.
void ExpectEastPing(const std::vector<FeaturePtr>& features) {
  const OGRFeature* f = Find(features, {{"trajectory", "dr"}, {"swath", "0"}, {"ping", "1"}});
  ASSERT_NE(f, nullptr);
  EXPECT_NEAR(f->GetFieldAsDouble("heading_deg"), 90.0, 1e-12);
  const auto* point = f->GetGeometryRef()->toPoint();
  const GeodeticOrigin expected =
      geo::LocalFrame(Origin()).ToGeodetic(Eigen::Vector3d(0.0, 10.0, 12.5));
  EXPECT_NEAR(point->getX(), expected.longitude_deg, kDegTolerance);
  EXPECT_NEAR(point->getY(), expected.latitude_deg, kDegTolerance);
  EXPECT_GT(point->getX(), 18.0);  // east: larger longitude
}

TEST(GisLayersTest, HeadingIsCompassDegreesClockwiseFromNorth) {
  EXPECT_DOUBLE_EQ(HeadingDeg(0.0), 0.0);
  EXPECT_DOUBLE_EQ(HeadingDeg(kPi / 2), 90.0);  // body x pointing east
  EXPECT_DOUBLE_EQ(HeadingDeg(kPi), 180.0);
  EXPECT_DOUBLE_EQ(HeadingDeg(-kPi / 2), 270.0);  // west
  EXPECT_DOUBLE_EQ(HeadingDeg(-1e-18), 0.0);      // never 360
  EXPECT_NEAR(HeadingDeg(2 * kPi + 0.1), 0.1 * 180.0 / kPi, 1e-9);
}

TEST(GisLayersTest, LayersAndFeatureCounts) {
  const geo::LocalFrame frame(Origin());
  const std::vector<Trajectory> dr = DrTrajectory();
  std::vector<Trajectory> with_short_swaths = dr;
  with_short_swaths.push_back({Ping(300.0, 5.0, 5.0, 5.0, 0.0)});  // 1 ping: a point, no line
  with_short_swaths.push_back({});
  const std::vector<Layer> layers = TrajectoryLayers({{"dr", with_short_swaths}}, frame);
  ASSERT_EQ(layers.size(), 2u);
  EXPECT_EQ(layers[0].name, "trajectory_dr");
  EXPECT_EQ(layers[0].geometry, GeometryType::kLineString);
  EXPECT_EQ(layers[0].features.size(), 2u);
  EXPECT_EQ(layers[1].name, "trajectory_dr_pings");
  EXPECT_EQ(layers[1].geometry, GeometryType::kPoint);
  EXPECT_EQ(layers[1].features.size(), 8u);
  EXPECT_THROW(TrajectoryLayers({{"DR run", dr}}, frame), std::invalid_argument);

  std::vector<slam::LoopClosure> closures = Closures();
  closures[1].ping_b = 4;  // swath 1 has 4 pings
  EXPECT_THROW(LoopClosureLayer(closures, dr, frame), std::invalid_argument);
}

TEST(GeoJsonTest, TrajectoriesFeatureCollectionIsRfc7946LonLat) {
  const geo::LocalFrame frame(Origin());
  const std::vector<Trajectory> dr = DrTrajectory(), slam = SlamTrajectory();
  const std::string text = TrajectoriesGeoJson({{"dr", dr}, {"slam", slam}}, frame);
  const nlohmann::json json = nlohmann::json::parse(text);
  EXPECT_EQ(json["type"], "FeatureCollection");
  EXPECT_FALSE(json.contains("crs"));
  ASSERT_EQ(json["features"].size(), 2u * (2 + 7));
  // First the DR swath lines, then the DR pings, then the same for SLAM.
  const nlohmann::json& line = json["features"][1];
  EXPECT_EQ(line["geometry"]["type"], "LineString");
  EXPECT_EQ(line["properties"]["trajectory"], "dr");
  EXPECT_EQ(line["properties"]["swath"], 1);
  EXPECT_EQ(line["properties"]["pings"], 4);
  EXPECT_EQ(line["properties"]["first_time_s"], 200.0);
  EXPECT_EQ(line["properties"]["last_time_s"], 203.0);
  ASSERT_EQ(line["geometry"]["coordinates"].size(), 4u);
  const nlohmann::json& first = line["geometry"]["coordinates"][0];
  EXPECT_NEAR(first[0].get<double>(), 18.0, kDegTolerance);  // [lon, lat]
  EXPECT_GT(first[1].get<double>(), 59.008);
  const nlohmann::json& slam_ping = json["features"][2 + 7 + 2];
  EXPECT_EQ(slam_ping["geometry"]["type"], "Point");
  EXPECT_EQ(slam_ping["properties"]["trajectory"], "slam");
  EXPECT_EQ(slam_ping["properties"]["ping"], 0);
  const GeodeticOrigin expected = frame.ToGeodetic(Eigen::Vector3d(3.0, 4.0, 12.0));
  EXPECT_NEAR(slam_ping["geometry"]["coordinates"][0].get<double>(), expected.longitude_deg, 1e-9);
  EXPECT_NEAR(slam_ping["geometry"]["coordinates"][1].get<double>(), expected.latitude_deg, 1e-9);
  // Deterministic: the same input gives the same text.
  EXPECT_EQ(text, TrajectoriesGeoJson({{"dr", dr}, {"slam", slam}}, frame));
}

// The text is written directly, not through nlohmann::json's document model as before: the same
// document, numbers in that model's layout with the shortest digits that read back exactly.
TEST(GeoJsonTest, TextIsTheJsonLibrarysDocumentWithShortestNumbers) {
  using OrderedJson = nlohmann::ordered_json;
  // Numbers whose Grisu2 digits (the model's) are the shortest: there the text is byte for byte
  // the model's dump.
  const std::vector<double> numbers = {0.0, -0.0, 1.0, -2.5, 0.1, 1234.0, 3.141592653589793, 1e15, 9.99e14,
                                       1e16, 1.5e16, 123456789012345.6, 1e-4, 1.5e-4, 1e-5, 2.5e-7, 5e-324,
                                       1.7976931348623157e308, 2.2250738585072014e-308, 100.0, 0.30000000000000004,
                                       -1e21, 6.02214076e23, 59.008123456, -122.123456789, 1e-9, 17.000000001};
  Layer points{"points", GeometryType::kPoint, {{"x", FieldType::kReal}, {"n", FieldType::kInteger},
                                                {"label \"q\"", FieldType::kString}}, {}};
  Layer lines{"lines", GeometryType::kLineString, {}, {}};
  for (size_t k = 0; k < numbers.size(); ++k) {
    const LonLat position{numbers[k] / 1e3, numbers[(k + 7) % numbers.size()] / 1e4};
    points.features.push_back({{position}, {numbers[k], static_cast<int>(k) - 5,
                                            std::string(k % 2 ? "a\"b\\c\n" : "s\xc3\xa4") + std::to_string(k)}});
  }
  points.features.push_back({{{18.0, 59.0}}, {std::nan(""), -2147483647 - 1, std::string()}});
  lines.features.push_back({{{18.0, 59.0}, {18.5, 59.25}, {-0.0, 1e-12}}, {}});
  // Positions of a survey (1e-9 deg steps), where Grisu2 sometimes gives 17 digits.
  Layer pings{"pings", GeometryType::kPoint, {{"t", FieldType::kReal}}, {}};
  for (int k = 0; k < 20000; ++k)
    pings.features.push_back({{{11.45 + k * 3.7e-8, 58.25 + k * 4.6e-6}}, {1000.0 + k * 0.05}});

  // The document model, as the writer built it before.
  auto model = [](const std::vector<const Layer*>& layers) {
    auto position = [](const LonLat& p) {
      return OrderedJson::array({std::round(p.longitude_deg * 1e9) / 1e9, std::round(p.latitude_deg * 1e9) / 1e9});
    };
    std::string text = R"({"type":"FeatureCollection","name":"mixed","features":[)";
    bool first = true;
    for (const Layer* layer : layers)
      for (const Feature& feature : layer->features) {
        OrderedJson json;
        json["type"] = "Feature";
        OrderedJson geometry;
        if (layer->geometry == GeometryType::kPoint) {
          geometry["type"] = "Point";
          geometry["coordinates"] = position(feature.positions[0]);
        } else {
          geometry["type"] = "LineString";
          OrderedJson coordinates = OrderedJson::array();
          for (const LonLat& p : feature.positions) coordinates.push_back(position(p));
          geometry["coordinates"] = coordinates;
        }
        json["geometry"] = geometry;
        OrderedJson properties = OrderedJson::object();
        for (size_t k = 0; k < layer->fields.size(); ++k) {
          const FieldValue& v = feature.values[k];
          const std::string& key = layer->fields[k].name;
          if (const double* d = std::get_if<double>(&v)) properties[key] = std::isfinite(*d) ? OrderedJson(*d) : OrderedJson(nullptr);
          else if (const int* i = std::get_if<int>(&v)) properties[key] = *i;
          else properties[key] = std::get<std::string>(v);
        }
        json["properties"] = properties;
        text += first ? "\n" : ",\n";
        text += json.dump();
        first = false;
      }
    return text + "\n]}\n";
  };
  EXPECT_EQ(GeoJson({points, lines}, "mixed"), model({&points, &lines}));
  const std::string text = GeoJson({points, lines, pings}, "mixed");
  const std::string before = model({&points, &lines, &pings});
  EXPECT_EQ(OrderedJson::parse(text), OrderedJson::parse(before));  // the same document, every number exact
  EXPECT_LT(text.size(), before.size());                            // some of Grisu2's 17 digits are fewer here
  const OrderedJson parsed = OrderedJson::parse(text);
  for (size_t k = 0; k < numbers.size(); ++k)
    EXPECT_EQ(parsed["features"][k]["properties"]["x"].get<double>(), numbers[k]) << k;
}

// The trajectories written to their file one trajectory and a megabyte at a time are
// TrajectoriesGeoJson's text, byte for byte, for a text of several megabytes (flushed many times)
// and for a tiny one; a file that cannot be made names itself and leaves nothing behind.
TEST(GeoJsonTest, FileWrittenInPiecesIsTheText) {
  const ScratchDir scratch;
  const geo::LocalFrame frame(Origin());
  std::vector<Trajectory> long_dr(3);
  for (int s = 0; s < 3; ++s)
    for (int p = 0; p < 4000; ++p)
      long_dr[s].push_back(Ping(100.0 + p, 50.0 * s, 0.1 * p, 12.0 + 0.001 * p, s % 2 ? -kPi / 2 : kPi / 2));
  std::vector<Trajectory> long_slam = long_dr;  // (const below)
  for (Trajectory& swath : long_slam)
    for (PingNav& p : swath) p.position_m += Eigen::Vector3d(0.3, -0.2, 0.0);
  const std::vector<Trajectory> dr = DrTrajectory(), slam = SlamTrajectory();
  using Pair = std::pair<const std::vector<Trajectory>*, const std::vector<Trajectory>*>;
  for (const Pair& pair : {Pair{&long_dr, &long_slam}, Pair{&dr, &slam}}) {
    const std::vector<Trajectory>* a = pair.first;
    const std::vector<Trajectory>* b = pair.second;
    const std::string text = TrajectoriesGeoJson({{"dr", *a}, {"slam", *b}}, frame);
    WriteTrajectoriesGeoJsonFile(scratch.path() / "t.geojson", {{"dr", *a}, {"slam", *b}}, frame);
    EXPECT_EQ(ReadText(scratch.path() / "t.geojson"), text) << text.size() << " bytes";
    if (a == &long_dr) {
      EXPECT_GT(text.size(), 4u << 20);  // flushed several times
    }
  }
  const fs::path blocked = scratch.path() / "t.geojson" / "x.geojson";  // a file is in the way
  EXPECT_TRUE(Contains(InputErrorMessage([&] { WriteTrajectoriesGeoJsonFile(blocked, {{"dr", dr}}, frame); }),
                       blocked.string()));
  int files = 0;
  Files(scratch.path(), &files);
  EXPECT_EQ(files, 1);
}

TEST(GeoJsonTest, FilesReadBackWithGdal) {
  const ScratchDir scratch;
  const geo::LocalFrame frame(Origin());
  const std::vector<Trajectory> dr = DrTrajectory(), slam = SlamTrajectory();
  const std::vector<slam::LoopClosure> closures = Closures();
  WriteGeoJsonFile(scratch.path() / "trajectories.geojson",
                   TrajectoriesGeoJson({{"dr", dr}, {"slam", slam}}, frame));
  WriteGeoJsonFile(scratch.path() / "loop_closures.geojson",
                   LoopClosuresGeoJson(closures, slam, frame));

  const DatasetPtr trajectories = OpenVector(scratch.path() / "trajectories.geojson");
  ASSERT_NE(trajectories, nullptr);
  ASSERT_EQ(trajectories->GetLayerCount(), 1);
  OGRLayer* layer = trajectories->GetLayer(0);
  EXPECT_STREQ(layer->GetName(), "trajectories");
  const std::vector<FeaturePtr> features = Features(layer);
  ASSERT_EQ(features.size(), 18u);
  int lines = 0;
  for (const FeaturePtr& f : features) {
    lines += wkbFlatten(f->GetGeometryRef()->getGeometryType()) == wkbLineString;
  }
  EXPECT_EQ(lines, 4);
  ExpectNorthPing(features);
  ExpectEastPing(features);
  const OGRSpatialReference* srs = layer->GetSpatialRef();
  ASSERT_NE(srs, nullptr);
  EXPECT_STREQ(srs->GetAuthorityCode(nullptr), "4326");

  const DatasetPtr closure_file = OpenVector(scratch.path() / "loop_closures.geojson");
  ASSERT_NE(closure_file, nullptr);
  const std::vector<FeaturePtr> closure_features = Features(closure_file->GetLayer(0));
  ASSERT_EQ(closure_features.size(), 2u);
  const OGRFeature* rejected = Find(closure_features, {{"outcome", "inconsistent_with_dr"}});
  ASSERT_NE(rejected, nullptr);
  EXPECT_TRUE(rejected->IsFieldNull(rejected->GetFieldIndex("sigma_x_m")));
}

TEST(GeoPackageTest, RunGeoPackageReadsBackWithGdal) {
  const ScratchDir scratch;
  const fs::path path = scratch.path() / "run.gpkg";
  const geo::LocalFrame frame(Origin());
  const std::vector<Trajectory> dr = DrTrajectory(), slam = SlamTrajectory();
  WriteRunGeoPackage(path, {{"dr", dr}, {"slam", slam}}, Closures(), slam, frame);

  int files = 0;
  EXPECT_EQ(Files(scratch.path(), &files), path);  // no temporary or journal left
  EXPECT_EQ(files, 1);
  const DatasetPtr dataset = OpenVector(path);
  ASSERT_NE(dataset, nullptr);
  EXPECT_STREQ(dataset->GetDriver()->GetDescription(), "GPKG");
  const std::map<std::string, std::pair<OGRwkbGeometryType, std::size_t>> expected = {
      {"trajectory_dr", {wkbLineString, 2}},
      {"trajectory_dr_pings", {wkbPoint, 7}},
      {"trajectory_slam", {wkbLineString, 2}},
      {"trajectory_slam_pings", {wkbPoint, 7}},
      {"loop_closures", {wkbLineString, 2}}};
  ASSERT_EQ(dataset->GetLayerCount(), static_cast<int>(expected.size()));
  for (const auto& [name, type_and_count] : expected) {
    OGRLayer* layer = dataset->GetLayerByName(name.c_str());
    ASSERT_NE(layer, nullptr) << name;
    EXPECT_EQ(wkbFlatten(layer->GetGeomType()), type_and_count.first) << name;
    EXPECT_EQ(Features(layer).size(), type_and_count.second) << name;
    const OGRSpatialReference* srs = layer->GetSpatialRef();
    ASSERT_NE(srs, nullptr) << name;
    EXPECT_STREQ(srs->GetAuthorityCode(nullptr), "4326") << name;
  }

  OGRLayer* pings = dataset->GetLayerByName("trajectory_dr_pings");
  const OGRFeatureDefn* definition = pings->GetLayerDefn();
  EXPECT_EQ(definition->GetFieldDefn(definition->GetFieldIndex("time_s"))->GetType(), OFTReal);
  EXPECT_EQ(definition->GetFieldDefn(definition->GetFieldIndex("swath"))->GetType(), OFTInteger);
  EXPECT_EQ(definition->GetFieldDefn(definition->GetFieldIndex("ping"))->GetType(), OFTInteger);
  EXPECT_EQ(definition->GetFieldDefn(definition->GetFieldIndex("heading_deg"))->GetType(), OFTReal);
  const std::vector<FeaturePtr> ping_features = Features(pings);
  ExpectNorthPing(ping_features);
  ExpectEastPing(ping_features);

  // The accepted closure: from SLAM swath 0 ping 2 to swath 1 ping 1, with its fields.
  const std::vector<FeaturePtr> closures = Features(dataset->GetLayerByName("loop_closures"));
  const OGRFeature* accepted = Find(closures, {{"outcome", "accepted"}});
  ASSERT_NE(accepted, nullptr);
  EXPECT_EQ(accepted->GetFieldAsInteger("swath_a"), 0);
  EXPECT_EQ(accepted->GetFieldAsInteger("ping_a"), 2);
  EXPECT_EQ(accepted->GetFieldAsInteger("swath_b"), 1);
  EXPECT_EQ(accepted->GetFieldAsInteger("ping_b"), 1);
  EXPECT_EQ(accepted->GetFieldAsInteger("matches"), 17);
  EXPECT_DOUBLE_EQ(accepted->GetFieldAsDouble("x_m"), 1000.0);
  EXPECT_DOUBLE_EQ(accepted->GetFieldAsDouble("y_m"), -30.0);
  EXPECT_DOUBLE_EQ(accepted->GetFieldAsDouble("sigma_y_m"), 0.3);
  EXPECT_DOUBLE_EQ(accepted->GetFieldAsDouble("sigma_yaw_rad"), 0.03);
  EXPECT_DOUBLE_EQ(accepted->GetFieldAsDouble("disagreement_after_m"), 0.25);
  const auto* segment = accepted->GetGeometryRef()->toLineString();
  ASSERT_EQ(segment->getNumPoints(), 2);
  const GeodeticOrigin a = frame.ToGeodetic(slam[0][2].position_m);
  const GeodeticOrigin b = frame.ToGeodetic(slam[1][1].position_m);
  EXPECT_NEAR(segment->getX(0), a.longitude_deg, kDegTolerance);
  EXPECT_NEAR(segment->getY(0), a.latitude_deg, kDegTolerance);
  EXPECT_NEAR(segment->getX(1), b.longitude_deg, kDegTolerance);
  EXPECT_NEAR(segment->getY(1), b.latitude_deg, kDegTolerance);
}

TEST(GeoPackageTest, FixedLastChangeGivesIdenticalFiles) {
  const ScratchDir scratch;
  const geo::LocalFrame frame(Origin());
  const std::vector<Trajectory> dr = DrTrajectory();
  GeoPackageOptions options;
  options.last_change_utc = "2020-01-01T00:00:00.000Z";
  WriteRunGeoPackage(scratch.path() / "a.gpkg", {{"dr", dr}}, Closures(), dr, frame, options);
  WriteRunGeoPackage(scratch.path() / "b.gpkg", {{"dr", dr}}, Closures(), dr, frame, options);
  EXPECT_TRUE(ReadText(scratch.path() / "a.gpkg") == ReadText(scratch.path() / "b.gpkg"));
  EXPECT_TRUE(Contains(ReadText(scratch.path() / "a.gpkg"), "2020-01-01T00:00:00.000Z"));

  options.last_change_utc = "yesterday";
  EXPECT_THROW(WriteRunGeoPackage(scratch.path() / "c.gpkg", {{"dr", dr}}, {}, dr, frame, options),
               std::invalid_argument);
}

TEST(GeoPackageTest, ParentIsAFileIsAnInputErrorNamingTheFile) {
  const ScratchDir scratch;
  const fs::path blocker = scratch.path() / "not_a_dir";
  io::testing::WriteText(blocker, "x");
  const geo::LocalFrame frame(Origin());
  const std::vector<Trajectory> dr = DrTrajectory();
  const fs::path gpkg = blocker / "run.gpkg";
  const std::string message = InputErrorMessage([&] {
    WriteRunGeoPackage(gpkg, {{"dr", dr}}, {}, dr, frame);
  });
  EXPECT_TRUE(Contains(message, gpkg.string()));
  const fs::path geojson = blocker / "trajectories.geojson";
  const std::string geojson_message = InputErrorMessage([&] {
    WriteGeoJsonFile(geojson, TrajectoriesGeoJson({{"dr", dr}}, frame));
  });
  EXPECT_TRUE(Contains(geojson_message, geojson.string()));
  int files = 0;
  EXPECT_EQ(Files(scratch.path(), &files), blocker);  // nothing else was created
  EXPECT_EQ(files, 1);
}

TEST(GeoPackageTest, ReplacesAnExistingFile) {
  const ScratchDir scratch;
  const fs::path path = scratch.path() / "run.gpkg";
  io::testing::WriteText(path, "old");
  const geo::LocalFrame frame(Origin());
  const std::vector<Trajectory> dr = DrTrajectory();
  WriteRunGeoPackage(path, {{"dr", dr}}, {}, dr, frame);
  const DatasetPtr dataset = OpenVector(path);
  ASSERT_NE(dataset, nullptr);
  EXPECT_EQ(dataset->GetLayerCount(), 3);
  EXPECT_EQ(Features(dataset->GetLayerByName("loop_closures")).size(), 0u);
}

}  // namespace
}  // namespace sss::gis
