#include "sss/io/reference_layout.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <numbers>
#include <opencv2/core.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "sss/core/error.h"
#include "sss/core/pose.h"
#include "sss/io/csv.h"

namespace sss::io {
namespace {

namespace fs = std::filesystem;

constexpr double kPriorDepthScale = 1e5;  // anno_kps column 7 = prior depth x 1e5

// The files of one layout folder, sorted by name (as the reference code orders them).
std::vector<fs::path> LayoutFiles(const fs::path& dir, const char* folder, bool required) {
  const fs::path path = dir / folder;
  if (!fs::is_directory(path)) {
    if (!required) return {};
    throw InputError(path.string(), "",
                     "missing folder (expected image/, pose/, altitude/, groundrange/ and "
                     "optionally annotation/ in the reference-code layout)");
  }
  std::vector<fs::path> files;
  for (const fs::directory_entry& entry : fs::directory_iterator(path)) {
    if (entry.is_regular_file() && entry.path().filename().string().front() != '.') {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The text between `<tag>` and `</tag>` inside `element`, or nullopt when either is missing.
std::optional<std::string_view> Child(std::string_view element, std::string_view tag) {
  const std::string open = fmt::format("<{}>", tag);
  const std::string close = fmt::format("</{}>", tag);
  const std::size_t begin = element.find(open);
  if (begin == std::string_view::npos) return std::nullopt;
  const std::size_t end = element.find(close, begin + open.size());
  if (end == std::string_view::npos) return std::nullopt;
  return element.substr(begin + open.size(), end - begin - open.size());
}

std::string_view Trim(std::string_view text) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t\r\n") - first + 1);
}

// The matrix `field` of an OpenCV FileStorage XML file as CV_64F, checked to be `rows` x `cols`
// (-1 = any). Parsed here rather than by cv::FileStorage, whose XML parser crashes on some
// truncated files (OpenCV 4.6): only the `opencv-matrix` element of the field is read — <rows>,
// <cols>, <dt> (one channel, any numeric type) and <data> (whitespace-separated numbers).
cv::Mat ReadMatrix(const fs::path& path, const char* field, int rows, int cols,
                   const std::string& expected) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  auto fail = [&](const std::string& what) { throw InputError(path.string(), field, what); };
  // (fmt::format rather than string operator+ below: GCC 12 reports a false -Wrestrict on it.)
  const std::size_t storage = text.find("<opencv_storage>");
  if (Trim(text).rfind("<?xml", 0) != 0 || storage == std::string::npos) {
    throw InputError(path.string(), "",
                     "expected an OpenCV FileStorage XML file (<?xml ...?> and <opencv_storage>)");
  }
  // The field's element: "<field" followed by a space or '>' and closed by "</field>".
  const std::string open = fmt::format("<{}", field);
  std::size_t begin = storage;
  while ((begin = text.find(open, begin + 1)) != std::string::npos) {
    const char next = begin + open.size() < text.size() ? text[begin + open.size()] : '\0';
    if (next == ' ' || next == '>') break;
  }
  if (begin == std::string::npos) fail("missing field (expected " + expected + ")");
  const std::size_t tag_end = text.find('>', begin);
  const std::size_t end = text.find(fmt::format("</{}>", field), begin);
  if (tag_end == std::string::npos || end == std::string::npos || end < tag_end) {
    fail("the element is not closed (truncated file?)");
  }
  const std::string_view tag(text.data() + begin, tag_end - begin);
  if (tag.find("type_id=\"opencv-matrix\"") == std::string_view::npos) {
    fail("expected an opencv-matrix (type_id=\"opencv-matrix\")");
  }
  const std::string_view element(text.data() + tag_end + 1, end - tag_end - 1);
  const auto rows_text = Child(element, "rows");
  const auto cols_text = Child(element, "cols");
  const auto dt = Child(element, "dt");
  const auto data = Child(element, "data");
  if (!rows_text || !cols_text || !dt || !data) fail("expected <rows>, <cols>, <dt> and <data>");
  auto dimension = [&](std::string_view value, const char* name) {
    value = Trim(value);
    int n = 0;
    const auto [ptr, error] = std::from_chars(value.data(), value.data() + value.size(), n);
    if (error != std::errc() || ptr != value.data() + value.size() || n <= 0) {
      fail(fmt::format("<{}>: expected a positive integer, got '{}'", name, value));
    }
    return n;
  };
  const int matrix_rows = dimension(*rows_text, "rows");
  const int matrix_cols = dimension(*cols_text, "cols");
  const std::string_view type = Trim(*dt);
  if (type.size() != 1 || std::string_view("ucwsifd").find(type[0]) == std::string_view::npos) {
    fail(fmt::format("<dt>: expected one channel of a numeric type (u, c, w, s, i, f or d), got "
                     "'{}'",
                     type));
  }
  if ((rows >= 0 && matrix_rows != rows) || (cols >= 0 && matrix_cols != cols)) {
    fail(fmt::format("expected {}, got {} x {}", expected, matrix_rows, matrix_cols));
  }
  const auto count = static_cast<std::size_t>(matrix_rows) * static_cast<std::size_t>(matrix_cols);
  if (count > data->size()) {  // each number takes at least one character and a separator
    fail(fmt::format("<data> is too short for {} x {} numbers", matrix_rows, matrix_cols));
  }
  cv::Mat out(matrix_rows, matrix_cols, CV_64F);
  auto* values = out.ptr<double>(0);
  std::size_t parsed = 0;
  const char* p = data->data();
  const char* stop = data->data() + data->size();
  while (true) {
    while (p < stop && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (p == stop) break;
    const char* token_end = p;
    while (token_end < stop && !std::isspace(static_cast<unsigned char>(*token_end))) ++token_end;
    const std::string_view token(p, static_cast<std::size_t>(token_end - p));
    double value = 0.0;
    const auto [ptr, error] = std::from_chars(p, token_end, value);
    if (error != std::errc() || ptr != token_end || !std::isfinite(value)) {
      fail(fmt::format("<data> value {} (row {}): expected a finite number, got '{}'", parsed,
                       parsed / static_cast<std::size_t>(matrix_cols), token));
    }
    if (parsed == count) fail(fmt::format("<data> has more than {} x {} numbers", matrix_rows, matrix_cols));
    values[parsed++] = value;
    p = token_end;
  }
  if (parsed != count) {
    fail(fmt::format("<data> has {} numbers, expected {} x {} = {}", parsed, matrix_rows,
                     matrix_cols, count));
  }
  return out;
}

// One number per non-blank line.
std::vector<double> ReadColumn(const fs::path& path, std::size_t expected_count,
                               const std::string& expected) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "", "cannot open the file");
  std::vector<double> values;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const auto last = line.find_last_not_of(" \t\r");
    const std::string_view cell(line.data() + first, last - first + 1);
    double value = 0.0;
    const auto [end, error] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
    if (error != std::errc() || end != cell.data() + cell.size() || !std::isfinite(value)) {
      throw InputError(path.string(), fmt::format("line {}", number),
                       fmt::format("expected one finite number, got '{}'", cell));
    }
    values.push_back(value);
  }
  if (values.size() != expected_count) {
    throw InputError(path.string(), "",
                     fmt::format("expected {} ({} values), got {}", expected, expected_count,
                                 values.size()));
  }
  return values;
}

// One line of the layout as read.
struct LayoutLine {
  std::string name;
  fs::path image_path;
  cv::Mat image;  // N x M, CV_64F
  cv::Mat pose;   // N x 6
  std::vector<double> altitude_m;
  std::vector<double> ground_range_m;  // M / 2, increasing
};

LayoutLine ReadLine(const fs::path& image, const fs::path& pose, const fs::path& altitude,
                    const fs::path& ground_range) {
  LayoutLine line;
  line.name = image.stem().string();
  line.image_path = image;
  line.image = ReadMatrix(image, "ct_img", -1, -1, "an N x M image, M even");
  if (line.image.cols % 2 != 0 || line.image.cols < 2) {
    throw InputError(image.string(), "ct_img",
                     fmt::format("expected an even number of columns (port, starboard), got {}",
                                 line.image.cols));
  }
  const int n = line.image.rows;
  const int half = line.image.cols / 2;
  line.pose = ReadMatrix(pose, "auv_pose", n, 6,
                         fmt::format("{} x 6 (roll, pitch, yaw, x, y, z; {} = the rows of {})", n,
                                     n, image.filename().string()));
  line.altitude_m = ReadColumn(altitude, n, fmt::format("one altitude per ping of {}", image.filename().string()));
  for (std::size_t i = 0; i < line.altitude_m.size(); ++i) {
    if (!(line.altitude_m[i] > 0.0)) {
      throw InputError(altitude.string(), fmt::format("value {}", i + 1),
                       fmt::format("expected an altitude > 0 m, got {}", line.altitude_m[i]));
    }
  }
  line.ground_range_m = ReadColumn(
      ground_range, half,
      fmt::format("one ground range per column of a side of {}", image.filename().string()));
  for (int k = 0; k < half; ++k) {
    const double g = line.ground_range_m[k];
    if (g < 0.0 || (k > 0 && !(g > line.ground_range_m[k - 1]))) {
      throw InputError(ground_range.string(), fmt::format("value {}", k + 1),
                       fmt::format("expected ground ranges >= 0 m that increase, got {} after {}",
                                   g, k > 0 ? line.ground_range_m[k - 1] : 0.0));
    }
  }
  return line;
}

// Ground range (m) at fractional side column k (0 = next to nadir), linear between entries.
double GroundRangeAt(const std::vector<double>& ground_range_m, double k) {
  const double last = static_cast<double>(ground_range_m.size() - 1);
  const double clamped = std::clamp(k, 0.0, last);
  const auto i = static_cast<std::size_t>(std::min(std::floor(clamped), std::max(last - 1.0, 0.0)));
  if (ground_range_m.size() == 1) return ground_range_m[0];
  const double t = clamped - static_cast<double>(i);
  return ground_range_m[i] + t * (ground_range_m[i + 1] - ground_range_m[i]);
}

// `angle_rad` in (-pi, pi]; kept bit for bit when it already is.
double InHalfOpenPi(double angle_rad) {
  return angle_rad > -std::numbers::pi && angle_rad <= std::numbers::pi ? angle_rad
                                                                         : WrapAngle(angle_rad);
}

// The layout's pose row -> our navigation (see the header for the conventions).
PingNav NavOfPose(const cv::Mat& pose, int row, double altitude_m, double time_s) {
  const double* p = pose.ptr<double>(row);
  PingNav nav;
  nav.time_s = time_s;
  nav.position_m = {p[3], p[4], -p[5]};
  // 0.0 - a rather than -a: a level pose stays +0, not -0.
  nav.rpy_rad = {InHalfOpenPi(0.0 - p[0]), 0.0 - p[1], InHalfOpenPi(p[2])};
  nav.altitude_m = altitude_m;
  return nav;
}

// The slant-range waterfall of one line: each ping's ground-range row resampled on the flat
// seabed at its altitude; bins in the water column or beyond the last ground range are 0.
cv::Mat_<float> SlantWaterfall(const LayoutLine& line, const SonarDescription& sonar) {
  const int n = sonar.bins_per_side;
  const int half = line.image.cols / 2;
  const std::vector<double>& g = line.ground_range_m;
  cv::Mat_<float> waterfall(line.image.rows, 2 * n, 0.0f);
  for (int r = 0; r < line.image.rows; ++r) {
    const double* row = line.image.ptr<double>(r);
    const double h = line.altitude_m[r];
    for (int bin = 0; bin < n; ++bin) {
      const double slant = (bin + 0.5) * sonar.BinSizeM();
      if (slant <= h) continue;
      const double ground = std::sqrt(slant * slant - h * h);
      if (ground > g.back()) continue;
      // Fractional side column of `ground` in the table (clamped to the first entry).
      const auto next = std::lower_bound(g.begin(), g.end(), ground);
      double k = 0.0;
      if (next != g.begin()) {
        const auto i = static_cast<double>(next - g.begin() - 1);
        k = i + (ground - *(next - 1)) / (*next - *(next - 1));
      }
      const auto k0 = static_cast<int>(std::floor(k));
      const int k1 = std::min(k0 + 1, half - 1);
      const double t = k - k0;
      auto side_value = [&](int side_column, bool port) {
        return row[port ? half - 1 - side_column : half + side_column];
      };
      for (const bool port : {true, false}) {
        const double value = (1.0 - t) * side_value(k0, port) + t * side_value(k1, port);
        waterfall(r, sonar.SlantAxis().ColumnOfBin(bin, port ? Side::kPort : Side::kStarboard)) =
            static_cast<float>(value);
      }
    }
  }
  return waterfall;
}

// Raw waterfall column of the layout's image column `column` at row `row` of `line`.
double RawColumn(const LayoutLine& line, const SonarDescription& sonar, double row, double column) {
  const int half = line.image.cols / 2;
  const bool port = column < half - 0.5;
  const double k = port ? half - 1 - column : column - half;
  const double ground = GroundRangeAt(line.ground_range_m, k);
  const int r = std::clamp(static_cast<int>(std::lround(row)), 0, line.image.rows - 1);
  const double h = line.altitude_m[r];
  return sonar.ColumnOfSlantRange(std::hypot(ground, h), port ? Side::kPort : Side::kStarboard);
}

std::vector<ReferenceAnnotation> ReadAnnotations(const fs::path& path,
                                                 const std::vector<LayoutLine>& lines,
                                                 const SonarDescription& sonar) {
  const cv::Mat anno = ReadMatrix(path, "anno_kps", -1, 7,
                                  "K x 7 (source line, target line, source row, source column, "
                                  "target row, target column, prior depth x 1e5)");
  std::vector<ReferenceAnnotation> out;
  const int num_lines = static_cast<int>(lines.size());
  for (int k = 0; k < anno.rows; ++k) {
    const double* a = anno.ptr<double>(k);
    const std::string where = fmt::format("anno_kps row {}", k);
    auto line_index = [&](double value, const char* what) {
      if (value != std::floor(value) || value < 0 || value >= num_lines) {
        throw InputError(path.string(), where,
                         fmt::format("{} {}: expected a line index in [0, {}]", what, value,
                                     num_lines - 1));
      }
      return static_cast<int>(value);
    };
    auto check_pixel = [&](const LayoutLine& line, double row, double column, const char* what) {
      if (row < 0 || row > line.image.rows - 1 || column < 0 || column > line.image.cols - 1) {
        throw InputError(path.string(), where,
                         fmt::format("{} pixel (row {}, column {}) is outside {}'s {} x {} ct_img",
                                     what, row, column, line.name, line.image.rows,
                                     line.image.cols));
      }
    };
    ReferenceAnnotation annotation;
    annotation.swath_a = line_index(a[0], "source line");
    annotation.swath_b = line_index(a[1], "target line");
    const LayoutLine& source = lines[annotation.swath_a];
    const LayoutLine& target = lines[annotation.swath_b];
    check_pixel(source, a[2], a[3], "source");
    check_pixel(target, a[4], a[5], "target");
    annotation.ping_a = a[2];
    annotation.bin_a = RawColumn(source, sonar, a[2], a[3]);
    annotation.ping_b = a[4];
    annotation.bin_b = RawColumn(target, sonar, a[4], a[5]);
    annotation.prior_depth_m = a[6] / kPriorDepthScale;
    out.push_back(annotation);
  }
  return out;
}

}  // namespace

