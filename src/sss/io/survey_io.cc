#include "sss/io/survey_io.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/core/check.hpp>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <system_error>

#include "sss/core/error.h"
#include "sss/core/parallel.h"
#include "sss/io/atomic_file.h"
#include "sss/io/correspondences_csv.h"
#include "sss/io/csv.h"
#include "sss/io/gdal_util.h"
#include "sss/io/trajectory_csv.h"

namespace sss::io {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kFormat = "sss-slam-survey";
constexpr int kVersion = 1;
constexpr const char* kSurveyJson = "survey.json";
constexpr const char* kNavigation = "navigation.csv";
constexpr const char* kTruthTrajectory = "truth/trajectory.csv";
constexpr const char* kTruthCorrespondences = "truth/correspondences.csv";
constexpr const char* kBathymetry = "truth/bathymetry.tif";

// ------------------------------------------------------------------------------------------------
// Shared helpers.

// True for a non-empty relative path without "." or ".." components: it stays inside the folder.
bool IsInsideRelativePath(const fs::path& path) {
  if (path.empty() || !path.is_relative() || path.has_root_name()) return false;
  for (const fs::path& part : path) {
    if (part == ".." || part == "." || part.empty()) return false;
  }
  return true;
}

bool IsSafeSwathName(const std::string& name) {
  return !name.empty() && name != "." && name != ".." &&
         name.find_first_of("/\\") == std::string::npos;
}

std::string WaterfallPath(const std::string& swath_name) {
  return "waterfalls/" + swath_name + ".tif";
}

// First non-finite sample as (row, column), or (-1, -1).
std::pair<int, int> FirstNonFinite(const cv::Mat_<float>& image) {
  for (int row = 0; row < image.rows; ++row) {
    const float* samples = image[row];
    for (int col = 0; col < image.cols; ++col) {
      if (!std::isfinite(samples[col])) return {row, col};
    }
  }
  return {-1, -1};
}

// ------------------------------------------------------------------------------------------------
// Writing.

[[noreturn]] void Invalid(const std::string& what) {
  throw std::invalid_argument("WriteSurvey: " + what);
}

bool IsFiniteNav(const PingNav& nav) {
  return std::isfinite(nav.time_s) && nav.position_m.allFinite() && nav.rpy_rad.allFinite() &&
         std::isfinite(nav.altitude_m) && std::isfinite(nav.speed_mps);
}

// Checks what ReadSurvey will check, so that every written survey reads back.
void CheckTrajectory(const Trajectory& trajectory, const std::string& what) {
  for (std::size_t i = 0; i < trajectory.size(); ++i) {
    if (!IsFiniteNav(trajectory[i])) Invalid(fmt::format("{} ping {}: non-finite value", what, i));
    if (i > 0 && !(trajectory[i].time_s > trajectory[i - 1].time_s)) {
      Invalid(fmt::format("{} ping {}: time does not increase", what, i));
    }
  }
}

void CheckWritable(const Survey& survey) {
  if (const std::string problem = survey.sonar.Check(); !problem.empty())
    Invalid("sonar." + problem);
  std::set<std::string> names;
  for (std::size_t k = 0; k < survey.swaths.size(); ++k) {
    const Swath& swath = survey.swaths[k];
    const std::string what = fmt::format("swath {} ('{}')", k, swath.name);
    if (!IsSafeSwathName(swath.name)) Invalid(what + ": name must be a non-empty file name");
    if (!names.insert(swath.name).second) Invalid(what + ": duplicate name");
    if (swath.nav.empty()) Invalid(what + ": has no pings");
    if (swath.waterfall.rows != swath.NumPings() ||
        swath.waterfall.cols != survey.sonar.NumColumns()) {
      Invalid(fmt::format("{}: waterfall is {}x{}, expected {}x{} (pings x 2*bins_per_side)", what,
                          swath.waterfall.rows, swath.waterfall.cols, swath.NumPings(),
                          survey.sonar.NumColumns()));
    }
    if (FirstNonFinite(swath.waterfall).first >= 0) Invalid(what + ": non-finite waterfall sample");
    CheckTrajectory(swath.nav, what + " nav");
    if (k > 0 && !(swath.nav.front().time_s > survey.swaths[k - 1].nav.back().time_s)) {
      Invalid(what + ": starts before the previous swath ended");
    }
  }
  if (survey.origin) {
    const GeodeticOrigin& o = *survey.origin;
    if (!std::isfinite(o.latitude_deg) || !std::isfinite(o.longitude_deg) ||
        !std::isfinite(o.height_m)) {
      Invalid("origin: non-finite value");
    }
  }
  if (survey.bathymetry) {
    const BathymetryGrid& grid = *survey.bathymetry;
    if (!std::isfinite(grid.origin_north_m) || !std::isfinite(grid.origin_east_m) ||
        !std::isfinite(grid.cell_size_m) || grid.cell_size_m <= 0.0) {
      Invalid("bathymetry: origin must be finite and cell_size_m > 0");
    }
    if (grid.Empty()) Invalid("bathymetry: empty grid");
    if (FirstNonFinite(grid.depth_m).first >= 0) Invalid("bathymetry: non-finite depth");
  }
  if (survey.truth) {
    const GroundTruth& truth = *survey.truth;
    if (truth.trajectory.size() != survey.swaths.size()) {
      Invalid("truth.trajectory must have one trajectory per swath");
    }
    for (std::size_t k = 0; k < truth.trajectory.size(); ++k) {
      if (truth.trajectory[k].size() != survey.swaths[k].nav.size()) {
        Invalid(fmt::format("truth.trajectory[{}]: ping count differs from the swath's", k));
      }
      CheckTrajectory(truth.trajectory[k], fmt::format("truth.trajectory[{}]", k));
    }
    const int num_swaths = static_cast<int>(survey.swaths.size());
    for (std::size_t i = 0; i < truth.correspondences.size(); ++i) {
      const Correspondence& c = truth.correspondences[i];
      const auto inside = [&](int swath, double ping, double bin) {
        if (swath < 0 || swath >= num_swaths) return false;
        const cv::Mat_<float>& w = survey.swaths[swath].waterfall;
        return ping >= -0.5 && ping <= w.rows - 0.5 && bin >= -0.5 && bin <= w.cols - 0.5;
      };
      if (!inside(c.swath_a, c.ping_a, c.bin_a) || !inside(c.swath_b, c.ping_b, c.bin_b) ||
          !c.point_world_m.allFinite()) {
        Invalid(
            fmt::format("truth.correspondences[{}]: unknown swath, pixel outside the "
                        "waterfall or non-finite point",
                        i));
      }
    }
  }
}

Json Vector3Json(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

Json SonarJson(const SonarDescription& sonar) {
  Json j;
  j["model"] = sonar.model;
  j["frequency_hz"] = sonar.frequency_hz;
  j["horizontal_beam_width_rad"] = sonar.horizontal_beam_width_rad;
  j["vertical_beam_width_rad"] = sonar.vertical_beam_width_rad;
  j["depression_angle_rad"] = sonar.depression_angle_rad;
  j["max_range_m"] = sonar.max_range_m;
  j["bins_per_side"] = sonar.bins_per_side;
  j["sound_speed_mps"] = sonar.sound_speed_mps;
  j["ping_rate_hz"] = sonar.ping_rate_hz;
  j["port_lever_arm_m"] = Vector3Json(sonar.port_lever_arm_m);
  j["starboard_lever_arm_m"] = Vector3Json(sonar.starboard_lever_arm_m);
  return j;
}

Json SurveyJson(const Survey& survey) {
  Json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["name"] = survey.name;
  j["sonar"] = SonarJson(survey.sonar);
  if (survey.origin) {
    j["origin"] = {{"latitude_deg", survey.origin->latitude_deg},
                   {"longitude_deg", survey.origin->longitude_deg},
                   {"height_m", survey.origin->height_m}};
  }
  j["swaths"] = Json::array();
  for (const Swath& swath : survey.swaths) {
    j["swaths"].push_back({{"name", swath.name},
                           {"waterfall", WaterfallPath(swath.name)},
                           {"pings", swath.NumPings()}});
  }
  j["navigation"] = kNavigation;
  if (survey.bathymetry) {
    const BathymetryGrid& grid = *survey.bathymetry;
    j["bathymetry"] = {{"file", kBathymetry},
                       {"origin_north_m", grid.origin_north_m},
                       {"origin_east_m", grid.origin_east_m},
                       {"cell_size_m", grid.cell_size_m},
                       {"rows", grid.Rows()},
                       {"cols", grid.Cols()}};
  }
  if (survey.truth) {
    j["truth"] = {{"trajectory", kTruthTrajectory}, {"correspondences", kTruthCorrespondences}};
  }
  return j;
}

void WriteFloatTiff(const fs::path& path, const cv::Mat_<float>& image) {
  RegisterGdalAndCodecsOnce();
  WriteFileAtomicallyWith(path, [&](const fs::path& temp_path) {
    try {
      return cv::imwrite(temp_path.string(), image);
    } catch (const cv::Exception& error) {
      throw InputError(path.string(), "", std::string("cannot write TIFF: ") + error.what());
    }
  });
}

void CreateFolders(const fs::path& path) {
  std::error_code error;
  fs::create_directories(path, error);
  if (error) throw InputError(path.string(), "", "cannot create folder: " + error.message());
}

void WriteSurveyFiles(const Survey& survey, const fs::path& dir,
                      const SurveyWriteOptions& options) {
  std::set<fs::path> written = {kSurveyJson, kNavigation};
  CreateFolders(dir / "waterfalls");
  for (const Swath& swath : survey.swaths) {
    WriteFloatTiff(dir / WaterfallPath(swath.name), swath.waterfall);
    written.insert(WaterfallPath(swath.name));
  }
  std::vector<Trajectory> navigation;
  for (const Swath& swath : survey.swaths) navigation.push_back(swath.nav);
  WriteTrajectoryCsv(dir / kNavigation, navigation);
  if (survey.truth || survey.bathymetry) CreateFolders(dir / "truth");
  if (survey.truth) {
    WriteTrajectoryCsv(dir / kTruthTrajectory, survey.truth->trajectory);
    WriteCorrespondencesCsv(dir / kTruthCorrespondences, survey.truth->correspondences);
    written.insert(kTruthTrajectory);
    written.insert(kTruthCorrespondences);
  }
  if (survey.bathymetry) {
    WriteFloatTiff(dir / kBathymetry, survey.bathymetry->depth_m);
    written.insert(kBathymetry);
  }
  for (const auto& [relative, content] : options.extra_text_files) {
    const fs::path path = fs::path(relative).lexically_normal();
    if (!IsInsideRelativePath(path)) {
      Invalid(fmt::format("extra text file '{}': expected a relative path inside the folder",
                          relative));
    }
    if (!written.insert(path).second) {
      Invalid(fmt::format("extra text file '{}' would overwrite a survey file", relative));
    }
    if (path.has_parent_path()) CreateFolders(dir / path.parent_path());
    WriteFileAtomically(dir / path, content);
  }
  // survey.json last: a folder with survey.json is a complete survey.
  WriteFileAtomically(dir / kSurveyJson, SurveyJson(survey).dump(2) + "\n");
}

// Refuses to replace anything that is not a survey folder or an empty folder.
void CheckReplaceable(const fs::path& dir) {
  std::error_code error;
  const fs::file_status status = fs::symlink_status(dir, error);
  if (!fs::exists(status)) return;
  if (!fs::is_directory(fs::status(dir, error))) {
    throw InputError(dir.string(), "", "refusing to overwrite: exists and is not a folder");
  }
  if (fs::is_empty(dir, error)) return;
  if (!fs::is_regular_file(dir / kSurveyJson, error)) {
    throw InputError(dir.string(), "",
                     "refusing to overwrite a folder that is not a survey (no survey.json)");
  }
}

// Moves the complete `temp_dir` to `dir`, replacing an existing `dir` in one atomic exchange
// where the filesystem supports it.
void SwapIn(const fs::path& temp_dir, const fs::path& dir) {
  std::error_code error;
  if (!fs::exists(fs::symlink_status(dir, error))) {
    fs::rename(temp_dir, dir, error);
    if (error)
      throw InputError(dir.string(), "", "cannot move survey into place: " + error.message());
    return;
  }
  fs::path old_dir = temp_dir;
  if (::renameat2(AT_FDCWD, temp_dir.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) != 0) {
    // No atomic exchange on this filesystem: move the old folder aside, then the new one in.
    old_dir = UniqueSiblingPath(dir, "old");
    fs::rename(dir, old_dir, error);
    if (error) throw InputError(dir.string(), "", "cannot replace folder: " + error.message());
    fs::rename(temp_dir, dir, error);
    if (error) {
      std::error_code ignored;
      fs::rename(old_dir, dir, ignored);
      throw InputError(dir.string(), "", "cannot replace folder: " + error.message());
    }
  }
  fs::remove_all(old_dir, error);
  if (error)
    spdlog::warn("could not remove the old survey at {}: {}", old_dir.string(), error.message());
}

// ------------------------------------------------------------------------------------------------
// Reading.

// A JSON value with its key path ("swaths[0].pings") and file, for error messages.
class JsonValue {
 public:
  JsonValue(const Json& value, std::string key, const std::string& file)
      : value_(value), key_(std::move(key)), file_(file) {}

  [[noreturn]] void Fail(const std::string& what) const { throw InputError(file_, key_, what); }

  const std::string& key() const { return key_; }
  bool Has(const std::string& key) const { return value_.is_object() && value_.contains(key); }

  JsonValue At(const std::string& key) const {
    const std::string child = key_.empty() ? key : key_ + "." + key;
    if (!value_.is_object()) Fail("expected an object");
    if (!value_.contains(key)) throw InputError(file_, child, "missing key");
    return JsonValue(value_.at(key), child, file_);
  }
  std::vector<JsonValue> Array() const {
    if (!value_.is_array()) Fail("expected an array");
    std::vector<JsonValue> items;
    for (std::size_t i = 0; i < value_.size(); ++i) {
      items.emplace_back(value_[i], fmt::format("{}[{}]", key_, i), file_);
    }
    return items;
  }
  std::string String() const {
    if (!value_.is_string()) Fail("expected a string");
    return value_.get<std::string>();
  }
  double Number() const {
    if (!value_.is_number()) Fail("expected a number");
    return value_.get<double>();
  }
  double PositiveNumber() const {
    const double value = Number();
    if (!(value > 0.0)) Fail(fmt::format("expected a positive number, got {}", value));
    return value;
  }
  int PositiveInt() const {
    if (!value_.is_number_integer() || value_.get<long long>() < 1 ||
        value_.get<long long>() > std::numeric_limits<int>::max()) {
      Fail("expected a positive integer");
    }
    return value_.get<int>();
  }
  Eigen::Vector3d Vector3() const {
    if (!value_.is_array() || value_.size() != 3 || !value_[0].is_number() ||
        !value_[1].is_number() || !value_[2].is_number()) {
      Fail("expected an array of 3 numbers [x, y, z]");
    }
    return {value_[0].get<double>(), value_[1].get<double>(), value_[2].get<double>()};
  }
  // A file path relative to the survey folder that stays inside it.
  fs::path RelativePath() const {
    const std::string text = String();
    const fs::path path = fs::path(text).lexically_normal();
    if (!IsInsideRelativePath(path)) {
      Fail(fmt::format("expected a relative path inside the survey folder, got '{}'", text));
    }
    return path;
  }

 private:
  const Json& value_;
  std::string key_;
  const std::string& file_;
};

struct SwathEntry {
  std::string name;
  fs::path waterfall;
  int pings = 0;
  std::string key;  // "swaths[k]"
};

struct BathymetryEntry {
  fs::path file;
  BathymetryGrid grid;  // without depth
  int rows = 0;
  int cols = 0;
};

struct TruthEntry {
  fs::path trajectory;
  fs::path correspondences;
};

// The contents of survey.json, checked for keys and types.
struct Manifest {
  std::string name;
  SonarDescription sonar;
  std::optional<GeodeticOrigin> origin;
  std::vector<SwathEntry> swaths;
  fs::path navigation;
  std::optional<BathymetryEntry> bathymetry;
  std::optional<TruthEntry> truth;
};

Json ParseJsonFile(const fs::path& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    throw InputError(path.string(), "", "missing file: not a survey folder (no survey.json)");
  }
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) throw InputError(path.string(), "", "cannot open file");
  std::string text;
  char buffer[65536];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof(buffer), file)) > 0;)
    text.append(buffer, n);
  const bool failed = std::ferror(file) != 0;
  std::fclose(file);
  if (failed) throw InputError(path.string(), "", "cannot read file");
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& parse_error) {
    throw InputError(path.string(), fmt::format("byte {}", parse_error.byte),
                     std::string("invalid JSON: ") + parse_error.what());
  }
}

