#include "sss/mosaic/mosaic.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "sss/core/parallel.h"
#include "sss/viz/preview.h"

namespace sss::mosaic {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kWorst = std::numeric_limits<float>::infinity();

// The grid around every usable canonical pixel (turns and other masked pings do not count).
GroundGrid GridAround(const std::vector<image::CanonicalSwath>& canonical,
                      const std::vector<image::SwathGeoreference>& geos, const MosaicOptions& o) {
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (size_t s = 0; s < geos.size(); ++s) {
    const RangeAxis& axis = canonical[s].ground_axis;
    const cv::Mat_<uchar>& mask = o.turns == TurnPings::kInclude ? canonical[s].mask_with_turns : canonical[s].mask;
    for (int p = 0; p < geos[s].NumPings(); ++p)
      for (Side side : {Side::kPort, Side::kStarboard}) {
        int farthest = -1, nearest = -1;
        for (int b = 0; b < axis.bins_per_side; ++b)
          if (mask(p, axis.ColumnOfBin(b, side))) {
            if (nearest < 0) nearest = b;
            farthest = b;
          }
        if (farthest < 0) continue;
        for (int b : {nearest, farthest}) {
          const Eigen::Vector2d v = geos[s].SampleGround(p, side, (b + 0.5) * axis.bin_size_m).point_world_m.head<2>();
          lo = lo.cwiseMin(v);
          hi = hi.cwiseMax(v);
        }
      }
  }
  GroundGrid grid;
  grid.resolution_m = o.resolution_m;
  if (lo.x() > hi.x()) return grid;  // nothing usable
  lo -= Eigen::Vector2d::Constant(o.margin_m);
  hi += Eigen::Vector2d::Constant(o.margin_m);
  grid.north_max_m = hi.x();
  grid.east_min_m = lo.y();
  grid.rows = static_cast<int>(std::ceil((hi.x() - lo.x()) / o.resolution_m));
  grid.cols = static_cast<int>(std::ceil((hi.y() - lo.y()) / o.resolution_m));
  return grid;
}

// Inverts the bilinear map X(s, t) = (1-t)((1-s)A + sB) + t((1-s)D + sC): the affine inverse of
// the parallelogram at A rejects cells far outside at once; Newton's method refines the rest.
class QuadInverse {
 public:
  QuadInverse(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
              const Eigen::Vector2d& d)
      : a_(a), ab_(b - a), ad_(d - a), twist_(c - d - (b - a)) {
    Eigen::Matrix2d j;
    j.col(0) = ab_;
    j.col(1) = ad_;
    valid_ = std::abs(j.determinant()) > 1e-12;
    if (valid_) affine_inverse_ = j.inverse();
  }

  bool Invert(const Eigen::Vector2d& x, double* s_out, double* t_out) const {
    if (!valid_) return false;
    Eigen::Vector2d st = affine_inverse_ * (x - a_);
    constexpr double kReject = 0.25, kEps = 1e-6;
    if (st.x() < -kReject || st.x() > 1 + kReject || st.y() < -kReject || st.y() > 1 + kReject) return false;
    for (int it = 0; it < 3; ++it) {
      const double s = st.x(), t = st.y();
      const Eigen::Vector2d f = a_ + s * ab_ + t * ad_ + s * t * twist_ - x;
      Eigen::Matrix2d j;
      j.col(0) = ab_ + t * twist_;
      j.col(1) = ad_ + s * twist_;
      const double det = j.determinant();
      if (std::abs(det) < 1e-12) return false;
      st -= j.inverse() * f;
    }
    *s_out = st.x();
    *t_out = st.y();
    return st.x() >= -kEps && st.x() <= 1.0 + kEps && st.y() >= -kEps && st.y() <= 1.0 + kEps;
  }