std::string ReferenceLayoutOptions::Check() const {
  if (!(ping_rate_hz > 0.0) || !std::isfinite(ping_rate_hz)) return "ping_rate_hz must be > 0";
  if (!(line_gap_s > 0.0) || !std::isfinite(line_gap_s)) return "line_gap_s must be > 0";
  return "";
}

ReferenceLayoutImport ReadReferenceLayout(const fs::path& dir,
                                          const ReferenceLayoutOptions& options) {
  if (const std::string problem = options.Check(); !problem.empty()) {
    throw std::invalid_argument("ReferenceLayoutOptions: " + problem);
  }
  if (!fs::is_directory(dir)) {
    throw InputError(dir.string(), "", "not a folder (expected the reference-code layout)");
  }
  const std::vector<fs::path> images = LayoutFiles(dir, "image", true);
  const std::vector<fs::path> poses = LayoutFiles(dir, "pose", true);
  const std::vector<fs::path> altitudes = LayoutFiles(dir, "altitude", true);
  const std::vector<fs::path> ground_ranges = LayoutFiles(dir, "groundrange", true);
  const std::vector<fs::path> annotations = LayoutFiles(dir, "annotation", false);
  if (images.empty()) throw InputError((dir / "image").string(), "", "no files (expected one per line)");
  for (const auto& [files, folder] : {std::pair{&poses, "pose"}, std::pair{&altitudes, "altitude"},
                                      std::pair{&ground_ranges, "groundrange"}}) {
    if (files->size() != images.size()) {
      throw InputError((dir / folder).string(), "",
                       fmt::format("expected {} files (one per file in image/), got {}",
                                   images.size(), files->size()));
    }
  }

  std::vector<LayoutLine> lines;
  for (std::size_t l = 0; l < images.size(); ++l) {
    lines.push_back(ReadLine(images[l], poses[l], altitudes[l], ground_ranges[l]));
    if (lines[l].image.cols != lines[0].image.cols) {
      throw InputError(images[l].string(), "ct_img",
                       fmt::format("expected {} columns as in {}, got {}", lines[0].image.cols,
                                   images[0].filename().string(), lines[l].image.cols));
    }
  }

  ReferenceLayoutImport out;
  Survey& survey = out.survey;
  survey.name = dir.filename().empty() ? dir.parent_path().filename().string() : dir.filename().string();
  survey.origin = options.origin;
  survey.sonar = options.sonar;
  survey.sonar.bins_per_side = lines[0].image.cols / 2;
  survey.sonar.ping_rate_hz = options.ping_rate_hz;
  double max_slant_m = 0.0;
  for (const LayoutLine& line : lines) {
    for (const double h : line.altitude_m) {
      max_slant_m = std::max(max_slant_m, std::hypot(line.ground_range_m.back(), h));
    }
  }
  survey.sonar.max_range_m = max_slant_m;

  double start_s = 0.0;
  for (const LayoutLine& line : lines) {
    Swath swath;
    swath.name = line.name;
    for (int i = 0; i < line.image.rows; ++i) {
      swath.nav.push_back(
          NavOfPose(line.pose, i, line.altitude_m[i], start_s + i / options.ping_rate_hz));
    }
    for (int i = 0; i < line.image.rows; ++i) {  // speed over ground, central differences
      const int a = std::max(i - 1, 0);
      const int b = std::min(i + 1, line.image.rows - 1);
      if (a == b) continue;
      const Trajectory& nav = swath.nav;
      swath.nav[i].speed_mps = (nav[b].position_m - nav[a].position_m).head<2>().norm() /
                               (nav[b].time_s - nav[a].time_s);
    }
    swath.waterfall = SlantWaterfall(line, survey.sonar);
    start_s = swath.nav.back().time_s + options.line_gap_s;
    survey.swaths.push_back(std::move(swath));
  }
  for (const fs::path& path : annotations) {
    for (const ReferenceAnnotation& a : ReadAnnotations(path, lines, survey.sonar)) {
      out.annotations.push_back(a);
    }
  }

  out.notes.push_back(fmt::format(
      "the layout has no times: pings at {} Hz, {} s between lines (--ping-rate, --line-gap)",
      options.ping_rate_hz, options.line_gap_s));
  out.notes.push_back(fmt::format(
      "ground-range images resampled to slant range on a flat seabed at the ping's altitude "
      "({} bins per side, max slant range {:.2f} m)",
      survey.sonar.bins_per_side, survey.sonar.max_range_m));
  out.notes.push_back(
      "sonar frequency, beam widths, depression angle and lever arms are not in the layout: "
      "the defaults of the sonar description are used");
  if (!options.origin) {
    out.notes.push_back("no geodetic origin: positions are the layout's local metres");
  }
  return out;
}