// Types are checked here; ranges by SonarDescription::Check(), so the rules live in one place.
SonarDescription ReadSonar(const JsonValue& j) {
  SonarDescription sonar;
  sonar.model = j.At("model").String();
  sonar.frequency_hz = j.At("frequency_hz").Number();
  sonar.horizontal_beam_width_rad = j.At("horizontal_beam_width_rad").Number();
  sonar.vertical_beam_width_rad = j.At("vertical_beam_width_rad").Number();
  sonar.depression_angle_rad = j.At("depression_angle_rad").Number();
  sonar.max_range_m = j.At("max_range_m").Number();
  sonar.bins_per_side = j.At("bins_per_side").PositiveInt();
  sonar.sound_speed_mps = j.At("sound_speed_mps").Number();
  sonar.ping_rate_hz = j.At("ping_rate_hz").Number();
  sonar.port_lever_arm_m = j.At("port_lever_arm_m").Vector3();
  sonar.starboard_lever_arm_m = j.At("starboard_lever_arm_m").Vector3();
  if (const std::string problem = sonar.Check(); !problem.empty()) j.Fail(problem);
  return sonar;
}

Manifest ReadManifest(const fs::path& path) {
  const Json json = ParseJsonFile(path);
  const std::string file = path.string();
  const JsonValue root(json, "", file);
  if (!json.is_object()) root.Fail("expected a JSON object");
  if (root.At("format").String() != kFormat) {
    root.At("format").Fail(fmt::format("expected \"{}\"", kFormat));
  }
  const JsonValue version = root.At("version");
  if (version.PositiveInt() != kVersion) {
    version.Fail(fmt::format("unsupported version {} (this build reads version {})",
                             version.PositiveInt(), kVersion));
  }
  Manifest manifest;
  manifest.name = root.At("name").String();
  manifest.sonar = ReadSonar(root.At("sonar"));
  if (root.Has("origin")) {
    const JsonValue origin = root.At("origin");
    manifest.origin =
        GeodeticOrigin{origin.At("latitude_deg").Number(), origin.At("longitude_deg").Number(),
                       origin.At("height_m").Number()};
  }
  std::set<std::string> names;
  for (const JsonValue& entry : root.At("swaths").Array()) {
    SwathEntry swath;
    swath.key = entry.key();
    swath.name = entry.At("name").String();
    if (swath.name.empty()) entry.At("name").Fail("expected a non-empty name");
    if (!names.insert(swath.name).second) {
      entry.At("name").Fail(fmt::format("duplicate swath name '{}'", swath.name));
    }
    swath.waterfall = entry.At("waterfall").RelativePath();
    swath.pings = entry.At("pings").PositiveInt();
    manifest.swaths.push_back(swath);
  }
  manifest.navigation = root.At("navigation").RelativePath();
  if (root.Has("bathymetry")) {
    const JsonValue b = root.At("bathymetry");
    BathymetryEntry entry;
    entry.file = b.At("file").RelativePath();
    entry.grid.origin_north_m = b.At("origin_north_m").Number();
    entry.grid.origin_east_m = b.At("origin_east_m").Number();
    entry.grid.cell_size_m = b.At("cell_size_m").PositiveNumber();
    entry.rows = b.At("rows").PositiveInt();
    entry.cols = b.At("cols").PositiveInt();
    manifest.bathymetry = entry;
  }
  if (root.Has("truth")) {
    const JsonValue t = root.At("truth");
    manifest.truth =
        TruthEntry{t.At("trajectory").RelativePath(), t.At("correspondences").RelativePath()};
  }
  return manifest;
}

