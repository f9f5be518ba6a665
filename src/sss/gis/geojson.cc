#include "sss/gis/geojson.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <nlohmann/json.hpp>

#include "sss/core/error.h"
#include "sss/io/atomic_file.h"

namespace sss::gis {
namespace {

using Json = nlohmann::ordered_json;

// 1e-9 deg is 0.1 mm on the ground; the rounding keeps the text short without losing anything a
// GIS can show.
double RoundDegrees(double deg) { return std::round(deg * 1e9) / 1e9; }

// A double in the layout nlohmann::json's dump() gives one (the document model this writer used
// before: fixed notation while the decimal point falls at most 15 digits after the first digit
// and at most 4 zeros before it, integral values with ".0", else d.ddde+NN with at least two
// exponent digits; null when not finite), with the shortest digits that read back as the value
// (std::to_chars). Where the model's Grisu2 gives more digits (11.450007876999999 for the
// double nearest 11.450007877) the text is shorter, the value the same. Writing the text
// directly: `paper`'s trajectories.geojson (7 MB) in ~0.02 s instead of ~0.11 s of CPU.
void AppendNumber(std::string& out, double x) {
  if (!std::isfinite(x)) {  // as the document model writes NaN and infinities
    out += "null";
    return;
  }
  if (std::signbit(x)) out += '-', x = -x;
  if (x == 0.0) {
    out += "0.0";
    return;
  }
  char scientific[32];  // shortest round trip, "d.ddde+XX"
  const char* const begin = scientific;
  const char* const end = std::to_chars(scientific, scientific + sizeof scientific, x, std::chars_format::scientific).ptr;
  const char* const e = std::find(begin, end, 'e');
  std::string digits(1, scientific[0]);
  if (e - begin > 2) digits.append(begin + 2, e);
  int exponent = 0;
  std::from_chars(e + 1 + (e[1] == '+'), end, exponent);
  const int k = static_cast<int>(digits.size());
  const int n = exponent + 1;  // the decimal point's position after the first digit
  constexpr int kMinExp = -4, kMaxExp = 15;
  if (k <= n && n <= kMaxExp) {
    out += digits;
    out.append(static_cast<size_t>(n - k), '0');
    out += ".0";
  } else if (0 < n && n <= kMaxExp) {
    out.append(digits, 0, static_cast<size_t>(n));
    out += '.';
    out.append(digits, static_cast<size_t>(n));
  } else if (kMinExp < n && n <= 0) {
    out += "0.";
    out.append(static_cast<size_t>(-n), '0');
    out += digits;
  } else {
    out += digits[0];
    if (k > 1) {
      out += '.';
      out.append(digits, 1);
    }
    const int shown = n - 1;
    out += shown < 0 ? "e-" : "e+";
    const int magnitude = std::abs(shown);
    if (magnitude < 10) out += '0';
    out += std::to_string(magnitude);
  }
}

void AppendPosition(std::string& out, const LonLat& p) {
  out += '[';
  AppendNumber(out, RoundDegrees(p.longitude_deg));
  out += ',';
  AppendNumber(out, RoundDegrees(p.latitude_deg));
  out += ']';
}

void AppendValue(std::string& out, const FieldValue& value) {
  if (const double* d = std::get_if<double>(&value)) {
    AppendNumber(out, *d);  // null when not finite
  } else if (const int* i = std::get_if<int>(&value)) {
    char digits[16];
    out.append(digits, std::to_chars(digits, digits + sizeof digits, *i).ptr);
  } else {
    out += Json(std::get<std::string>(value)).dump();  // its escaping (and UTF-8 check)
  }
}

}  // namespace

namespace {

// A FeatureCollection written layer by layer into `text`; `flush`, when given, takes the text
// so far whenever it exceeds kFlushBytes (so that a file's text need not be in memory whole).
class FeatureCollection {
 public:
  static constexpr size_t kFlushBytes = size_t{1} << 20;

  FeatureCollection(const std::string& name, std::function<void(std::string&)> flush = {})
      : flush_(std::move(flush)) {
    text_ = R"({"type":"FeatureCollection","name":)" + Json(name).dump() + R"(,"features":[)";
  }

  void Add(const Layer& layer) {
    if (!flush_) {
      size_t positions = 0;
      for (const Feature& feature : layer.features) positions += feature.positions.size();
      text_.reserve(text_.size() + positions * 64);
    }
    std::vector<std::string> keys;  // "name": of each field, escaped once
    for (const Field& field : layer.fields) keys.push_back(Json(field.name).dump() + ":");
    for (const Feature& feature : layer.features) {
      text_ += first_ ? "\n" : ",\n";
      first_ = false;
      text_ += R"({"type":"Feature","geometry":{"type":)";
      if (layer.geometry == GeometryType::kPoint) {
        text_ += R"("Point","coordinates":)";
        AppendPosition(text_, feature.positions.at(0));
      } else {
        text_ += R"("LineString","coordinates":[)";
        for (size_t k = 0; k < feature.positions.size(); ++k) {
          if (k > 0) text_ += ',';
          AppendPosition(text_, feature.positions[k]);
        }
        text_ += ']';
      }
      text_ += R"(},"properties":{)";
      for (size_t k = 0; k < layer.fields.size(); ++k) {
        if (k > 0) text_ += ',';
        text_ += keys[k];
        AppendValue(text_, feature.values.at(k));
      }
      text_ += "}}";
      if (flush_ && text_.size() > kFlushBytes) flush_(text_);
    }
  }

  // The rest of the text (all of it without `flush`).
  std::string& Finish() {
    text_ += "\n]}\n";
    return text_;
  }

 private:
  std::function<void(std::string&)> flush_;
  std::string text_;
  bool first_ = true;
};

// Writes the FeatureCollection `name` of the layers `layers_of(k)`, k = 0 .. count - 1, made one
// at a time, to `path` atomically, a megabyte at a time.
void WriteFeatureCollection(const std::filesystem::path& path, const std::string& name, int count,
                            const std::function<std::vector<Layer>(int k)>& layers_of) {
  io::AtomicFile file(path);
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  std::unique_ptr<std::FILE, Closer> out(std::fopen(file.temp_path().c_str(), "wb"));
  if (out == nullptr) throw InputError(path.string(), "", std::string("cannot write file: ") + std::strerror(errno));
  auto put = [&](std::string& text) {
    if (!text.empty() && std::fwrite(text.data(), 1, text.size(), out.get()) != text.size())
      throw InputError(path.string(), "", "cannot write file: a short write (is the disk full?)");
    text.clear();
  };
  FeatureCollection collection(name, put);
  for (int k = 0; k < count; ++k)
    for (const Layer& layer : layers_of(k)) collection.Add(layer);
  put(collection.Finish());
  if (std::fclose(out.release()) != 0)
    throw InputError(path.string(), "", std::string("cannot write file: ") + std::strerror(errno));
  file.Commit();
}

}  // namespace

std::string GeoJson(const std::vector<Layer>& layers, const std::string& name) {
  FeatureCollection collection(name);
  for (const Layer& layer : layers) collection.Add(layer);
  return std::move(collection.Finish());
}

void WriteTrajectoriesGeoJsonFile(const std::filesystem::path& path, const std::vector<NamedTrajectory>& trajectories,
                                  const geo::LocalFrame& frame) {
  WriteFeatureCollection(path, "trajectories", static_cast<int>(trajectories.size()),
                         [&](int k) { return TrajectoryLayers({trajectories[k]}, frame); });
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
