#include "sss/report/evaluation_report.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <tuple>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sss/io/atomic_file.h"
#include "sss/eval/run_checks.h"
#include "sss/io/csv.h"
#include "sss/io/gdal_util.h"
#include "sss/io/geotiff.h"
#include "sss/mosaic/mosaic.h"
#include "sss/mosaic/overview.h"
#include "sss/slam/loop_closures_csv.h"

#ifndef SSS_PLOTLY_JS_DEFAULT
#define SSS_PLOTLY_JS_DEFAULT ""
#endif

namespace sss::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kMaxPointsPerTrajectory = 4000;  // top-down plot, decimated beyond
constexpr int kMaxMosaicWidthPx = 1400;         // mosaics are downscaled to this width at most
constexpr int kMosaicJpegQuality = 75;          // of the embedded mosaics, 0..100

std::string ReadText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Base64(const std::vector<uchar>& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned n = (bytes[i] << 16) | (i + 1 < bytes.size() ? bytes[i + 1] << 8 : 0) |
                       (i + 2 < bytes.size() ? bytes[i + 2] : 0);
    out += kAlphabet[(n >> 18) & 63];
    out += kAlphabet[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[n & 63] : '=';
  }
  return out;
}

// The mosaic PNG as a JPEG data URI, downscaled to kMaxMosaicWidthPx; empty when absent.
std::string MosaicDataUri(const fs::path& path) {
  if (!fs::exists(path)) return "";
  io::RegisterGdalAndCodecsOnce();
  cv::Mat image = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (image.empty()) return "";
  if (image.cols > kMaxMosaicWidthPx) {
    const double scale = static_cast<double>(kMaxMosaicWidthPx) / image.cols;
    cv::resize(image, image, cv::Size(), scale, scale, cv::INTER_AREA);
  }
  // JPEG: a sonar mosaic is speckle; at quality 75 it is 44 % of the PNG's size on `paper`; the full-resolution
  // GeoTIFFs stay in the run folder.
  std::vector<uchar> jpeg;
  if (!cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, kMosaicJpegQuality})) return "";
  return "data:image/jpeg;base64," + Base64(jpeg);
}

// East (x) and north (y) of every swath, null between swaths, decimated.
json TopDown(const std::vector<Trajectory>& trajectories) {
  size_t pings = 0;
  for (const Trajectory& t : trajectories) pings += t.size();
  const size_t step = std::max<size_t>(1, pings / kMaxPointsPerTrajectory);
  json x = json::array(), y = json::array();
  for (const Trajectory& t : trajectories) {
    for (size_t p = 0; p < t.size(); p += step) {
      x.push_back(std::round(t[p].position_m.y() * 100) / 100);
      y.push_back(std::round(t[p].position_m.x() * 100) / 100);
    }
    if (!t.empty()) {
      x.push_back(std::round(t.back().position_m.y() * 100) / 100);
      y.push_back(std::round(t.back().position_m.x() * 100) / 100);
    }
    x.push_back(nullptr);
    y.push_back(nullptr);
  }
  return {{"x", x}, {"y", y}};
}

// Every problem of loop_closures.csv as a segment between the SLAM positions of its pings, one
// polyline per outcome (accepted, and each reason of rejection).
json ClosureSegments(const fs::path& path, const std::vector<Trajectory>& slam) {
  json by_outcome = json::object();
  if (!fs::exists(path)) return by_outcome;
  auto valid = [&](int s, int p) { return s >= 0 && s < static_cast<int>(slam.size()) && p >= 0 && p < static_cast<int>(slam[s].size()); };
  for (const slam::LoopClosure& c : slam::ReadLoopClosuresCsv(path)) {
    if (!valid(c.swath_a, c.ping_a) || !valid(c.swath_b, c.ping_b)) continue;
    json& segments = by_outcome[slam::OutcomeName(c.outcome)];
    if (segments.is_null()) segments = {{"x", json::array()}, {"y", json::array()}, {"count", 0}};
    for (const Eigen::Vector3d& p : {slam[c.swath_a][c.ping_a].position_m, slam[c.swath_b][c.ping_b].position_m}) {
      segments["x"].push_back(std::round(p.y() * 100) / 100);
      segments["y"].push_back(std::round(p.x() * 100) / 100);
    }
    segments["x"].push_back(nullptr);
    segments["y"].push_back(nullptr);
    segments["count"] = segments["count"].get<int>() + 1;
  }
  return by_outcome;
}

// The correction SLAM - DR along the survey (decimated) and at the SLAM positions for the map.
json CorrectionData(const std::vector<Trajectory>& dr, const std::vector<Trajectory>& slam) {
  const eval::Correction c = eval::MeasureCorrection(dr, slam);
  const size_t step = std::max<size_t>(1, c.travelled_m.size() / kMaxPointsPerTrajectory);
  json travelled = json::array(), horizontal = json::array(), vertical = json::array(), x = json::array(),
       y = json::array();
  std::vector<const PingNav*> pings;
  for (const Trajectory& t : slam)
    for (const PingNav& p : t) pings.push_back(&p);
  for (size_t k = 0; k < c.travelled_m.size() && k < pings.size(); k += step) {
    travelled.push_back(std::round(c.travelled_m[k] * 10) / 10);
    horizontal.push_back(std::round(c.horizontal_m[k] * 1000) / 1000);
    vertical.push_back(std::round(c.vertical_m[k] * 1000) / 1000);
    x.push_back(std::round(pings[k]->position_m.y() * 100) / 100);
    y.push_back(std::round(pings[k]->position_m.x() * 100) / 100);
  }
  json starts = json::array();
  for (const double m : c.swath_start_m) starts.push_back(std::round(m * 10) / 10);
  return {{"travelled_m", travelled}, {"horizontal_m", horizontal}, {"vertical_m", vertical},
          {"x", x}, {"y", y}, {"swath_start_m", starts}};
}