std::string AnnotationsCsvText(const std::vector<ReferenceAnnotation>& annotations) {
  CsvWriter writer({"swath_a", "ping_a", "bin_a", "swath_b", "ping_b", "bin_b", "prior_depth_m"});
  for (const ReferenceAnnotation& a : annotations) {
    writer.Add(a.swath_a).Add(a.ping_a).Add(a.bin_a).Add(a.swath_b).Add(a.ping_b).Add(a.bin_b)
        .Add(a.prior_depth_m).EndRow();
  }
  return writer.text();
}

std::vector<ReferenceAnnotation> ReadAnnotationsCsv(const fs::path& path, int expected_swaths) {
  const CsvTable table = CsvTable::Read(path);
  const int swath_a = table.RequireColumn("swath_a");
  const int ping_a = table.RequireColumn("ping_a");
  const int bin_a = table.RequireColumn("bin_a");
  const int swath_b = table.RequireColumn("swath_b");
  const int ping_b = table.RequireColumn("ping_b");
  const int bin_b = table.RequireColumn("bin_b");
  const int depth = table.RequireColumn("prior_depth_m");
  std::vector<ReferenceAnnotation> out;
  for (const CsvRow& row : table.rows()) {
    ReferenceAnnotation a;
    a.swath_a = table.Int(row, swath_a);
    a.swath_b = table.Int(row, swath_b);
    for (const int s : {a.swath_a, a.swath_b}) {
      if (s < 0 || (expected_swaths >= 0 && s >= expected_swaths)) {
        throw InputError(path.string(), fmt::format("line {}", row.line),
                         fmt::format("unknown swath {} (the survey has {})", s, expected_swaths));
      }
    }
    a.ping_a = table.FiniteDouble(row, ping_a);
    a.bin_a = table.FiniteDouble(row, bin_a);
    a.ping_b = table.FiniteDouble(row, ping_b);
    a.bin_b = table.FiniteDouble(row, bin_b);
    a.prior_depth_m = table.FiniteDouble(row, depth);
    out.push_back(a);
  }
  return out;
}

}  // namespace sss::io