// Throws when the file that survey.json's `key` names does not exist.
fs::path RequireFile(const fs::path& dir, const fs::path& relative, const std::string& key) {
  const fs::path path = dir / relative;
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    throw InputError(path.string(), "",
                     fmt::format("missing file (referenced by {} {})", kSurveyJson, key));
  }
  return path;
}

cv::Mat_<float> ReadFloatTiff(const fs::path& path) {
  cv::Mat image;
  RegisterGdalAndCodecsOnce();
  try {
    image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& error) {
    throw InputError(path.string(), "", std::string("cannot decode image: ") + error.what());
  }
  if (image.empty()) throw InputError(path.string(), "", "cannot decode as a TIFF image");
  if (image.type() != CV_32FC1) {
    throw InputError(path.string(), "",
                     fmt::format("expected a 1-channel 32-bit float TIFF, got {}",
                                 cv::typeToString(image.type())));
  }
  return image;
}

void CheckFiniteSamples(const cv::Mat_<float>& image, const fs::path& path, const char* row_name) {
  const auto [row, col] = FirstNonFinite(image);
  if (row >= 0) {
    throw InputError(path.string(), fmt::format("{} {}, column {}", row_name, row, col),
                     fmt::format("sample is {} (expected finite samples)", image(row, col)));
  }
}

