#include "sss/viz/preview.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "sss/core/statistics.h"

namespace sss::viz {
namespace {

cv::Mat ToGrey(const cv::Mat_<float>& image, double lo, double hi) {
  cv::Mat grey;
  const double scale = hi > lo ? 255.0 / (hi - lo) : 1.0;
  image.convertTo(grey, CV_8U, scale, -lo * scale);
  return grey;
}

}  // namespace

cv::Mat RenderWaterfallPreview(const cv::Mat_<float>& waterfall,
                               const WaterfallPreviewOptions& options) {
  if (waterfall.empty()) return {};
  // Log of the positive finite samples; the stretch is computed from them alone.
  cv::Mat_<float> logged(waterfall.size());
  std::vector<float> values;
  values.reserve(waterfall.total());
  for (int r = 0; r < waterfall.rows; ++r)
    for (int c = 0; c < waterfall.cols; ++c) {
      const float v = waterfall(r, c);
      const bool valid = std::isfinite(v) && v > 0.0f;
      logged(r, c) = valid ? std::log(v) : std::numeric_limits<float>::quiet_NaN();
      if (valid) values.push_back(logged(r, c));
    }
  if (values.empty()) return cv::Mat(waterfall.size(), CV_8U, cv::Scalar(0));
  const RobustLevels levels = RobustLevelsOf(values);
  const double lo = levels.median - options.black_spreads * levels.spread;
  const double hi = levels.median + options.white_spreads * levels.spread;
  // Samples without data (zero, NaN) are drawn black.
  for (float& v : logged)
    if (!std::isfinite(v)) v = static_cast<float>(lo);
  if (waterfall.cols > options.max_width_px) {
    const double scale = static_cast<double>(options.max_width_px) / waterfall.cols;
    cv::resize(logged, logged, cv::Size(), scale, scale, cv::INTER_AREA);
  }
  return ToGrey(logged, lo, hi);
}

cv::Mat RenderSeabedMap(const BathymetryGrid& bathymetry, const cv::Mat_<float>& reflectivity,
                        const std::vector<Track>& tracks, const SeabedMapOptions& options) {
  if (bathymetry.Empty()) return {};
  const int rows = bathymetry.Rows(), cols = bathymetry.Cols();
  const double scale = std::min(1.0, static_cast<double>(options.max_size_px) / std::max(rows, cols));
  // Hillshade: light from the north-west, 45 degrees up.
  cv::Mat_<float> shade(rows, cols, 0.5f);
  const Eigen::Vector3d light = Eigen::Vector3d(-1.0, -1.0, -1.4).normalized();  // NED, towards the sun
  for (int r = 1; r + 1 < rows; ++r)
    for (int c = 1; c + 1 < cols; ++c) {
      const double dn = (bathymetry.depth_m(r + 1, c) - bathymetry.depth_m(r - 1, c)) /
                        (2.0 * bathymetry.cell_size_m);
      const double de = (bathymetry.depth_m(r, c + 1) - bathymetry.depth_m(r, c - 1)) /
                        (2.0 * bathymetry.cell_size_m);
      const Eigen::Vector3d up = Eigen::Vector3d(dn, de, -1.0).normalized();
      shade(r, c) = static_cast<float>(std::max(0.0, up.dot(light)));
    }
  cv::Mat_<float> grey(rows, cols, 0.5f);
  if (!reflectivity.empty()) {
    cv::Mat_<float> logged;
    cv::log(cv::max(reflectivity, 1e-6f), logged);
    double lo = 0, hi = 0;
    cv::minMaxLoc(logged, &lo, &hi);
    grey = (logged - lo) / std::max(hi - lo, 1e-9);
  }
  cv::Mat_<float> mix = (1.0 - options.hillshade_weight) * grey + options.hillshade_weight * shade;
  cv::Mat small;
  cv::resize(mix, small, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::flip(small, small, 0);  // grid rows run north; image rows run south
  cv::Mat grey8, map;
  small.convertTo(grey8, CV_8U, 255.0);
  cv::cvtColor(grey8, map, cv::COLOR_GRAY2BGR);

  auto to_pixel = [&](const Eigen::Vector3d& p) {
    const double col = (p.y() - bathymetry.origin_east_m) / bathymetry.cell_size_m * scale;
    const double row = (p.x() - bathymetry.origin_north_m) / bathymetry.cell_size_m * scale;
    return cv::Point(static_cast<int>(std::lround(col)),
                     static_cast<int>(std::lround(map.rows - 1 - row)));
  };
  const double font = std::clamp(std::max(map.rows, map.cols) / 2000.0, 0.4, 0.8);
  int legend_row = static_cast<int>(40 * font);
  for (const Track& track : tracks) {
    for (const Trajectory& swath : track.swaths)
      for (size_t i = 1; i < swath.size(); ++i)
        cv::line(map, to_pixel(swath[i - 1].position_m), to_pixel(swath[i].position_m),
                 track.colour_bgr, options.track_thickness_px, cv::LINE_AA);
    cv::putText(map, track.label, cv::Point(10, legend_row), cv::FONT_HERSHEY_SIMPLEX, font,
                track.colour_bgr, font > 0.5 ? 2 : 1, cv::LINE_AA);
    legend_row += static_cast<int>(40 * font);
  }
  return map;
}

cv::Mat Montage(const std::vector<cv::Mat>& images, const std::vector<std::string>& captions,
                const MontageOptions& options) {
  constexpr int kGap = 20, kCaption = 40;
  const bool row = options.layout == MontageLayout::kRow;
  std::vector<cv::Mat> scaled;
  int width = row ? kGap : options.size_px + 2 * kGap;
  int height = row ? options.size_px + kCaption + kGap : kGap;
  for (const cv::Mat& image : images) {
    cv::Mat colour, resized;
    if (image.channels() == 1)
      cv::cvtColor(image, colour, cv::COLOR_GRAY2BGR);
    else
      colour = image;
    const double s = static_cast<double>(options.size_px) / (row ? colour.rows : colour.cols);
    cv::resize(colour, resized, cv::Size(), s, s, s < 1.0 ? cv::INTER_AREA : cv::INTER_LINEAR);
    if (row) width += resized.cols + kGap;
    else height += kCaption + resized.rows + kGap;
    scaled.push_back(resized);
  }
  cv::Mat canvas(height, width, CV_8UC3, cv::Scalar(30, 30, 30));
  int x = kGap, y = 0;
  for (size_t i = 0; i < scaled.size(); ++i) {
    if (i < captions.size())
      cv::putText(canvas, captions[i], cv::Point(x, y + 28), cv::FONT_HERSHEY_SIMPLEX, 0.8,
                  cv::Scalar(235, 235, 235), 2, cv::LINE_AA);
    scaled[i].copyTo(canvas(cv::Rect(x, y + kCaption, scaled[i].cols, scaled[i].rows)));
    if (row) x += scaled[i].cols + kGap;
    else y += kCaption + scaled[i].rows + kGap;
  }
  return canvas;
}

}  // namespace sss::viz