 private:
  Eigen::Vector2d a_, ab_, ad_, twist_;
  Eigen::Matrix2d affine_inverse_;
  bool valid_ = false;
};

// Canonical intensity at a fractional (ping, column): bilinear when the four neighbours are
// usable, else the nearest pixel if usable, else NaN.
float SampleCanonical(const image::CanonicalSwath& c, const cv::Mat_<uchar>& mask, double ping,
                      double column) {
  const int p0 = std::clamp(static_cast<int>(std::floor(ping)), 0, c.intensity.rows - 1);
  const int c0 = std::clamp(static_cast<int>(std::floor(column)), 0, c.intensity.cols - 1);
  const int p1 = std::min(p0 + 1, c.intensity.rows - 1), c1 = std::min(c0 + 1, c.intensity.cols - 1);
  const double tp = std::clamp(ping - p0, 0.0, 1.0), tc = std::clamp(column - c0, 0.0, 1.0);
  if (mask(p0, c0) && mask(p0, c1) && mask(p1, c0) && mask(p1, c1)) {
    const double top = (1 - tc) * c.intensity(p0, c0) + tc * c.intensity(p0, c1);
    const double bottom = (1 - tc) * c.intensity(p1, c0) + tc * c.intensity(p1, c1);
    return static_cast<float>((1 - tp) * top + tp * bottom);
  }
  const int pn = tp < 0.5 ? p0 : p1, cn = tc < 0.5 ? c0 : c1;
  return mask(pn, cn) ? c.intensity(pn, cn) : kNaN;
}

// A swath's quads: the ground positions of its column-block edges, ping by ping and side by side,
// and the blocks worth drawing (a usable pixel on either ping).
struct SwathQuads {
  std::vector<int> edges;                                    // block edges, bins
  std::vector<std::vector<Eigen::Vector2d>> position[2];     // [side][ping][edge], world north/east
  cv::Rect window;                                           // fine-grid cells the quads may touch
};

bool BlockUsable(const cv::Mat_<uchar>& mask, const RangeAxis& axis, Side side, int p, int b0, int b1) {
  for (int b = b0; b <= b1; ++b)
    if (mask(p, axis.ColumnOfBin(b, side)) || mask(p + 1, axis.ColumnOfBin(b, side))) return true;
  return false;
}

// Cell range of the quad (a, b, c, d) on `grid`, clipped: rows [r0, r1], cols [c0, c1].
void QuadCells(const GroundGrid& grid, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
               const Eigen::Vector2d& d, int* r0, int* r1, int* c0, int* c1) {
  const Eigen::Vector2d lo = a.cwiseMin(b).cwiseMin(c).cwiseMin(d);
  const Eigen::Vector2d hi = a.cwiseMax(b).cwiseMax(c).cwiseMax(d);
  *r0 = std::max(0, static_cast<int>(std::floor((grid.north_max_m - hi.x()) / grid.resolution_m - 0.5)));
  *r1 = std::min(grid.rows - 1, static_cast<int>(std::ceil((grid.north_max_m - lo.x()) / grid.resolution_m - 0.5)));
  *c0 = std::max(0, static_cast<int>(std::floor((lo.y() - grid.east_min_m) / grid.resolution_m - 0.5)));
  *c1 = std::min(grid.cols - 1, static_cast<int>(std::ceil((hi.y() - grid.east_min_m) / grid.resolution_m - 0.5)));
}

// The quads of a swath and the window of the grid they touch, aligned to `align` cells (so that
// k x k block means of the window fall on the grid's blocks).
SwathQuads MakeQuads(const image::CanonicalSwath& canonical, const image::SwathGeoreference& geo,
                     const GroundGrid& grid, const MosaicOptions& o, int align) {
  SwathQuads q;
  const RangeAxis& axis = canonical.ground_axis;
  const cv::Mat_<uchar>& mask = o.turns == TurnPings::kInclude ? canonical.mask_with_turns : canonical.mask;
  const int bins = axis.bins_per_side;
  const int step = std::max(1, o.columns_per_quad);
  for (int b = 0; b < bins - 1; b += step) q.edges.push_back(b);
  q.edges.push_back(bins - 1);
  int r_lo = grid.rows, r_hi = -1, c_lo = grid.cols, c_hi = -1;
  for (Side side : {Side::kPort, Side::kStarboard}) {
    std::vector<std::vector<Eigen::Vector2d>>& pos = q.position[side == Side::kPort ? 0 : 1];
    pos.resize(geo.NumPings());
    for (int p = 0; p < geo.NumPings(); ++p)
      for (int b : q.edges) pos[p].push_back(geo.SampleGround(p, side, (b + 0.5) * axis.bin_size_m).point_world_m.head<2>());
    for (int p = 0; p + 1 < geo.NumPings(); ++p)
      for (size_t e = 0; e + 1 < q.edges.size(); ++e) {
        if (!BlockUsable(mask, axis, side, p, q.edges[e], q.edges[e + 1])) continue;
        int r0, r1, c0, c1;
        QuadCells(grid, pos[p][e], pos[p][e + 1], pos[p + 1][e + 1], pos[p + 1][e], &r0, &r1, &c0, &c1);
        if (r0 > r1 || c0 > c1) continue;
        r_lo = std::min(r_lo, r0), r_hi = std::max(r_hi, r1), c_lo = std::min(c_lo, c0), c_hi = std::max(c_hi, c1);
      }
  }
  if (r_hi < r_lo || c_hi < c_lo) return q;  // nothing to draw: an empty window
  r_lo -= r_lo % align, c_lo -= c_lo % align;
  r_hi = std::min(grid.rows, (r_hi / align + 1) * align), c_hi = std::min(grid.cols, (c_hi / align + 1) * align);
  q.window = cv::Rect(c_lo, r_lo, c_hi - c_lo, r_hi - r_lo);
  return q;
}

// Draws the swath into `value` and `quality`, which cover q.window of `grid`.
void RasteriseSwath(const image::CanonicalSwath& canonical, const SwathQuads& q, const GroundGrid& grid,
                    const MosaicOptions& o, cv::Mat_<float>& value, cv::Mat_<float>& quality) {
  const RangeAxis& axis = canonical.ground_axis;
  const cv::Mat_<uchar>& mask = o.turns == TurnPings::kInclude ? canonical.mask_with_turns : canonical.mask;
  const int bins = axis.bins_per_side;
  const double preferred = o.preferred_range_fraction * bins * axis.bin_size_m;
  const int wr = q.window.y, wc = q.window.x;
  for (Side side : {Side::kPort, Side::kStarboard}) {
    const std::vector<std::vector<Eigen::Vector2d>>& pos = q.position[side == Side::kPort ? 0 : 1];
    for (int p = 0; p + 1 < static_cast<int>(pos.size()); ++p) {
      const std::vector<Eigen::Vector2d>& current = pos[p];
      const std::vector<Eigen::Vector2d>& next = pos[p + 1];
      for (size_t e = 0; e + 1 < q.edges.size(); ++e) {
        const int b0 = q.edges[e], b1 = q.edges[e + 1];
        if (!BlockUsable(mask, axis, side, p, b0, b1)) continue;  // no usable pixel on either ping
        const Eigen::Vector2d a = current[e], bq = current[e + 1], c = next[e + 1], d = next[e];
        const QuadInverse inverse(a, bq, c, d);
        int row_min, row_max, col_min, col_max;
        QuadCells(grid, a, bq, c, d, &row_min, &row_max, &col_min, &col_max);
        for (int r = row_min; r <= row_max; ++r)
          for (int col = col_min; col <= col_max; ++col) {
            const Eigen::Vector2d x(grid.north_max_m - (r + 0.5) * grid.resolution_m,
                                    grid.east_min_m + (col + 0.5) * grid.resolution_m);
            double s = 0.0, t = 0.0;
            if (!inverse.Invert(x, &s, &t)) continue;
            const double bin = b0 + s * (b1 - b0);
            const double score = std::abs((bin + 0.5) * axis.bin_size_m - preferred);
            float& best = quality(r - wr, col - wc);
            if (score >= best) continue;
            const double column = side == Side::kPort ? bins - 1 - bin : bins + bin;
            const float v = SampleCanonical(canonical, mask, p + t, column);
            if (!std::isfinite(v)) continue;
            value(r - wr, col - wc) = v;
            best = static_cast<float>(score);
          }
      }
    }
  }
}

}  // namespace