// The fixes of fix_residuals.csv (when the run had fixes): position, status, time and the
// horizontal residual along DR and SLAM (null where the fix was not in the graph).
json Fixes(const fs::path& path) {
  json out = json::object();
  if (!fs::exists(path)) return out;
  const io::CsvTable table = io::CsvTable::Read(path);
  const int time = table.RequireColumn("time"), north = table.RequireColumn("north"),
            east = table.RequireColumn("east"), status = table.RequireColumn("status"),
            source = table.RequireColumn("source");
  const int residual[4] = {table.RequireColumn("dr_residual_north_m"), table.RequireColumn("dr_residual_east_m"),
                           table.RequireColumn("slam_residual_north_m"), table.RequireColumn("slam_residual_east_m")};
  json t = json::array(), x = json::array(), y = json::array(), st = json::array(), src = json::array(),
       dr = json::array(), slam = json::array();
  for (const io::CsvRow& row : table.rows()) {
    t.push_back(table.FiniteDouble(row, time));
    x.push_back(std::round(table.FiniteDouble(row, east) * 100) / 100);
    y.push_back(std::round(table.FiniteDouble(row, north) * 100) / 100);
    st.push_back(row.cells[status]);
    src.push_back(row.cells[source]);
    for (int k = 0; k < 2; ++k) {
      json& target = k == 0 ? dr : slam;
      if (row.cells[residual[2 * k]].empty()) {
        target.push_back(nullptr);
      } else {
        const double n = table.FiniteDouble(row, residual[2 * k]), e = table.FiniteDouble(row, residual[2 * k + 1]);
        target.push_back(std::round(std::hypot(n, e) * 1000) / 1000);
      }
    }
  }
  return {{"time", t}, {"x", x}, {"y", y}, {"status", st}, {"source", src}, {"dr_m", dr}, {"slam_m", slam}};
}

// Leaflet's folder (leaflet.js, leaflet.css, images/): $SSS_LEAFLET_DIR, else the one found at
// build time; empty when neither has leaflet.js.
std::string FindLeafletDir() {
  for (const char* candidate : {static_cast<const char*>(std::getenv("SSS_LEAFLET_DIR")), SSS_LEAFLET_DIR_DEFAULT})
    if (candidate && *candidate && fs::exists(fs::path(candidate) / "leaflet.js") &&
        fs::exists(fs::path(candidate) / "leaflet.css"))
      return candidate;
  return "";
}

// leaflet.css with its url(images/...) references inlined as data URIs (the page stays offline,
// and Chromium logs no failed load).
std::string InlineLeafletCss(const fs::path& dir) {
  std::string css = ReadText(dir / "leaflet.css");
  std::string out;
  size_t at = 0;
  while (true) {
    const size_t url = css.find("url(images/", at);
    if (url == std::string::npos) break;
    const size_t end = css.find(')', url);
    if (end == std::string::npos) break;
    const std::string name = css.substr(url + 11, end - url - 11);
    out += css.substr(at, url - at);
    const std::string bytes = fs::exists(dir / "images" / name) ? ReadText(dir / "images" / name) : "";
    out += "url(data:image/png;base64," + Base64(std::vector<uchar>(bytes.begin(), bytes.end())) + ")";
    at = end + 1;
  }
  return out + css.substr(at);
}

// Where a mosaic of the run lies: its GeoTIFF's georeference and size (the PNG's too); read once
// for the viewer and the crops. Empty when the run has no such GeoTIFF.
struct MosaicGrid {
  io::RasterGeoreference g;
  cv::Size size;
};
std::optional<MosaicGrid> ReadMosaicGrid(const fs::path& tif) {
  if (!fs::exists(tif)) return std::nullopt;
  MosaicGrid grid;
  grid.size = io::ReadGeoTiff(tif, &grid.g).size();
  return grid;
}

// The mosaic's bounds [[south, west], [north, east]] (world north, east, m).
json MosaicBounds(const MosaicGrid& m) {
  const io::RasterGeoreference& g = m.g;
  return json::array({json::array({g.north_max_m - m.size.height * g.cell_size_m, g.east_min_m}),
                      json::array({g.north_max_m, g.east_min_m + m.size.width * g.cell_size_m})});
}

struct SeamCropOptions {
  double size_m = 50.0;        // side of a crop, m
  double min_spacing_m = 50.0;  // between the centres of two crops, m
  int count = 3;                // crops, at most
  double min_shared = 0.5;      // share of the crop both mosaics must cover
};

// Where the DR and SLAM mosaics differ most: among the accepted closures' anchor positions (the
// overlaps), the places whose two crops (size_m across, from the PNG overviews placed by
// their GeoTIFFs) differ most in mean |DR - SLAM| (8-bit grey over the pixels both cover); each
// as DR and SLAM JPEG crops side by side. Empty when a mosaic or the closures are missing.
std::string SeamCrops(const fs::path& run_dir, const std::optional<MosaicGrid>& dr_grid,
                      const std::optional<MosaicGrid>& slam_grid, const std::vector<Trajectory>& slam,
                      const SeamCropOptions& o = {}) {
  const fs::path closures = run_dir / "loop_closures.csv";
  if (!fs::exists(closures)) return "";
  struct Layer {
    cv::Mat image;
    io::RasterGeoreference g;
  };
  std::vector<Layer> layers;
  for (const auto& [name, grid] : {std::pair{"mosaic_dr.png", &dr_grid}, std::pair{"mosaic_slam.png", &slam_grid}}) {
    const fs::path png = run_dir / name;
    if (!*grid || !fs::exists(png)) return "";
    Layer l;
    io::RegisterGdalAndCodecsOnce();
    l.image = cv::imread(png.string(), cv::IMREAD_GRAYSCALE);
    l.g = (*grid)->g;
    if (l.image.empty()) return "";
    // The PNG is the GeoTIFF's overview: one pixel per f x f cells.
    mosaic::GroundGrid cells;
    cells.rows = (*grid)->size.height;
    cells.cols = (*grid)->size.width;
    if (mosaic::OverviewSize(cells) != l.image.size()) return "";
    l.g.cell_size_m *= mosaic::OverviewFactor(cells);
    layers.push_back(std::move(l));
  }
  // The crop of one layer around (north, east), resampled to `pixels` square; empty when outside.
  const int pixels = static_cast<int>(std::lround(o.size_m / layers[1].g.cell_size_m));
  auto crop = [&](const Layer& l, const Eigen::Vector2d& centre) {
    const double cell = l.g.cell_size_m;
    const int c0 = static_cast<int>(std::floor((centre.y() - 0.5 * o.size_m - l.g.east_min_m) / cell));
    const int r0 = static_cast<int>(std::floor((l.g.north_max_m - (centre.x() + 0.5 * o.size_m)) / cell));
    const int side = static_cast<int>(std::lround(o.size_m / cell));
    const cv::Rect rect(c0, r0, side, side);
    if ((rect & cv::Rect(0, 0, l.image.cols, l.image.rows)) != rect) return cv::Mat();
    cv::Mat out;
    cv::resize(l.image(rect), out, cv::Size(pixels, pixels), 0, 0, cv::INTER_AREA);
    return out;
  };
  struct Candidate {
    Eigen::Vector2d centre;
    double difference;
    cv::Mat dr, slam;
  };
  std::vector<Candidate> candidates;
  auto valid = [&](int sw, int p) { return sw >= 0 && sw < static_cast<int>(slam.size()) && p >= 0 && p < static_cast<int>(slam[sw].size()); };
  for (const slam::LoopClosure& c : slam::ReadLoopClosuresCsv(closures)) {
    if (c.outcome != slam::ProblemOutcome::kAccepted || !valid(c.swath_a, c.ping_a)) continue;
    const Eigen::Vector2d centre = slam[c.swath_a][c.ping_a].position_m.head<2>();
    bool near = false;
    for (const Candidate& k : candidates) near = near || (k.centre - centre).norm() < 0.5 * o.min_spacing_m;
    if (near) continue;
    const cv::Mat a = crop(layers[0], centre), b = crop(layers[1], centre);
    if (a.empty() || b.empty()) continue;
    const cv::Mat both = (a > 0) & (b > 0);
    const int shared = cv::countNonZero(both);
    if (shared < o.min_shared * pixels * pixels) continue;
    cv::Mat diff;
    cv::absdiff(a, b, diff);
    candidates.push_back({centre, cv::mean(diff, both)[0], a, b});
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& x, const Candidate& y) { return x.difference > y.difference; });
  std::vector<const Candidate*> chosen;
  for (const Candidate& k : candidates) {
    bool near = false;
    for (const Candidate* c : chosen) near = near || (c->centre - k.centre).norm() < o.min_spacing_m;
    if (!near) chosen.push_back(&k);
    if (static_cast<int>(chosen.size()) == o.count) break;
  }
  if (chosen.empty()) return "";
  auto uri = [](const cv::Mat& image) {
    std::vector<uchar> jpeg;
    io::RegisterGdalAndCodecsOnce();
    cv::imencode(".jpg", image, jpeg, {cv::IMWRITE_JPEG_QUALITY, kMosaicJpegQuality});
    return "data:image/jpeg;base64," + Base64(jpeg);
  };
  std::string html = fmt::format(
      "<h2>Where the DR and SLAM mosaics differ most</h2>\n<p>{} of {} places in the overlaps (the accepted "
      "closures' anchor positions), ranked by the mean |DR − SLAM| grey difference of their {:.0f} m crops; DR left, "
      "SLAM right, north up.</p>\n<div class=\"sss-crops\">\n",
      chosen.size(), candidates.size(), o.size_m);
  for (const Candidate* k : chosen)
    html += fmt::format("<figure><img class=\"sss-crop\" alt=\"DR crop\" src=\"{}\"><img class=\"sss-crop\" "
                        "alt=\"SLAM crop\" src=\"{}\"><figcaption>north {:.0f} m, east {:.0f} m: mean |DR − SLAM| "
                        "{:.1f} grey levels</figcaption></figure>\n",
                        uri(k->dr), uri(k->slam), k->centre.x(), k->centre.y(), k->difference);
  return html + "</div>\n";
}

