#pragma once
// Pictures for people: waterfall previews and a top-down seabed map with tracks. Rendering only;
// writing files is the caller's job.

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sss/core/bathymetry.h"
#include "sss/core/survey.h"

namespace sss::viz {

struct WaterfallPreviewOptions {
  int max_width_px = 1600;          // the preview is shrunk (area averaging) to at most this width
  // The log values are stretched around their median m with the robust spread
  // s = interquartile range / 1.349: [m - black_spreads * s, m + white_spreads * s] -> [0, 255].
  double black_spreads = 3.0;
  double white_spreads = 2.5;
};

// 8-bit grey preview of a waterfall (rows = pings, time downwards; port left, starboard right).
// Log display with a robust stretch, so intensity and amplitude data look the same.
cv::Mat RenderWaterfallPreview(const cv::Mat_<float>& waterfall,
                               const WaterfallPreviewOptions& options = {});

struct Track {
  std::string label;
  cv::Scalar colour_bgr;
  std::vector<Trajectory> swaths;
};

struct SeabedMapOptions {
  int max_size_px = 1600;         // longest side of the map, px
  double hillshade_weight = 0.5;  // share of hillshading in the grey value, 0..1
  int track_thickness_px = 2;
};

// Top-down map, north up: reflectivity shaded by the bathymetry's relief, with tracks drawn on it.
cv::Mat RenderSeabedMap(const BathymetryGrid& bathymetry, const cv::Mat_<float>& reflectivity,
                        const std::vector<Track>& tracks, const SeabedMapOptions& options = {});

enum class MontageLayout {
  kRow,     // side by side, scaled to a common height
  kColumn,  // one above the other, scaled to a common width
};

struct MontageOptions {
  MontageLayout layout = MontageLayout::kRow;
  int size_px = 900;  // the common height (kRow) or width (kColumn), px
};

// Places images on a dark background with a caption above each.
cv::Mat Montage(const std::vector<cv::Mat>& images, const std::vector<std::string>& captions,
                const MontageOptions& options = {});

}  // namespace sss::viz