cv::Mat_<float> ReadWaterfall(const fs::path& path, const SonarDescription& sonar, int pings,
                              const fs::path& navigation) {
  cv::Mat_<float> waterfall = ReadFloatTiff(path);
  if (waterfall.cols != sonar.NumColumns()) {
    throw InputError(path.string(), "",
                     fmt::format("expected {} columns (2 x bins_per_side), got {}",
                                 sonar.NumColumns(), waterfall.cols));
  }
  if (waterfall.rows != pings) {
    throw InputError(path.string(), "",
                     fmt::format("expected {} rows (one per ping in {}), got {}", pings,
                                 navigation.string(), waterfall.rows));
  }
  CheckFiniteSamples(waterfall, path, "ping");
  return waterfall;
}

BathymetryGrid ReadBathymetry(const fs::path& dir, const BathymetryEntry& entry) {
  const fs::path path = RequireFile(dir, entry.file, "bathymetry.file");
  BathymetryGrid grid = entry.grid;
  grid.depth_m = ReadFloatTiff(path);
  if (grid.Rows() != entry.rows || grid.Cols() != entry.cols) {
    throw InputError(path.string(), "",
                     fmt::format("expected {} rows x {} cols (bathymetry.rows/cols in {}), got "
                                 "{} x {}",
                                 entry.rows, entry.cols, kSurveyJson, grid.Rows(), grid.Cols()));
  }
  CheckFiniteSamples(grid.depth_m, path, "row");
  return grid;
}