// JSON that is safe inside <script>: no "</" sequence.
std::string ScriptSafe(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') out += "\\";
  }
  return out;
}

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

// The page's own code: builds the plots from the inline data and records its status.
constexpr const char* kPageScript = R"JS(
(function () {
  const data = JSON.parse(document.getElementById('sss-data').textContent);
  const m = data.metrics;
  const layout = (title, x, y, extra) => Object.assign({title: {text: title}, margin: {t: 40, r: 10, b: 90, l: 60},
      xaxis: {title: {text: x}}, yaxis: {title: {text: y}}, legend: {orientation: 'h', y: -0.25}}, extra || {});
  const pairAxis = {title: {text: 'swath pair'}, type: 'category', categoryorder: 'category ascending'};
  const config = {responsive: true, displaylogo: false};
  const pairName = p => p.swath_a + '-' + p.swath_b;
  const plots = [];

  // Top-down trajectories and loop closures.
  const traj = [];
  if (data.reference) traj.push({x: data.reference.x, y: data.reference.y, name: 'reference (' + data.reference_label + ')',
                                 mode: 'lines', line: {color: '#222', width: 2}});
  traj.push({x: data.dr.x, y: data.dr.y, name: 'DR', mode: 'lines', line: {color: '#d62728'}});
  traj.push({x: data.slam.x, y: data.slam.y, name: 'SLAM', mode: 'lines', line: {color: '#1f77b4'}});
  // The correction SLAM - DR as colour along the SLAM trajectory.
  const corr = data.correction;
  traj.push({x: corr.x, y: corr.y, name: '|SLAM - DR|', mode: 'markers', showlegend: false,
             marker: {size: 3, color: corr.horizontal_m, colorscale: 'Viridis', showscale: true,
                      colorbar: {title: {text: '|SLAM - DR| [m]'}, len: 0.6}},
             hovertemplate: '%{marker.color:.2f} m<extra>correction</extra>'});
  // Every relative-pose problem: accepted closures green, rejected ones coloured by reason (the legend hides any).
  const outcomeColour = {accepted: 'rgba(44,160,44,0.6)', rejected_by_graph: 'rgba(214,39,40,0.8)',
                         pair_inconsistent_with_graph: 'rgba(255,215,0,0.8)',
                         inconsistent_with_pair: 'rgba(255,127,14,0.6)', inconsistent_with_dr: 'rgba(148,103,189,0.6)',
                         too_uncertain: 'rgba(127,127,127,0.5)', not_converged: 'rgba(140,86,75,0.5)',
                         no_covariance: 'rgba(227,119,194,0.5)', no_geometry: 'rgba(188,189,34,0.5)',
                         disagreement_not_reduced: 'rgba(23,190,207,0.5)'};
  for (const [outcome, seg] of Object.entries(data.closures))
    traj.push({x: seg.x, y: seg.y, name: (outcome === 'accepted' ? 'loop closures' : 'rejected: ' + outcome.replace(/_/g, ' ')) +
               ' (' + seg.count + ')', mode: 'lines',
               line: {color: outcomeColour[outcome] || 'rgba(0,0,0,0.4)', width: 1}});
  const fx = data.fixes;
  const fixIndex = (pred) => fx && fx.time ? fx.time.map((_, k) => k).filter(k => pred(fx.status[k])) : [];
  const fixStyles = [['used', '#2ca02c', 'circle'], ['rejected', '#e377c2', 'x'], ['outside_span', '#7f7f7f', 'circle-open'],
                     ['in_gap', '#7f7f7f', 'diamond-open']];
  for (const [status, color, symbol] of fixStyles) {
    const idx = fixIndex(s => s === status);
    if (idx.length === 0) continue;
    traj.push({x: idx.map(k => fx.x[k]), y: idx.map(k => fx.y[k]), name: 'fixes: ' + status.replace('_', ' ') +
               ' (' + idx.length + ')', mode: 'markers', text: idx.map(k => fx.source[k] + ' t=' + fx.time[k] + ' s'),
               marker: {color: color, symbol: symbol, size: status === 'used' ? 5 : 8}});
  }
  // Sized to the survey: the plot's height follows the survey's north/east extent (equal axes).
  const finite = v => v.filter(e => e !== null);
  const xs = finite(data.slam.x), ys = finite(data.slam.y);
  const spanE = Math.max(...xs) - Math.min(...xs), spanN = Math.max(...ys) - Math.min(...ys);
  const trajDiv = document.getElementById('plot-trajectory');
  const height = Math.round(Math.min(1000, Math.max(420, (trajDiv.clientWidth || 700) * spanN / Math.max(spanE, 1) + 160)));
  trajDiv.style.height = height + 'px';
  plots.push(Plotly.newPlot('plot-trajectory', traj,
      layout('Trajectories, top down (colour: |SLAM - DR|)', 'east [m]', 'north [m]',
             {height: height, xaxis: {title: {text: 'east [m]'}, constrain: 'domain'},
              yaxis: {title: {text: 'north [m]'}, scaleanchor: 'x', scaleratio: 1, constrain: 'domain'}}),
      config));

  // The correction along the survey, swath boundaries marked.
  plots.push(Plotly.newPlot('plot-correction', [
      {x: corr.travelled_m, y: corr.horizontal_m, name: 'horizontal |SLAM - DR|', mode: 'lines', line: {color: '#1f77b4'}},
      {x: corr.travelled_m, y: corr.vertical_m, name: 'vertical SLAM - DR (down)', mode: 'lines', line: {color: '#ff7f0e'}}],
      layout('Correction along the survey', 'DR distance travelled [m]', 'correction [m]',
             {shapes: corr.swath_start_m.slice(1).map(m => ({type: 'line', x0: m, x1: m, yref: 'paper', y0: 0, y1: 1,
                                                             line: {color: '#999', dash: 'dot', width: 1}}))}),
      config));

  // Closure residuals before (DR) and after (SLAM) the solve, normalised by their sigmas.
  if (document.getElementById('plot-residuals')) {
    const r = m.closure_residuals.closures;
    const acc = r.status.map((_, k) => k).filter(k => r.status[k] === 'accepted');
    const cap = v => Math.min(v, 20);
    plots.push(Plotly.newPlot('plot-residuals', [
        {x: acc.map(k => cap(r.before[k])), name: 'along DR (before)', type: 'histogram', opacity: 0.6,
         marker: {color: '#d62728'}, xbins: {start: 0, end: 20, size: 0.5}},
        {x: acc.map(k => cap(r.after[k])), name: 'along SLAM (after)', type: 'histogram', opacity: 0.6,
         marker: {color: '#1f77b4'}, xbins: {start: 0, end: 20, size: 0.5}}],
        layout('Closure residuals, ' + acc.length + ' accepted (> ' + m.closure_residuals.threshold +
               ': not satisfied)', 'normalised residual [sigmas], capped at 20', 'closures', {barmode: 'overlay'}), config));
  }

  // Fix residuals along DR and SLAM (only when the run had fixes).
  if (document.getElementById('plot-fixes')) {
    const traces = [];
    for (const [key, name, color] of [['dr_m', 'DR', '#d62728'], ['slam_m', 'SLAM', '#1f77b4']])
      for (const used of [true, false]) {
        const idx = fixIndex(s => used ? s === 'used' : s === 'rejected');
        if (idx.length === 0) continue;
        traces.push({x: idx.map(k => fx.time[k]), y: idx.map(k => fx[key][k]), mode: 'markers', type: 'scatter',
                     name: name + (used ? '' : ' (rejected fixes)'),
                     marker: {color: color, symbol: used ? 'circle' : 'x', size: used ? 5 : 8}});
      }
    const f = m.fixes || {};
    const title = 'Fix residuals (' + (f.used || 0) + ' used, ' + (f.rejected || 0) + ' rejected)' +
                  (f.heading_bias ? ', heading bias ' + f.heading_bias.deg.toFixed(3) + ' ± ' +
                                    f.heading_bias.sigma_deg.toFixed(3) + ' deg' : '');
    plots.push(Plotly.newPlot('plot-fixes', traces, layout(title, 'time [s]', '|trajectory - fix| [m]',
                                                          {yaxis: {title: {text: '|trajectory - fix| [m]'}, type: 'log'}}), config));
  }

  // ATE per ping.
  if (m.ate && document.getElementById('plot-ate')) {
    const c = m.ate.per_ping;
    plots.push(Plotly.newPlot('plot-ate', [
        {x: c.travelled_m, y: c.dr_m, name: 'DR', mode: 'lines', line: {color: '#d62728'}},
        {x: c.travelled_m, y: c.slam_m, name: 'SLAM', mode: 'lines', line: {color: '#1f77b4'}}],
        layout('Absolute position error per ping', 'distance travelled [m]', 'error [m]'), config));
  }

  // Landmark consistency per pair.
  if (m.landmark_consistency && document.getElementById('plot-consistency')) {
    const pairs = m.landmark_consistency.pairs;
    const bar = (key, name, color) => ({x: pairs.map(pairName), y: pairs.map(p => p[key] ? p[key].mean_m : null),
                                        name: name, type: 'bar', marker: {color: color}});
    const traces = [bar('dr', 'DR', '#d62728'), bar('slam', 'SLAM', '#1f77b4')];
    if (pairs.length > 0 && pairs[0].reference) traces.push(bar('reference', 'reference', '#7f7f7f'));
    plots.push(Plotly.newPlot('plot-consistency', traces,
        layout('Landmark consistency per swath pair (mean)', 'swath pair', 'distance between seabed points [m]',
               {barmode: 'group', xaxis: pairAxis}), config));
  }

  // Match counts per pair.
  const mp = m.matches_per_pair || [];
  if (mp.length > 0 && document.getElementById('plot-matches')) {
    const traces = [{x: mp.map(pairName), y: mp.map(p => p.matches), name: 'matches', type: 'bar',
                     marker: {color: '#9467bd'}}];
    if (m.match_quality) {
      const q = m.match_quality.pairs;
      traces.push({x: q.map(pairName), y: q.map(p => p.correct), name: 'correct', type: 'bar', marker: {color: '#2ca02c'}});
    }
    if (m.landmark_consistency)
      traces.push({x: m.landmark_consistency.pairs.map(pairName), y: m.landmark_consistency.pairs.map(p => p.correspondences),
                   name: 'correspondences (' + m.landmark_consistency.correspondences + ')', type: 'bar',
                   marker: {color: '#bcbd22'}});
    plots.push(Plotly.newPlot('plot-matches', traces,
        layout('Matches per swath pair', 'swath pair', 'count', {barmode: 'group', xaxis: pairAxis}), config));
  }

  // Correct matches' displacement along the look direction by viewing geometry and ground range:
  // seen from opposite sides, view-dependent appearance shows as a positive offset that grows
  // with range (each sonar sees the point nearer itself).
  if (document.getElementById('plot-view-geometry')) {
    const rows = m.match_quality.view_geometry.by_geometry;
    const traces = [];
    for (const [opposite, name, color] of [[true, 'seen from opposite sides', '#d62728'], [false, 'seen from the same side', '#1f77b4']]) {
      const r = rows.filter(b => b.opposite_sides === opposite);
      if (r.length === 0) continue;
      traces.push({x: r.map(b => 0.5 * (b.ground_range_from_m + b.ground_range_to_m)), y: r.map(b => b.along_look_a_median_m),
                   text: r.map(b => b.correct_matches + ' correct matches'), name: name, mode: 'lines+markers',
                   type: 'scatter', marker: {color: color, size: 8}});
    }
    plots.push(Plotly.newPlot('plot-view-geometry', traces,
        layout('Correct matches: displacement along the look direction', 'mean ground range [m]',
               'median displacement [m] (+ = nearer each sonar)'), config));
  }

  // Loop closures against the truth: one plot per swath pair, the error of every problem's
  // relative pose (along and across track) along swath a, accepted and rejected.
  const container = document.getElementById('closure-plots');
  if (container && m.closure_quality && m.closure_quality.closures.swath_a.length > 0) {
    const c = m.closure_quality.closures;
    for (const p of m.closure_quality.pairs) {
      const id = 'plot-closures-' + p.swath_a + '-' + p.swath_b;
      const div = document.createElement('div');
      div.id = id;
      div.className = 'sss-plot';
      container.appendChild(div);
      const traces = [];
      for (const [axis, color] of [['across_m', '#1f77b4'], ['along_m', '#ff7f0e']])
        for (const accepted of [true, false]) {
          const idx = c.swath_a.map((_, k) => k).filter(k => c.swath_a[k] === p.swath_a && c.swath_b[k] === p.swath_b &&
                                                             (c.status[k] === 'accepted') === accepted);
          if (idx.length === 0) continue;
          traces.push({x: idx.map(k => c.ping_a[k]), y: idx.map(k => c[axis][k]), mode: 'markers', type: 'scatter',
                       name: axis.replace('_m', '') + (accepted ? ' (accepted)' : ' (rejected)'),
                       text: idx.map(k => c.status[k]),
                       marker: {color: accepted ? color : 'rgba(127,127,127,0.6)', symbol: accepted ? 'circle' : 'x', size: 6}});
        }
      const title = 'Closures ' + pairName(p) + ' vs truth: ' +
                    (p.accepted === 0 ? 'none of ' + p.problems + ' accepted'
                                      : 'across median ' + p.across.median_m.toFixed(2) + ' m, RMS ' +
                                        p.across.rms_m.toFixed(2) + ' m; ' + p.accepted + ' of ' + p.problems + ' accepted');
      plots.push(Plotly.newPlot(id, traces, layout(title, 'anchor ping of swath ' + p.swath_a, 'error [m]'), config));
    }
  }

  // The seams: mosaic consistency per overlapping pair along DR and along SLAM.
  if (document.getElementById('plot-seams')) {
    const sp = m.mosaic_consistency.per_pair;
    plots.push(Plotly.newPlot('plot-seams', [
        {x: sp.map(pairName), y: sp.map(p => p.dr), name: 'DR', type: 'bar', marker: {color: '#d62728'}},
        {x: sp.map(pairName), y: sp.map(p => p.slam), name: 'SLAM', type: 'bar', marker: {color: '#1f77b4'}}],
        layout('Seams: mosaic consistency per overlapping pair', 'swath pair', 'NCC of the two swaths (higher = agree)',
               {barmode: 'group', xaxis: pairAxis}), config));
  }

  // The mosaic viewer (Leaflet, CRS.Simple: lat = north, lng = east, in metres): the DR and SLAM
  // mosaics as base layers (the images of the static panel below), trajectories and closures on top.
  const viewerDiv = document.getElementById('mosaic-viewer');
  if (viewerDiv && window.L && data.viewer) {
    const map = L.map('mosaic-viewer', {crs: L.CRS.Simple, minZoom: -6, maxZoom: 6, zoomSnap: 0.25,
                                         attributionControl: false});
    const base = {};
    for (const layer of data.viewer.layers) {
      const img = document.getElementById(layer.image);
      if (img) base[layer.name + ' mosaic'] = L.imageOverlay(img.src, layer.bounds);
    }
    const names = Object.keys(base);
    if (names.length > 0) base[names[names.length - 1]].addTo(map);
    const polyline = (t, colour) => {
      const parts = [];
      let part = [];
      for (let k = 0; k < t.x.length; ++k) {
        if (t.x[k] === null) { if (part.length > 0) parts.push(part); part = []; } else part.push([t.y[k], t.x[k]]);
      }
      if (part.length > 0) parts.push(part);
      return L.polyline(parts, {color: colour, weight: 1.5, interactive: false});
    };
    const overlays = {'DR trajectory': polyline(data.dr, '#d62728'), 'SLAM trajectory': polyline(data.slam, '#1f77b4')};
    overlays['SLAM trajectory'].addTo(map);
    if (data.closures.accepted) overlays['loop closures'] = polyline(data.closures.accepted, '#2ca02c').addTo(map);
    L.control.layers(base, overlays, {collapsed: false}).addTo(map);
    map.fitBounds(L.latLngBounds(data.viewer.layers.map(l => l.bounds).flat()));
    const viewerStatus = document.getElementById('sss-viewer');
    viewerStatus.textContent = 'ready, zoom ' + map.getZoom().toFixed(2);
    if (location.hash === '#zoomtest') {  // the browser test: a scripted zoom must change the view
      const before = map.getZoom(), centre = map.getCenter();
      map.setZoomAround(centre, before + 1, {animate: false});
      viewerStatus.textContent = 'zoom ' + before.toFixed(2) + ' -> ' + map.getZoom().toFixed(2);
    }
  }

  Promise.all(plots).then(() => {
    const missing = Array.from(document.querySelectorAll('.sss-plot'))
        .filter(div => !div.querySelector('.main-svg') && !div.querySelector('.sss-empty')).map(div => div.id);
    if (missing.length > 0) window.sssErrors.push('empty plots: ' + missing.join(', '));
    setStatus();
  }).catch(e => { window.sssErrors.push(String(e)); setStatus(); });
  function setStatus() {
    const status = document.getElementById('sss-status');
    status.textContent = window.sssErrors.length === 0 ? 'ok' : 'errors: ' + window.sssErrors.join(' | ');
    document.body.setAttribute('data-drawn-ms', String(Math.round(performance.now())));
    document.body.setAttribute('data-status', window.sssErrors.length === 0 ? 'ok' : 'error');
  }
})();
)JS";