std::string MosaicOptions::Check() const {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) return "resolution_m: expected a number > 0";
  if (!(preferred_range_fraction >= 0.0 && preferred_range_fraction <= 1.0))
    return "preferred_range_fraction: expected a number in [0, 1]";
  if (columns_per_quad < 1) return "columns_per_quad: expected an integer >= 1";
  if (!(margin_m >= 0.0)) return "margin_m: expected a number >= 0";
  if (!(max_sample_spacing_m > 0.0)) return "max_sample_spacing_m: expected a number > 0";
  if (threads < 0) return "threads: expected an integer >= 0";
  return "";
}

std::string ConsistencyOptions::Check() const {
  if (!(cell_m > 0.0)) return "cell_m: expected a number > 0";
  if (!(min_cell_fill > 0.0 && min_cell_fill <= 1.0)) return "min_cell_fill: expected a number in (0, 1]";
  if (min_shared_cells < 1) return "min_shared_cells: expected an integer >= 1";
  return "";
}

namespace {

// NaN-aware mean of k x k blocks.
cv::Mat_<float> BlockMean(const cv::Mat_<float>& fine, int k) {
  if (k == 1) return fine;
  cv::Mat_<float> out(fine.rows / k, fine.cols / k, kNaN);
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c) {
      double sum = 0.0;
      int n = 0;
      for (int rr = r * k; rr < (r + 1) * k; ++rr)
        for (int cc = c * k; cc < (c + 1) * k; ++cc)
          if (std::isfinite(fine(rr, cc))) sum += fine(rr, cc), ++n;
      if (n > 0) out(r, c) = static_cast<float>(sum / n);
    }
  return out;
}

}  // namespace