GroundTruth ReadTruth(const fs::path& dir, const TruthEntry& entry, const Survey& survey,
                      const fs::path& navigation) {
  const int num_swaths = static_cast<int>(survey.swaths.size());
  GroundTruth truth;
  const fs::path trajectory_path = RequireFile(dir, entry.trajectory, "truth.trajectory");
  TrajectoryCsvOptions trajectory_options;
  trajectory_options.expected_swaths = num_swaths;
  truth.trajectory = ReadTrajectoryCsv(trajectory_path, trajectory_options);
  for (int k = 0; k < num_swaths; ++k) {
    if (truth.trajectory[k].size() != survey.swaths[k].nav.size()) {
      throw InputError(
          trajectory_path.string(), fmt::format("swath {}", k),
          fmt::format("{} pings, but {} has {} for swath {} ('{}')", truth.trajectory[k].size(),
                      navigation.string(), survey.swaths[k].nav.size(), k, survey.swaths[k].name));
    }
  }
  const fs::path correspondences_path =
      RequireFile(dir, entry.correspondences, "truth.correspondences");
  const CsvTable table = CsvTable::Read(correspondences_path);
  truth.correspondences = ParseCorrespondencesCsv(table, {.expected_swaths = num_swaths});
  for (std::size_t i = 0; i < truth.correspondences.size(); ++i) {
    const Correspondence& c = truth.correspondences[i];
    // A pixel covers [centre - 0.5, centre + 0.5]; points must lie on the waterfall.
    const auto check = [&](int swath, double ping, double bin, const char* suffix) {
      // The waterfall's size (read or not: ReadSurvey has checked it against these).
      const cv::Size waterfall(survey.sonar.NumColumns(), survey.swaths[swath].NumPings());
      if (ping < -0.5 || ping > waterfall.height - 0.5 || bin < -0.5 || bin > waterfall.width - 0.5) {
        throw InputError(correspondences_path.string(),
                         fmt::format("line {}", table.rows()[i].line),
                         fmt::format("pixel (ping_{0} {1}, bin_{0} {2}) is outside swath {3}'s "
                                     "waterfall (pings [-0.5, {4}], bins [-0.5, {5}])",
                                     suffix, FormatCsvNumber(ping), FormatCsvNumber(bin), swath,
                                     waterfall.height - 0.5, waterfall.width - 0.5));
      }
    };
    check(c.swath_a, c.ping_a, c.bin_a, "a");
    check(c.swath_b, c.ping_b, c.bin_b, "b");
  }
  return truth;
}

}  // namespace