// Records errors before anything else runs.
constexpr const char* kErrorCapture = R"JS(
window.sssErrors = [];
window.addEventListener('error', e => window.sssErrors.push('error: ' + e.message));
window.addEventListener('unhandledrejection', e => window.sssErrors.push('rejection: ' + e.reason));
(function () {
  const original = console.error;
  console.error = function () {
    window.sssErrors.push('console.error: ' + Array.from(arguments).join(' '));
    original.apply(console, arguments);
  };
})();
)JS";

constexpr const char* kStyle = R"CSS(
body { font-family: system-ui, sans-serif; margin: 1.5em; color: #222; max-width: 1500px; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }
td, th { border: 1px solid #ccc; padding: 0.2em 0.6em; text-align: left; vertical-align: top; }
.grid { display: grid; grid-template-columns: 1fr 1fr; gap: 1em; }
.sss-plot { min-height: 420px; border: 1px solid #eee; }
.mosaics { display: grid; grid-template-columns: 1fr 1fr; gap: 1em; }
.mosaics img { width: 100%; background: #000; }
.sss-empty { color: #777; padding: 2em; }
#sss-status { color: #777; font-size: 0.8em; }
.sss-crops { display: flex; flex-wrap: wrap; gap: 1.5em; }
.sss-crops figure { margin: 0; } .sss-crop { width: 260px; height: 260px; margin-right: 4px; }
.sss-viewer { height: 640px; border: 1px solid #ccc; background: #000; }
#sss-viewer { color: #777; font-size: 0.8em; }
.sss-warnings { border: 2px solid #e6a700; background: #fff8e1; padding: 0.2em 1em; margin: 1em 0; }
)CSS";

std::string Number(const json& j, const char* unit, int decimals = 2) {
  if (!j.is_number()) return "—";
  return fmt::format("{:.{}f}{}", j.get<double>(), decimals, unit);
}

// The warnings of metrics.json, at the top of the page (nothing when there are none).
std::string WarningsList(const json& m) {
  const json warnings = m.value("warnings", json::array());
  if (warnings.empty()) return "";
  std::string items;
  for (const json& w : warnings)
    items += fmt::format("<li><b>{}</b>: {}</li>\n", Escape(w.value("kind", "")), Escape(w.value("text", "")));
  return "<div id=\"sss-warnings\" class=\"sss-warnings\"><h2>Warnings</h2><ul>\n" + items + "</ul></div>\n";
}

// Matches, problems, accepted and rejected per reason (run.json closure_outcomes).
std::string OutcomeTable(const json& m) {
  std::string rows = fmt::format("<tr><td>matches</td><td>{}</td></tr>\n",
                                 m.contains("counts") ? m["counts"].value("matches", 0) : 0);
  int problems = 0;
  for (const auto& [name, count] : m["closure_outcomes"].items()) problems += count.get<int>();
  rows += fmt::format("<tr><td>relative-pose problems</td><td>{}</td></tr>\n", problems);
  for (const auto& [name, count] : m["closure_outcomes"].items())
    if (count.get<int>() > 0) rows += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", Escape(name), count.get<int>());
  return "<table><tr><th>what</th><th>count</th></tr>\n" + rows + "</table>\n";
}

// Per swath pair: the accepted closures' normalised residuals before and after the solve.
std::string ClosureResidualTable(const json& m) {
  const json& r = m["closure_residuals"];
  std::string rows;
  for (const json& p : r["pairs"])
    rows += fmt::format("<tr><td>{}-{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                        p["swath_a"].get<int>(), p["swath_b"].get<int>(), p["accepted"].get<int>(),
                        Number(p["median_before"], ""), Number(p["median_after"], ""), Number(p["max_after"], ""),
                        p["not_satisfied"].get<int>());
  return fmt::format("<p>Each accepted closure's relative pose against the trajectory's, along and across track and in "
                     "yaw, each over its sigma (floored as in the graph's test), combined (3 degrees of freedom). "
                     "Above {} the solution does not satisfy it.</p>\n<table><tr><th>pair</th><th>accepted</th>"
                     "<th>median before (DR)</th><th>median after (SLAM)</th><th>max after</th><th>not satisfied</th>"
                     "</tr>\n{}</table>\n",
                     Number(r["threshold"], ""), rows);
}

std::string HeadlineTable(const json& m) {
  std::string rows;
  auto row = [&](const std::string& what, const std::string& dr, const std::string& slam) {
    rows += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td></tr>\n", Escape(what), dr, slam);
  };
  if (m.contains("ate")) {
    row("ATE RMSE (" + m["ate"]["reference"].get<std::string>() + ")", Number(m["ate"]["dr"]["rmse_m"], " m"),
        Number(m["ate"]["slam"]["rmse_m"], " m"));
    row("ATE median / max", Number(m["ate"]["dr"]["median_m"], "") + " / " + Number(m["ate"]["dr"]["max_m"], " m"),
        Number(m["ate"]["slam"]["median_m"], "") + " / " + Number(m["ate"]["slam"]["max_m"], " m"));
    row("ATE horizontal / vertical RMSE",
        Number(m["ate"]["dr"]["horizontal_rmse_m"], "") + " / " + Number(m["ate"]["dr"]["vertical_rmse_m"], " m"),
        Number(m["ate"]["slam"]["horizontal_rmse_m"], "") + " / " + Number(m["ate"]["slam"]["vertical_rmse_m"], " m"));
  }
  if (m.contains("observable_ate"))
    row("observable ATE RMSE (after the best rotation + scale about the first ping)",
        Number(m["observable_ate"]["dr"]["rmse_m"], " m"), Number(m["observable_ate"]["slam"]["rmse_m"], " m"));
  if (m.contains("closure_quality")) {
    const json& o = m["closure_quality"]["overall"];
    rows += fmt::format("<tr><td>loop closures vs truth</td><td colspan=2>{} of {} accepted; across track median {} "
                        "RMS {}; along track median {} RMS {}</td></tr>\n",
                        o["accepted"].get<int>(), o["problems"].get<int>(), Number(o["across"]["median_m"], " m"),
                        Number(o["across"]["rms_m"], " m"), Number(o["along"]["median_m"], " m"),
                        Number(o["along"]["rms_m"], " m"));
  }
  if (m.contains("dr_calibration")) {
    const json& c = m["dr_calibration"];
    std::string value = c.value("speed_scale_used", true)
                            ? fmt::format("{} ± {}", Number(json(100.0 * c["speed_scale_error"].get<double>()), " %", 3),
                                          Number(json(100.0 * c["speed_scale_sigma"].get<double>()), " %", 3))
                            : std::string("not used (the DR's scale kept)");
    if (c.contains("pairs")) {
      const json& p = c["pairs"];
      std::string per_pair;
      for (const json& q : p["per_pair"])
        per_pair += fmt::format("{}{}-{}: {:+.3f} %", per_pair.empty() ? "" : ", ", q["swaths"][0].get<int>(),
                                q["swaths"][1].get<int>(), 100.0 * q["speed_scale"].get<double>());
      value += fmt::format("; consecutive swath pairs: mean {:+.3f} %, t = {:.1f}{} ({})", 100.0 * p["mean"].get<double>(),
                           p["t"].get<double>(), p["significant"].get<bool>() ? ", used" : ", not significant",
                           per_pair);
    }
    rows += fmt::format("<tr><td>DR speed-scale error</td><td colspan=2>{}</td></tr>\n", Escape(value));
  }
  if (m.contains("fixes")) {
    const json& f = m["fixes"];
    std::string bias;
    if (f.contains("heading_bias"))
      bias = fmt::format("; INS heading bias {} ± {}", Number(f["heading_bias"]["deg"], " deg", 3),
                         Number(f["heading_bias"]["sigma_deg"], " deg", 3));
    rows += fmt::format("<tr><td>position fixes</td><td colspan=2>{} used, {} rejected as outliers, {} outside the "
                        "time span, {} in gaps{}</td></tr>\n",
                        f.value("used", 0), f.value("rejected", 0), f.value("outside_span", 0), f.value("in_gap", 0),
                        Escape(bias));
  }
  if (m.contains("rpe"))
    row(fmt::format("RPE per {:.0f} m (mean)", m["rpe"]["segment_length_m"].get<double>()),
        Number(m["rpe"]["dr"]["translation"]["mean_m"], " m"), Number(m["rpe"]["slam"]["translation"]["mean_m"], " m"));
  if (m.contains("landmark_consistency"))
    row("landmark consistency (mean)", Number(m["landmark_consistency"]["dr"]["distance"]["mean_m"], " m"),
        Number(m["landmark_consistency"]["slam"]["distance"]["mean_m"], " m"));
  if (m.contains("landmark_depth_error"))
    rows += fmt::format("<tr><td>landmark depth error (mean)</td><td colspan=2>{} with the depth prior, {} without</td></tr>\n",
                        Number(m["landmark_depth_error"]["with_prior"]["absolute"]["mean_m"], " m"),
                        Number(m["landmark_depth_error"]["without_prior"]["absolute"]["mean_m"], " m"));
  if (m.contains("mosaic_consistency"))
    row("mosaic consistency (NCC)", Number(m["mosaic_consistency"]["dr"], "", 3),
        Number(m["mosaic_consistency"]["slam"], "", 3));
  if (m.contains("match_quality"))
    rows += fmt::format("<tr><td>matches ({})</td><td colspan=2>{} matches, {} correct ({:.2f} %)</td></tr>\n",
                        Escape(m["match_quality"]["matches"].get<std::string>()),
                        m["match_quality"]["overall"]["matches"].get<int>(),
                        m["match_quality"]["overall"]["correct"].get<int>(),
                        100.0 * m["match_quality"]["overall"]["precision"].get<double>());
  return "<table><tr><th>metric</th><th>DR</th><th>SLAM</th></tr>\n" + rows + "</table>\n";
}

std::string KeyValueTable(const json& object) {
  std::string rows;
  for (const auto& [key, value] : object.items())
    rows += fmt::format("<tr><td>{}</td><td>{}</td></tr>\n", Escape(key), Escape(value.dump()));
  return "<table>\n" + rows + "</table>\n";
}

std::string StagesTable(const json& stages) {
  std::string rows;
  for (const json& s : stages)
    rows += fmt::format("<tr><td>{}</td><td>{:.2f}</td><td>{:.0f}</td><td>{}</td></tr>\n",
                        Escape(s.value("stage", "")), s.value("seconds", 0.0), s.value("peak_rss_mib", 0.0),
                        Escape(s.value("summary", "")));
  return "<table><tr><th>stage</th><th>time [s]</th><th>peak memory [MiB]</th><th>summary</th></tr>\n" + rows +
         "</table>\n";
}

}  // namespace

std::string FindPlotlyJs(const std::string& explicit_path) {
  if (!explicit_path.empty()) return explicit_path;
  if (const char* env = std::getenv("SSS_PLOTLY_JS"); env && *env && fs::exists(env)) return env;
  if (const std::string built = SSS_PLOTLY_JS_DEFAULT; !built.empty() && fs::exists(built)) return built;
  return "";
}

std::string WriteEvaluationReport(const fs::path& run_dir, const json& metrics,
                                  const std::optional<std::vector<Trajectory>>& reference,
                                  const std::vector<Trajectory>& dr, const std::vector<Trajectory>& slam,
                                  const std::string& plotly_path) {
  const std::string plotly_file = FindPlotlyJs(plotly_path);
  if (plotly_file.empty())
    return "report.html not written: plotly.min.js not found (run scripts/setup, or give --plotly FILE or "
           "SSS_PLOTLY_JS)";
  const std::string plotly = ReadText(plotly_file);

  json data;
  data["metrics"] = metrics;
  // Every match's errors stay in metrics.json: the page plots their summary by viewing geometry.
  if (metrics.contains("match_quality") && metrics["match_quality"].contains("view_geometry"))
    data["metrics"]["match_quality"]["view_geometry"].erase("per_match");
  data["dr"] = TopDown(dr);
  data["slam"] = TopDown(slam);
  if (reference) {
    data["reference"] = TopDown(*reference);
    data["reference_label"] = metrics.contains("ate") ? metrics["ate"]["reference"] : json("reference");
  }
  data["closures"] = ClosureSegments(run_dir / "loop_closures.csv", slam);
  data["fixes"] = Fixes(run_dir / "fix_residuals.csv");
  data["correction"] = CorrectionData(dr, slam);
  const bool with_fixes = !data["fixes"].empty();

  const std::string dr_mosaic = MosaicDataUri(run_dir / "mosaic_dr.png");
  const std::string slam_mosaic = MosaicDataUri(run_dir / "mosaic_slam.png");
  auto mosaic = [](const std::string& uri, const char* name, const char* id) {
    return uri.empty() ? fmt::format("<div><h3>{}</h3><p class=\"sss-empty\">no mosaic in the run</p></div>", name)
                       : fmt::format("<div><h3>{}</h3><img id=\"{}\" alt=\"{} mosaic\" src=\"{}\"></div>", name, id,
                                     name, uri);
  };
  const std::optional<MosaicGrid> dr_grid = ReadMosaicGrid(run_dir / "mosaic_dr.tif");
  const std::optional<MosaicGrid> slam_grid = ReadMosaicGrid(run_dir / "mosaic_slam.tif");
  // The viewer: both mosaics with their GeoTIFF bounds, when Leaflet is there.
  const std::string leaflet_dir = FindLeafletDir();
  std::string viewer_head;
  if (!leaflet_dir.empty() && (!dr_mosaic.empty() || !slam_mosaic.empty())) {
    json layers = json::array();
    for (const auto& [name, uri, id, grid] :
         {std::tuple<const char*, const std::string*, const char*, const std::optional<MosaicGrid>*>{
              "DR", &dr_mosaic, "mosaic-img-dr", &dr_grid},
          {"SLAM", &slam_mosaic, "mosaic-img-slam", &slam_grid}})
      if (!uri->empty() && *grid) layers.push_back({{"name", name}, {"image", id}, {"bounds", MosaicBounds(**grid)}});
    if (!layers.empty()) {
      data["viewer"] = {{"layers", layers}};
      viewer_head = "<style>" + InlineLeafletCss(leaflet_dir) + "</style>\n<script>" +
                    ReadText(fs::path(leaflet_dir) / "leaflet.js") + "\n</script>\n";
    }
  }
  std::string skipped;
  for (const json& s : metrics.value("skipped", json::array()))
    skipped += fmt::format("<li><b>{}</b>: {}</li>\n", Escape(s.value("metric", "")), Escape(s.value("reason", "")));

  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  html += "<title>sss-slam evaluation: " + Escape(run_dir.string()) + "</title>\n";
  html += "<style>" + std::string(kStyle) + "</style>\n";
  html += "<script>" + std::string(kErrorCapture) + "</script>\n";
  html += "<script>" + plotly + "\n</script>\n" + viewer_head + "</head><body>\n";
  html += "<h1>sss-slam evaluation: " + Escape(run_dir.string()) + "</h1>\n";
  html += "<p>Survey: " + Escape(metrics.value("survey", json("not found")).dump()) +
          "; correspondences used by the run: " + Escape(metrics.value("correspondences_used_by_run", "")) + "</p>\n";
  html += WarningsList(metrics);
  html += HeadlineTable(metrics);
  // Only the panels that can be drawn; what was skipped is listed at the end.
  const bool with_matches = !metrics.value("matches_per_pair", json::array()).empty();
  const bool with_residuals = metrics.contains("closure_residuals") && !metrics["closure_residuals"]["pairs"].empty();
  html += "<div class=\"grid\">\n<div id=\"plot-trajectory\" class=\"sss-plot\"></div>\n"
          "<div id=\"plot-correction\" class=\"sss-plot\"></div>\n";
  if (metrics.contains("ate")) html += "<div id=\"plot-ate\" class=\"sss-plot\"></div>\n";
  if (metrics.contains("landmark_consistency")) html += "<div id=\"plot-consistency\" class=\"sss-plot\"></div>\n";
  if (with_matches) html += "<div id=\"plot-matches\" class=\"sss-plot\"></div>\n";
  if (metrics.contains("match_quality") && metrics["match_quality"].contains("view_geometry"))
    html += "<div id=\"plot-view-geometry\" class=\"sss-plot\"></div>\n";
  if (with_residuals) html += "<div id=\"plot-residuals\" class=\"sss-plot\"></div>\n";
  if (metrics.contains("mosaic_consistency") && !metrics["mosaic_consistency"].value("per_pair", json::array()).empty())
    html += "<div id=\"plot-seams\" class=\"sss-plot\"></div>\n";
  if (with_fixes) html += "<div id=\"plot-fixes\" class=\"sss-plot\"></div>\n";
  html += "</div>\n";
  if (metrics.contains("closure_outcomes")) html += "<h2>Relative-pose problems per outcome</h2>\n" + OutcomeTable(metrics);
  if (with_residuals) html += "<h2>Loop closures against the solution</h2>\n" + ClosureResidualTable(metrics);
  if (metrics.contains("closure_quality"))
    html += "<h2>Loop closures against the truth</h2>\n<div id=\"closure-plots\" class=\"grid\"></div>\n";
  if (data.contains("viewer"))
    html += "<h2>Mosaic viewer</h2>\n<p>Zoom and pan; the layer control switches between the DR and the SLAM "
            "mosaic and shows the trajectories and closures. The full-resolution GeoTIFFs (mosaic_dr.tif, "
            "mosaic_slam.tif) are in the run folder.</p>\n<div id=\"mosaic-viewer\" class=\"sss-viewer\"></div>\n"
            "<pre id=\"sss-viewer\">loading</pre>\n";
  html += SeamCrops(run_dir, dr_grid, slam_grid, slam);
  if (!dr_mosaic.empty() || !slam_mosaic.empty())
    html += "<h2>Mosaics</h2>\n<div class=\"mosaics\">" + mosaic(dr_mosaic, "DR", "mosaic-img-dr") +
            mosaic(slam_mosaic, "SLAM", "mosaic-img-slam") + "</div>\n";
  if (metrics.contains("stages")) html += "<h2>Stages</h2>\n" + StagesTable(metrics["stages"]);
  if (metrics.contains("counts")) html += "<h2>Counts</h2>\n" + KeyValueTable(metrics["counts"]);
  if (metrics.contains("config")) html += "<h2>Configuration</h2>\n" + KeyValueTable(metrics["config"]);
  if (!skipped.empty()) html += "<h2>Skipped metrics</h2>\n<ul>\n" + skipped + "</ul>\n";
  html += "<pre id=\"sss-status\">running</pre>\n";
  html += "<script id=\"sss-data\" type=\"application/json\">" + ScriptSafe(data.dump()) + "</script>\n";
  html += "<script>" + std::string(kPageScript) + "</script>\n</body></html>\n";
  const fs::path path = run_dir / "report.html";
  io::WriteFileAtomically(path, html);
  return "wrote " + path.string();
}

}  // namespace sss::report