Mosaic BuildMosaic(const std::vector<image::CanonicalSwath>& canonical,
                   const std::vector<image::SwathGeoreference>& geos, const MosaicOptions& o) {
  if (canonical.size() != geos.size()) throw std::invalid_argument("BuildMosaic: one georeference per swath");
  Mosaic mosaic;
  if (canonical.empty()) return mosaic;
  mosaic.grid = GridAround(canonical, geos, o);
  // Rasterise on sub-cells of at most max_sample_spacing_m, then average them into the cells.
  const int k = std::max(1, static_cast<int>(std::ceil(o.resolution_m / o.max_sample_spacing_m - 1e-9)));
  GroundGrid fine = mosaic.grid;
  fine.resolution_m = mosaic.grid.resolution_m / k;
  fine.rows *= k;
  fine.cols *= k;
  const int n = static_cast<int>(canonical.size());
  // Each swath is drawn into the window of the grid it touches only (a line covers a strip of a
  // survey: the full grid per swath held n times the memory and blended n times the cells).
  std::vector<cv::Mat_<float>> layers(n), quality(n);
  std::vector<cv::Rect> windows(n);
  ParallelFor(0, n, [&](int s) {
    const SwathQuads quads = MakeQuads(canonical[s], geos[s], fine, o, k);
    windows[s] = quads.window;
    layers[s] = cv::Mat_<float>(quads.window.height, quads.window.width, kNaN);
    quality[s] = cv::Mat_<float>(quads.window.height, quads.window.width, kWorst);
    RasteriseSwath(canonical[s], quads, fine, o, layers[s], quality[s]);
  }, o.threads);

  cv::Mat_<float> blended(fine.rows, fine.cols, kNaN);
  ParallelFor(0, fine.rows, [&](int r) {
    // The swaths whose window holds row r, and the columns where each one's starts and ends.
    std::vector<int> here;
    for (int s = 0; s < n; ++s)
      if (r >= windows[s].y && r < windows[s].y + windows[s].height) here.push_back(s);
    if (here.empty()) return;
    int c_lo = fine.cols, c_hi = 0;
    for (const int s : here) c_lo = std::min(c_lo, windows[s].x), c_hi = std::max(c_hi, windows[s].x + windows[s].width);
    for (int c = c_lo; c < c_hi; ++c) {
      float best = kWorst, chosen = kNaN;
      double sum = 0.0;
      int count = 0;
      for (const int s : here) {  // in swath order, as the blend's ties are broken
        const cv::Rect& w = windows[s];
        if (c < w.x || c >= w.x + w.width) continue;
        const float v = layers[s](r - w.y, c - w.x);
        if (!std::isfinite(v)) continue;
        ++count;
        sum += v;
        const float q = quality[s](r - w.y, c - w.x);
        if (q < best) best = q, chosen = v;
      }
      if (count > 0) blended(r, c) = o.blend == Blend::kBestRange ? chosen : static_cast<float>(sum / count);
    }
  }, o.threads, 16);
  quality.clear();
  mosaic.intensity = BlockMean(blended, k);
  blended.release();
  mosaic.layers.resize(n);
  mosaic.layer_windows.resize(n);
  for (int s = 0; s < n; ++s) {
    mosaic.layers[s] = BlockMean(layers[s], k);
    layers[s].release();
    mosaic.layer_windows[s] = cv::Rect(windows[s].x / k, windows[s].y / k, mosaic.layers[s].cols, mosaic.layers[s].rows);
  }
  mosaic.coverage = cv::Mat_<uchar>(mosaic.grid.rows, mosaic.grid.cols, uchar{0});
  for (int s = 0; s < n; ++s) {
    const cv::Rect& w = mosaic.layer_windows[s];
    for (int r = 0; r < w.height; ++r)
      for (int c = 0; c < w.width; ++c)
        if (std::isfinite(mosaic.layers[s](r, c)) && mosaic.coverage(w.y + r, w.x + c) < 255)
          ++mosaic.coverage(w.y + r, w.x + c);
  }
  return mosaic;
}

