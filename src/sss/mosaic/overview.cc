#include "sss/mosaic/overview.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "sss/core/parallel.h"
#include "sss/viz/preview.h"

namespace sss::mosaic {

int OverviewFactor(const GroundGrid& grid, int max_size_px) {
  const int longer = std::max({grid.rows, grid.cols, 1});
  return (longer + std::max(max_size_px, 1) - 1) / std::max(max_size_px, 1);
}

cv::Size OverviewSize(const GroundGrid& grid, int max_size_px) {
  const int f = OverviewFactor(grid, max_size_px);
  return {(grid.cols + f - 1) / f, (grid.rows + f - 1) / f};
}

Overviews::Overviews(const GroundGrid& grid, int max_size_px, int threads)
    : grid_(grid), f_(OverviewFactor(grid, max_size_px)), threads_(threads) {
  const cv::Size size = OverviewSize(grid, max_size_px);
  mean_ = cv::Mat_<float>(size, std::numeric_limits<float>::quiet_NaN());
  most_ = cv::Mat_<uchar>(size, uchar{0});
}

namespace {
void CheckRows(const char* what, int row0, int expected_row0, int rows, int cols, const GroundGrid& grid) {
  if (row0 != expected_row0 || cols != grid.cols || row0 + rows > grid.rows)
    throw std::invalid_argument(std::string("Overviews::") + what + ": expected rows from " +
                                std::to_string(expected_row0) + " of " + std::to_string(grid.cols) +
                                " columns, at most " + std::to_string(grid.rows - expected_row0) + ", got rows from " +
                                std::to_string(row0) + ", " + std::to_string(rows) + " x " + std::to_string(cols));
}
}  // namespace

void Overviews::AddIntensity(int row0, const cv::Mat_<float>& rows) {
  if (rows.empty()) return;
  CheckRows("AddIntensity", row0, intensity_rows_, rows.rows, rows.cols, grid_);
  const int end = row0 + rows.rows;
  intensity_rows_ = end;
  if (f_ == 1) {  // the overview is the intensity
    rows.copyTo(mean_.rowRange(row0, end));
    return;
  }
  const int first = row0 / f_, last = (end - 1) / f_;  // overview rows these rows reach
  std::vector<LogMean> carry;
  ParallelFor(first, last + 1, [&](int r) {
    std::vector<LogMean> means = r == first && row0 % f_ != 0 ? carried_ : std::vector<LogMean>(mean_.cols);
    for (int rr = std::max(r * f_, row0); rr < std::min((r + 1) * f_, end); ++rr) {
      const float* row = rows[rr - row0];
      for (int c = 0; c < rows.cols; ++c) means[c / f_].Add(row[c]);
    }
    if ((r + 1) * f_ > end && end < grid_.rows) {  // the next rows complete it
      carry = std::move(means);
      return;
    }
    for (int c = 0; c < mean_.cols; ++c)
      if (means[c].count() > 0) mean_(r, c) = static_cast<float>(std::exp(means[c].Mean()));
  }, threads_, 16);
  carried_ = std::move(carry);
}

void Overviews::AddCoverage(int row0, const cv::Mat_<uchar>& rows) {
  if (rows.empty()) return;
  CheckRows("AddCoverage", row0, coverage_rows_, rows.rows, rows.cols, grid_);
  coverage_rows_ = row0 + rows.rows;
  const int cols = rows.cols;
  for (int r = 0; r < rows.rows; ++r) {  // row by row, f columns at a time (no division per cell)
    const uchar* in = rows[r];
    uchar* overview = most_[(row0 + r) / f_];
    for (int c0 = 0, c = 0; c0 < cols; c0 += f_, ++c) {
      uchar m = overview[c];
      for (int k = c0; k < std::min(c0 + f_, cols); ++k) m = std::max(m, in[k]);
      overview[c] = m;
    }
  }
}

cv::Mat Overviews::RenderMosaic() const {
  viz::WaterfallPreviewOptions options;
  options.max_width_px = std::max(mean_.cols, 1);
  return viz::RenderWaterfallPreview(mean_, options);
}

cv::Mat Overviews::RenderCoverage() const {
  static const cv::Vec3b kColours[] = {{0, 0, 0},     {110, 110, 110}, {200, 160, 60},
                                       {60, 200, 60}, {40, 200, 230},  {40, 100, 240}, {200, 60, 200}};
  cv::Mat_<cv::Vec3b> out(most_.size());
  for (int r = 0; r < out.rows; ++r) {
    const uchar* count = most_[r];
    cv::Vec3b* colour = out[r];
    for (int c = 0; c < out.cols; ++c) colour[c] = kColours[std::min<int>(count[c], 6)];
  }
  return out;
}

cv::Mat RenderMosaic(const Mosaic& mosaic, int max_size_px, int threads) {
  if (mosaic.intensity.empty() || OverviewFactor(mosaic.grid, max_size_px) == 1) {
    // Every cell fits: the picture of the intensity itself (Overviews would copy it first).
    viz::WaterfallPreviewOptions options;
    options.max_width_px = std::max(mosaic.intensity.cols, 1);
    return viz::RenderWaterfallPreview(mosaic.intensity, options);
  }
  Overviews overviews(mosaic.grid, max_size_px, threads);
  overviews.AddIntensity(0, mosaic.intensity);
  return overviews.RenderMosaic();
}

cv::Mat RenderCoverage(const Mosaic& mosaic, int max_size_px) {
  if (mosaic.coverage.empty()) return cv::Mat_<cv::Vec3b>();
  Overviews overviews(mosaic.grid, max_size_px, 1);
  overviews.AddCoverage(0, mosaic.coverage);
  return overviews.RenderCoverage();
}

}  // namespace sss::mosaic
