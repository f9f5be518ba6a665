#pragma once
// The pictures of a mosaic (PNG): overviews of the blended intensity and of the coverage count,
// from a whole mosaic or band by band as DrawMosaicInBands draws it.

#include <vector>

#include <opencv2/core.hpp>

#include "sss/mosaic/log_mean.h"
#include "sss/mosaic/mosaic.h"

namespace sss::mosaic {

// The pictures below are overviews: a grid larger than max_size_px on its longer side is drawn
// with one pixel per f x f cells, f = OverviewFactor, the smallest integer that fits it (the
// GeoTIFFs keep every cell). Pixel (0, 0) starts at the grid's corner; OverviewSize is the
// picture's (width, height), ceil(cols / f) x ceil(rows / f).
constexpr int kOverviewMaxSizePx = 4096;
int OverviewFactor(const GroundGrid& grid, int max_size_px = kOverviewMaxSizePx);
cv::Size OverviewSize(const GroundGrid& grid, int max_size_px = kOverviewMaxSizePx);

// 8-bit picture of the blended mosaic (log intensity, robust stretch; no data = black).
// `threads`: 0 = all cores (the picture is the same for any).
cv::Mat RenderMosaic(const Mosaic& mosaic, int max_size_px = kOverviewMaxSizePx, int threads = 0);
// Colour picture of the coverage count (0 = black, 1 = grey, 2, 3, ... = warmer colours).
cv::Mat RenderCoverage(const Mosaic& mosaic, int max_size_px = kOverviewMaxSizePx);

// The two pictures made band by band: each overview pixel is the mean log intensity of the cells
// with data among its f x f (the stretch is taken from the overview), and the most swaths seen in
// them; the bands come in row order, any number of rows each (a pixel's cells may be in two
// bands). The pictures are RenderMosaic's and RenderCoverage's of the whole mosaic, bit for bit.
// Memory: the two overviews (at most 4096 x 4096 x 5 bytes).
class Overviews {
 public:
  // `threads`: 0 = all cores.
  explicit Overviews(const GroundGrid& grid, int max_size_px = kOverviewMaxSizePx, int threads = 0);

  // Mosaic rows [row0, row0 + rows) of the intensity or the coverage, after the rows before them.
  // Throws std::invalid_argument for rows out of order or of another width.
  void AddIntensity(int row0, const cv::Mat_<float>& rows);
  void AddCoverage(int row0, const cv::Mat_<uchar>& rows);
  void Add(const MosaicBand& band) {
    AddIntensity(band.row0, band.intensity);
    AddCoverage(band.row0, band.coverage);
  }

  cv::Mat RenderMosaic() const;    // once every row is added
  cv::Mat RenderCoverage() const;  // once every row is added

 private:
  GroundGrid grid_;
  int f_ = 1, threads_ = 0;
  cv::Mat_<float> mean_;  // the overview of the intensity; NaN = no data
  cv::Mat_<uchar> most_;  // the most swaths seen per overview pixel
  int intensity_rows_ = 0, coverage_rows_ = 0;  // mosaic rows added so far
  std::vector<LogMean> carried_;  // the means of the overview row the last band ended inside
};

}  // namespace sss::mosaic