cv::Mat RenderMosaic(const Mosaic& mosaic) {
  viz::WaterfallPreviewOptions options;
  options.max_width_px = std::max(mosaic.intensity.cols, 1);
  return viz::RenderWaterfallPreview(mosaic.intensity, options);
}

cv::Mat RenderCoverage(const Mosaic& mosaic) {
  static const cv::Vec3b kColours[] = {{0, 0, 0},     {110, 110, 110}, {200, 160, 60},
                                       {60, 200, 60}, {40, 200, 230},  {40, 100, 240}, {200, 60, 200}};
  cv::Mat out(mosaic.coverage.size(), CV_8UC3);
  for (int r = 0; r < out.rows; ++r)
    for (int c = 0; c < out.cols; ++c)
      out.at<cv::Vec3b>(r, c) = kColours[std::min<int>(mosaic.coverage(r, c), 6)];
  return out;
}

ConsistencyReport MeasureConsistency(const Mosaic& mosaic, const ConsistencyOptions& o) {
  ConsistencyReport report;
  const GroundGrid& g = mosaic.grid;
  const int f = std::max(1, static_cast<int>(std::lround(o.cell_m / g.resolution_m)));
  const int rows = g.rows / f, cols = g.cols / f;
  std::vector<cv::Mat_<float>> coarse;
  for (size_t s = 0; s < mosaic.layers.size(); ++s) {
    const cv::Mat_<float>& layer = mosaic.layers[s];
    const cv::Rect w = s < mosaic.layer_windows.size() ? mosaic.layer_windows[s] : cv::Rect(0, 0, g.cols, g.rows);
    cv::Mat_<float> out(rows, cols, kNaN);
    // Only the coarse cells that meet the layer's window; the rest of the grid is not seen.
    const int r_begin = w.y / f, r_end = std::min(rows, (w.y + w.height + f - 1) / f);
    const int c_begin = w.x / f, c_end = std::min(cols, (w.x + w.width + f - 1) / f);
    for (int r = r_begin; r < r_end; ++r)
      for (int c = c_begin; c < c_end; ++c) {
        double sum = 0.0;
        int count = 0;
        for (int rr = std::max(r * f, w.y); rr < std::min((r + 1) * f, w.y + w.height); ++rr)
          for (int cc = std::max(c * f, w.x); cc < std::min((c + 1) * f, w.x + w.width); ++cc) {
            const float v = layer(rr - w.y, cc - w.x);
            if (std::isfinite(v) && v > 0.0f) sum += std::log(v), ++count;
          }
        if (count >= o.min_cell_fill * f * f) out(r, c) = static_cast<float>(sum / count);
      }
    coarse.push_back(out);
  }
  double weighted = 0.0;
  int weight = 0;
  for (size_t a = 0; a < coarse.size(); ++a)
    for (size_t b = a + 1; b < coarse.size(); ++b) {
      double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
      int n = 0;
      for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
          const double x = coarse[a](r, c), y = coarse[b](r, c);
          if (!std::isfinite(x) || !std::isfinite(y)) continue;
          sa += x, sb += y, saa += x * x, sbb += y * y, sab += x * y, ++n;
        }
      if (n < o.min_shared_cells) continue;
      const double cov = sab - sa * sb / n;
      const double var = std::sqrt(std::max(saa - sa * sa / n, 0.0) * std::max(sbb - sb * sb / n, 0.0));
      PairConsistency pair{static_cast<int>(a), static_cast<int>(b), n,
                           n * f * f * g.resolution_m * g.resolution_m, var > 0 ? cov / var : 0.0};
      report.pairs.push_back(pair);
      weighted += pair.ncc * n;
      weight += n;
    }
  report.scored_pairs = static_cast<int>(report.pairs.size());
  report.mean_ncc = weight > 0 ? weighted / weight : 0.0;
  return report;
}

}  // namespace sss::mosaic