void WriteSurvey(const Survey& survey, const fs::path& dir, const SurveyWriteOptions& options) {
  CheckWritable(survey);
  fs::path target = dir.lexically_normal();
  if (!target.has_filename()) target = target.parent_path();
  CheckReplaceable(target);
  if (target.has_parent_path()) CreateFolders(target.parent_path());
  const fs::path temp_dir = UniqueSiblingPath(target, "tmp");
  try {
    CreateFolders(temp_dir);
    WriteSurveyFiles(survey, temp_dir, options);
    SwapIn(temp_dir, target);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(temp_dir, ignored);
    throw;
  }
}

Survey ReadSurvey(const fs::path& dir, const SurveyReadOptions& options) {
  const Manifest manifest = ReadManifest(dir / kSurveyJson);
  Survey survey;
  survey.name = manifest.name;
  survey.sonar = manifest.sonar;
  survey.origin = manifest.origin;

  const int num_swaths = static_cast<int>(manifest.swaths.size());
  const fs::path navigation_path = RequireFile(dir, manifest.navigation, "navigation");
  TrajectoryCsvOptions nav_options;
  nav_options.altitude_speed = AltitudeSpeedColumns::kRequired;
  nav_options.expected_swaths = num_swaths;
  nav_options.swath_time_order = SwathTimeOrder::kChronological;
  std::vector<Trajectory> navigation = ReadTrajectoryCsv(navigation_path, nav_options);

  std::vector<fs::path> waterfall_paths;
  for (int k = 0; k < num_swaths; ++k) {
    const SwathEntry& entry = manifest.swaths[k];
    if (static_cast<int>(navigation[k].size()) != entry.pings) {
      throw InputError(
          (dir / kSurveyJson).string(), entry.key + ".pings",
          fmt::format("{} pings listed, but {} has {} for swath {} ('{}')", entry.pings,
                      manifest.navigation.string(), navigation[k].size(), k, entry.name));
    }
    waterfall_paths.push_back(RequireFile(dir, entry.waterfall, entry.key + ".waterfall"));
  }
  // The waterfalls are decoded in parallel; of several bad ones, the first swath's error is
  // reported (not the one a thread happens to find first).
  std::vector<cv::Mat_<float>> waterfalls(num_swaths);
  std::vector<std::exception_ptr> errors(num_swaths);
  if (options.waterfalls) ParallelFor(0, num_swaths, [&](int k) {
    try {
      waterfalls[k] = ReadWaterfall(waterfall_paths[k], survey.sonar, manifest.swaths[k].pings, manifest.navigation);
    } catch (...) {
      errors[k] = std::current_exception();
    }
  }, options.threads);
  for (const std::exception_ptr& error : errors)
    if (error) std::rethrow_exception(error);
  for (int k = 0; k < num_swaths; ++k) {
    Swath swath;
    swath.name = manifest.swaths[k].name;
    swath.waterfall = std::move(waterfalls[k]);
    swath.nav = std::move(navigation[k]);
    survey.swaths.push_back(std::move(swath));
  }
  if (manifest.bathymetry && options.bathymetry) survey.bathymetry = ReadBathymetry(dir, *manifest.bathymetry);
  if (manifest.truth) survey.truth = ReadTruth(dir, *manifest.truth, survey, manifest.navigation);
  return survey;
}

cv::Mat_<float> ReadSurveyWaterfall(const fs::path& dir, int swath) {
  const Manifest manifest = ReadManifest(dir / kSurveyJson);
  if (swath < 0 || swath >= static_cast<int>(manifest.swaths.size()))
    throw std::invalid_argument("ReadSurveyWaterfall: no swath " + std::to_string(swath));
  const SwathEntry& entry = manifest.swaths[swath];
  return ReadWaterfall(RequireFile(dir, entry.waterfall, entry.key + ".waterfall"), manifest.sonar, entry.pings,
                       manifest.navigation);
}

}  // namespace sss::io
