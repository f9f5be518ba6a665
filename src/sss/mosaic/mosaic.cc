#include "sss/mosaic/mosaic.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "sss/core/cpu.h"
#ifdef SSS_HAVE_AVX2_KERNELS
#include <immintrin.h>
#define SSS_MOSAIC_AVX2 1  // DrawSpanAvx2, chosen at run time
#endif

#include "sss/core/huge_pages.h"
#include "sss/core/lazy_zero.h"
#include "sss/core/parallel.h"
#include "sss/mosaic/log_mean.h"

namespace sss::mosaic {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// The blend's score (|ground range - preferred range|, lower is better) is kept in steps of
// kScoreStep_m as 16 bits (half the memory of a float for the grids and windows; scores within
// a step count as equal: the earlier swath keeps the cell). kWorst = no sample yet. The mosaic's
// grid keeps Rank = kWorst - score instead (higher is better, 0 = no sample yet), so that its
// untouched cells are zero bytes (LazyZeroMat: no memory until written).
using Score = uint16_t;
constexpr double kScoreStep_m = 0.004;
constexpr Score kWorst = std::numeric_limits<Score>::max();
constexpr double kPerScoreStep = 1.0 / kScoreStep_m;
Score ScoreOfSteps(double steps) {  // steps >= 0; rounds half up
  return static_cast<Score>(static_cast<int>(std::min(steps, static_cast<double>(kWorst - 1)) + 0.5));
}

// The grid around every usable canonical pixel (turns and other masked pings do not count).
GroundGrid GridAround(const SwathSource& swaths, const std::vector<image::SwathGeoreference>& geos,
                      const MosaicOptions& o) {
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (size_t s = 0; s < geos.size(); ++s) {
    const RangeAxis& axis = geos[s].ground_axis();
    const UsableBins usable = swaths.usable(static_cast<int>(s));
    for (int p = 0; p < geos[s].NumPings() && p < static_cast<int>(usable.per_ping.size()); ++p)
      for (Side side : {Side::kPort, Side::kStarboard}) {
        const int k = side == Side::kPort ? 0 : 2;
        if (usable.per_ping[p][k] < 0) continue;
        for (int b : {usable.per_ping[p][k], usable.per_ping[p][k + 1]}) {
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

// Inverts the bilinear map X(s, t) = A + s AB + t AD + s t W (W = C - D - AB, the twist) over
// the cells of a grid row. The affine inverse M of the parallelogram at A gives
// M (X - A) = (s, t) + s t M W, so it is off by at most |M W| (per component) inside the quad:
// that bounds the columns worth trying along a row, and when it is negligible (neighbouring
// pings barely turn) it is the answer; otherwise a chord or Newton step refines it.
class QuadInverse {
 public:
  // `cell_m`: the grid's cell size (the step between the columns of a row).
  QuadInverse(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
              const Eigen::Vector2d& d, double cell_m)
      : a_(a), ab_(b - a), ad_(d - a), twist_(c - d - (b - a)) {
    const double det = ab_.x() * ad_.y() - ad_.x() * ab_.y();
    valid_ = std::abs(det) > 1e-12;
    if (valid_) {
      inverse_ << ad_.y() / det, -ad_.x() / det, -ab_.y() / det, ab_.x() / det;
      twist_in_quad_ = inverse_ * twist_;
      margin_ = twist_in_quad_.cwiseAbs().maxCoeff() + kEps;
      // Chord steps until the error, <= margin^(steps + 1), is below kOneStep^2 (1e-4 of the quad).
      for (double e = margin_ * margin_; e > kOneStep * kOneStep && chord_steps_ < 16; e *= margin_) ++chord_steps_;
      step_ = inverse_.col(1) * cell_m;  // per column (east)
      for (int k = 0; k < 2; ++k) inverse_step_[k] = std::abs(step_[k]) < 1e-15 ? 0.0 : 1.0 / step_[k];
    }
  }
  bool valid() const { return valid_; }

  // A grid row inside the quad: its columns [c0, c1] whose centres may lie in the quad, and
  // the affine guess st0 + col * step() along it.
  struct Row {
    Eigen::Vector2d offset0;  // X(column 0) - A, m
    Eigen::Vector2d st0;      // affine (s, t) at column 0
    int c0 = 0, c1 = -1;
  };
  const Eigen::Vector2d& step() const { return step_; }
  int chord_steps() const { return chord_steps_; }
  const Eigen::Vector2d& twist_in_quad() const { return twist_in_quad_; }
  static constexpr double kInsideEps = 1e-6;  // Invert's inside tolerance (kEps), for the AVX2 loop

  // Row `row` of grid `g`, clipped to columns [col_min, col_max]; false when no column is left.
  bool RowSpan(const GroundGrid& g, int row, int col_min, int col_max, Row* out) const {
    out->offset0 = Eigen::Vector2d(g.north_max_m - (row + 0.5) * g.resolution_m, g.east_min_m + 0.5 * g.resolution_m) - a_;
    out->st0 = inverse_ * out->offset0;
    const Eigen::Vector2d& st0 = out->st0;
    double lo = col_min, hi = col_max;
    for (int k = 0; k < 2; ++k) {  // -margin <= st0[k] + col * step[k] <= 1 + margin
      if (inverse_step_[k] == 0.0) {
        if (st0[k] < -margin_ || st0[k] > 1.0 + margin_) return false;
        continue;
      }
      const double u = (-margin_ - st0[k]) * inverse_step_[k], v = (1.0 + margin_ - st0[k]) * inverse_step_[k];
      lo = std::max(lo, std::min(u, v));
      hi = std::min(hi, std::max(u, v));
    }
    out->c0 = static_cast<int>(std::ceil(lo - 1e-9));
    out->c1 = static_cast<int>(std::floor(hi + 1e-9));
    return out->c0 <= out->c1;
  }

  // How a row's affine guesses are refined (see Invert).
  enum class Refine { kNone, kChord, kNewton };
  Refine refine() const { return margin_ <= kNegligible ? Refine::kNone : margin_ < kChordMax ? Refine::kChord : Refine::kNewton; }

  // (s, t) of the point A + offset, from its affine guess `st0` = M offset (within the margin:
  // RowSpan's columns). The affine guess is off by e <= margin (in quad fractions). As the guess
  // solves the affine part exactly (A + s AB + t AD = x), the residual of the bilinear map is
  // s t W, and mapping it back through the same affine inverse gives the fixed-point iteration
  // (s, t) = guess - s t M W (a chord step: the Jacobian differs from the affine one by t W and
  // s W), each step multiplying the error by <= margin, without a division per cell. Where
  // neighbouring pings barely turn (margin < 1e-2) one step leaves < 1e-4 of the quad, as a
  // Newton step would; more twisted quads take the steps that reach the same bound, and strongly
  // twisted ones (sharp turns, margin >= kChordMax) Newton steps.
  template <Refine kRefine>
  bool Invert(const Eigen::Vector2d& offset, const Eigen::Vector2d& st0, double* s_out, double* t_out) const {
    double s = st0.x(), t = st0.y();
    if constexpr (kRefine == Refine::kChord) {
      // Fixed-point iteration (s, t) = guess - s t M W: each step multiplies the error by <= margin.
      const double s0 = s, t0 = t;
      for (int k = 0; k < chord_steps_; ++k) {
        const double st = s * t;
        s = s0 - st * twist_in_quad_.x();
        t = t0 - st * twist_in_quad_.y();
      }
    } else if constexpr (kRefine == Refine::kNewton) {
      for (int it = 0; it < 3; ++it) {
        const double fx = s * ab_.x() + t * ad_.x() + s * t * twist_.x() - offset.x();
        const double fy = s * ab_.y() + t * ad_.y() + s * t * twist_.y() - offset.y();
        const double j00 = ab_.x() + t * twist_.x(), j10 = ab_.y() + t * twist_.y();
        const double j01 = ad_.x() + s * twist_.x(), j11 = ad_.y() + s * twist_.y();
        const double det = j00 * j11 - j01 * j10;
        if (std::abs(det) < 1e-12) return false;
        const double ds = (j11 * fx - j01 * fy) / det, dt = (j00 * fy - j10 * fx) / det;
        s -= ds;
        t -= dt;
        if (std::abs(ds) + std::abs(dt) < 1e-12) break;  // converged (quadratically)
      }
    }
    *s_out = s;
    *t_out = t;
    return s >= -kEps && s <= 1.0 + kEps && t >= -kEps && t <= 1.0 + kEps;
  }

 private:
  static constexpr double kEps = kInsideEps;   // a cell centre on an edge belongs to both quads
  static constexpr double kNegligible = 2e-6;  // margin (in quad fractions) left to the affine guess
  static constexpr double kOneStep = 1e-2;     // margin below which one chord step is enough
  static constexpr double kChordMax = 0.2;     // margin below which chord steps are taken (above: Newton)
  Eigen::Vector2d a_, ab_, ad_, twist_;
  Eigen::Matrix2d inverse_;
  Eigen::Vector2d twist_in_quad_ = Eigen::Vector2d::Zero();  // M W
  Eigen::Vector2d step_ = Eigen::Vector2d::Zero(), inverse_step_ = Eigen::Vector2d::Zero();
  double margin_ = 0.0;
  int chord_steps_ = 1;
  bool valid_ = false;
};

// Canonical intensity at a fractional (ping, column) between rows `ping0` and `ping0` + 1 (their
// intensity and mask rows given): bilinear when the four neighbours are usable, else the nearest
// pixel if usable, else NaN.
struct CanonicalRows {
  const float* value[2];
  const uchar* mask[2];
};
// `kAllUsable`: the caller knows the four neighbours are usable (the mask is not read). Inlined:
// it runs once per drawn cell.
template <bool kAllUsable>
[[gnu::always_inline]] inline float SampleCanonical(const CanonicalRows& rows, int cols, double tp, double column) {
  const int c0 = std::clamp(static_cast<int>(std::floor(column)), 0, cols - 1);
  const int c1 = std::min(c0 + 1, cols - 1);
  tp = std::clamp(tp, 0.0, 1.0);
  const double tc = std::clamp(column - c0, 0.0, 1.0);
  if (kAllUsable || (rows.mask[0][c0] && rows.mask[0][c1] && rows.mask[1][c0] && rows.mask[1][c1])) {
    const double top = (1 - tc) * rows.value[0][c0] + tc * rows.value[0][c1];
    const double bottom = (1 - tc) * rows.value[1][c0] + tc * rows.value[1][c1];
    return static_cast<float>((1 - tp) * top + tp * bottom);
  }
  const int pn = tp < 0.5 ? 0 : 1, cn = tc < 0.5 ? c0 : c1;
  return rows.mask[pn][cn] ? rows.value[pn][cn] : kNaN;
}

// One grid row of a quad, as DrawSpanAvx2 needs it.
struct SpanArgs {
  double s0, t0, ds, dt;    // affine guess at grid column 0, and per column
  double mw_s, mw_t;        // the twist in quad fractions (M W)
  int chord_steps;
  double score0, score1;    // score steps, linear in s
  double column0, column1;  // canonical column, linear in s
  const float* value0;      // canonical rows of the ping pair
  const float* value1;
  int cols;                 // canonical columns
};
#ifdef SSS_MOSAIC_AVX2
// The cells [c0, c1] of one grid row of a quad whose pixels are all usable, refined by
// `chord_steps` chord steps (0: the affine guess), four at a time with AVX2: the scalar loop's
// arithmetic operation by operation (no FMA, the same roundings), so both give the same bits.
// The last group of fewer than 4 cells too, its lanes past c1 left undrawn. Returns c1 + 1.
[[gnu::target("avx2")]] int DrawSpanAvx2(const SpanArgs& a, int c0, int c1, Score* quality_row, float* value_row) {
  const __m256d lo = _mm256_set1_pd(-QuadInverse::kInsideEps), hi = _mm256_set1_pd(1.0 + QuadInverse::kInsideEps);
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), half = _mm256_set1_pd(0.5);
  const __m256d worst = _mm256_set1_pd(static_cast<double>(kWorst - 1));
  const __m256d sign = _mm256_set1_pd(-0.0);
  const __m128i last_column = _mm_set1_epi32(a.cols - 1), zero_i = _mm_setzero_si128(), one_i = _mm_set1_epi32(1);
  const __m128 exponent = _mm_castsi128_ps(_mm_set1_epi32(0x7f800000));
  int col = c0;
  for (; col <= c1; col += 4) {
    const int lanes = (1 << std::min(4, c1 - col + 1)) - 1;  // the cells of [col, col + 3] within the span
    const __m256d column = _mm256_setr_pd(col, col + 1, col + 2, col + 3);
    const __m256d s_guess = _mm256_add_pd(_mm256_set1_pd(a.s0), _mm256_mul_pd(column, _mm256_set1_pd(a.ds)));
    const __m256d t_guess = _mm256_add_pd(_mm256_set1_pd(a.t0), _mm256_mul_pd(column, _mm256_set1_pd(a.dt)));
    __m256d s = s_guess, t = t_guess;
    for (int k = 0; k < a.chord_steps; ++k) {
      const __m256d st = _mm256_mul_pd(s, t);
      s = _mm256_sub_pd(s_guess, _mm256_mul_pd(st, _mm256_set1_pd(a.mw_s)));
      t = _mm256_sub_pd(t_guess, _mm256_mul_pd(st, _mm256_set1_pd(a.mw_t)));
    }
    const __m256d inside = _mm256_and_pd(_mm256_and_pd(_mm256_cmp_pd(s, lo, _CMP_GE_OQ), _mm256_cmp_pd(s, hi, _CMP_LE_OQ)),
                                         _mm256_and_pd(_mm256_cmp_pd(t, lo, _CMP_GE_OQ), _mm256_cmp_pd(t, hi, _CMP_LE_OQ)));
    if ((_mm256_movemask_pd(inside) & lanes) == 0) continue;
    // ScoreOfSteps(|score0 + s score1|): min(steps, kWorst - 1) + 0.5, truncated.
    const __m256d steps = _mm256_andnot_pd(sign, _mm256_add_pd(_mm256_set1_pd(a.score0), _mm256_mul_pd(s, _mm256_set1_pd(a.score1))));
    const __m128i score = _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_min_pd(worst, steps), half));
    // (A short last group reads only its own cells: the row may end there.)
    alignas(16) Score tail[4] = {kWorst, kWorst, kWorst, kWorst};
    if (lanes != 0xF) std::copy(quality_row + col, quality_row + c1 + 1, tail);
    const Score* quality = lanes == 0xF ? quality_row + col : tail;
    const __m128i best = _mm_cvtepu16_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(quality)));
    const __m128i better = _mm_cmplt_epi32(score, best);
    // SampleCanonical<true>: bilinear between the two rows and the two columns around `column`.
    const __m256d at = _mm256_add_pd(_mm256_set1_pd(a.column0), _mm256_mul_pd(s, _mm256_set1_pd(a.column1)));
    const __m128i i0 = _mm_min_epi32(_mm_max_epi32(_mm256_cvttpd_epi32(_mm256_floor_pd(at)), zero_i), last_column);
    const __m128i i1 = _mm_min_epi32(_mm_add_epi32(i0, one_i), last_column);
    const __m256d tp = _mm256_min_pd(_mm256_max_pd(t, zero), one);
    const __m256d tc = _mm256_min_pd(_mm256_max_pd(_mm256_sub_pd(at, _mm256_cvtepi32_pd(i0)), zero), one);
    __m128 f00, f01, f10, f11;
    if (_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(i0, last_column))) == 0) {
      // Columns c0 and c0 + 1 side by side: one 8-byte load per lane and row (cheaper than gathers).
      alignas(16) int32_t at0[4];
      _mm_store_si128(reinterpret_cast<__m128i*>(at0), i0);
      auto pairs = [&](const float* row, __m128* left, __m128* right) {
        const __m128 lanes01 = _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(row + at0[0])),
                                            reinterpret_cast<const __m64*>(row + at0[1]));
        const __m128 lanes23 = _mm_loadh_pi(_mm_loadl_pi(_mm_setzero_ps(), reinterpret_cast<const __m64*>(row + at0[2])),
                                            reinterpret_cast<const __m64*>(row + at0[3]));
        *left = _mm_shuffle_ps(lanes01, lanes23, _MM_SHUFFLE(2, 0, 2, 0));
        *right = _mm_shuffle_ps(lanes01, lanes23, _MM_SHUFFLE(3, 1, 3, 1));
      };
      pairs(a.value0, &f00, &f01);
      pairs(a.value1, &f10, &f11);
    } else {  // a lane on the last column (c1 = c0): no pair to load
      f00 = _mm_i32gather_ps(a.value0, i0, 4), f01 = _mm_i32gather_ps(a.value0, i1, 4);
      f10 = _mm_i32gather_ps(a.value1, i0, 4), f11 = _mm_i32gather_ps(a.value1, i1, 4);
    }
    const __m256d v00 = _mm256_cvtps_pd(f00), v01 = _mm256_cvtps_pd(f01);
    const __m256d v10 = _mm256_cvtps_pd(f10), v11 = _mm256_cvtps_pd(f11);
    const __m256d top = _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(one, tc), v00), _mm256_mul_pd(tc, v01));
    const __m256d bottom = _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(one, tc), v10), _mm256_mul_pd(tc, v11));
    const __m128 v = _mm256_cvtpd_ps(_mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(one, tp), top), _mm256_mul_pd(tp, bottom)));
    const __m128 finite = _mm_cmpneq_ps(_mm_and_ps(v, exponent), exponent);
    const int draw =
        _mm256_movemask_pd(inside) & _mm_movemask_ps(_mm_castsi128_ps(better)) & _mm_movemask_ps(finite) & lanes;
    if (draw == 0) continue;
    alignas(16) float values[4];
    alignas(16) int32_t scores[4];
    _mm_store_ps(values, v);
    _mm_store_si128(reinterpret_cast<__m128i*>(scores), score);
    for (int k = 0; k < 4; ++k)
      if (draw & (1 << k)) value_row[col + k] = values[k], quality_row[col + k] = static_cast<Score>(scores[k]);
  }
  return c1 + 1;
}
#endif

// What a quad's samples may read of the canonical image.
enum QuadUse : uint8_t {
  kNoPixel = 0,     // no usable pixel on either ping: not drawn
  kSomePixels = 1,  // drawn, each sample's neighbours checked
  kAllPixels = 2,   // every pixel a sample in it can reach is usable (the mask is not read)
};

// A swath's quads: the ground positions of its column-block edges, ping by ping and side by side,
// and what each block may read (its QuadUse; kNoPixel blocks are not drawn).
struct SwathQuads {
  std::vector<int> edges;                                    // block edges, bins
  std::vector<std::vector<Eigen::Vector2d>> position[2];     // [side][ping][edge], world north/east
  std::vector<QuadUse> use[2];                               // [side][ping * (edges - 1) + block]
  cv::Rect window;                                           // fine-grid cells the quads may touch
};

// Pings p and p + 1 of bins [b0, b1] on `side`; a sample of the quad may also read the columns
// next to them (the bilinear neighbour of an edge sample, whose block coordinate s may exceed
// [0, 1] by QuadInverse's tolerance).
QuadUse BlockUse(const cv::Mat_<uchar>& mask, const RangeAxis& axis, Side side, int p, int b0, int b1) {
  bool any = false;
  for (int b = b0; b <= b1 && !any; ++b)
    any = mask(p, axis.ColumnOfBin(b, side)) || mask(p + 1, axis.ColumnOfBin(b, side));
  if (!any) return kNoPixel;
  const int c_first = axis.ColumnOfBin(b0, side), c_last = axis.ColumnOfBin(b1, side);
  const int c_lo = std::max(0, std::min(c_first, c_last) - 1), c_hi = std::min(mask.cols - 1, std::max(c_first, c_last) + 1);
  for (int row : {p, p + 1}) {
    const uchar* m = mask[row];
    for (int c = c_lo; c <= c_hi; ++c)
      if (!m[c]) return kSomePixels;
  }
  return kAllPixels;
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

// Canonical columns per quad for `geo`'s seabed model.
int ColumnsPerQuad(const image::SwathGeoreference& geo, const MosaicOptions& o) {
  return std::max(1, geo.model() == image::SeabedModel::kFlat ? o.columns_per_quad : o.bathymetry_columns_per_quad);
}

// The quads' column-block edges, bins: every `step` bins from near range, and the farthest bin.
std::vector<int> QuadEdges(int bins, int step) {
  std::vector<int> edges;
  for (int b = 0; b < bins - 1; b += step) edges.push_back(b);
  edges.push_back(bins - 1);
  return edges;
}

// The quads of a swath and the window of the grid they touch, aligned to `align` cells (so that
// k x k block means of the window fall on the grid's blocks). `canonical` holds the swath's pings
// from `first_ping` on (row 0 = ping first_ping of `geo`: PingRows).
SwathQuads MakeQuads(const image::CanonicalSwath& canonical, const image::SwathGeoreference& geo,
                     const GroundGrid& grid, const MosaicOptions& o, int align, int first_ping = 0) {
  SwathQuads q;
  const RangeAxis& axis = canonical.ground_axis;
  const cv::Mat_<uchar>& mask = o.turns == TurnPings::kInclude ? canonical.mask_with_turns : canonical.mask;
  const int bins = axis.bins_per_side;
  q.edges = QuadEdges(bins, ColumnsPerQuad(geo, o));
  const int pings = std::min(mask.rows, geo.NumPings() - first_ping);
  const int blocks = static_cast<int>(q.edges.size()) - 1;
  // The corners of the drawn quads; their cells (QuadCells of the bounding box, which is the
  // union of the quads' own cell ranges) are the window.
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (Side side : {Side::kPort, Side::kStarboard}) {
    const int si = side == Side::kPort ? 0 : 1;
    std::vector<std::vector<Eigen::Vector2d>>& pos = q.position[si];
    pos.resize(std::max(0, pings));
    for (int p = 0; p < pings; ++p) {
      pos[p].reserve(q.edges.size());
      for (int b : q.edges)
        pos[p].push_back(geo.SampleGround(first_ping + p, side, (b + 0.5) * axis.bin_size_m).point_world_m.head<2>());
    }
    q.use[si].assign(static_cast<size_t>(std::max(0, pings - 1)) * blocks, kNoPixel);
    for (int p = 0; p + 1 < pings; ++p)
      for (int e = 0; e < blocks; ++e) {
        const QuadUse use = BlockUse(mask, axis, side, p, q.edges[e], q.edges[e + 1]);
        q.use[si][static_cast<size_t>(p) * blocks + e] = use;
        if (use == kNoPixel) continue;
        for (const Eigen::Vector2d& v : {pos[p][e], pos[p][e + 1], pos[p + 1][e + 1], pos[p + 1][e]}) {
          lo = lo.cwiseMin(v);
          hi = hi.cwiseMax(v);
        }
      }
  }
  if (lo.x() > hi.x()) return q;  // nothing to draw: an empty window
  int r_lo, r_hi, c_lo, c_hi;
  QuadCells(grid, lo, lo, hi, hi, &r_lo, &r_hi, &c_lo, &c_hi);
  if (r_hi < r_lo || c_hi < c_lo) return q;
  r_lo -= r_lo % align, c_lo -= c_lo % align;
  r_hi = std::min(grid.rows, (r_hi / align + 1) * align), c_hi = std::min(grid.cols, (c_hi / align + 1) * align);
  q.window = cv::Rect(c_lo, r_lo, c_hi - c_lo, r_hi - r_lo);
  return q;
}

// Draws the swath's cells of grid rows [row_begin, row_end) into `value` and `quality`, which
// cover q.window of `grid` (each cell sees the swath's quads in the same order whatever the rows:
// disjoint row ranges may be drawn at the same time, and draw what one call draws).
void RasteriseSwath(const image::CanonicalSwath& canonical, const SwathQuads& q, const GroundGrid& grid,
                    const MosaicOptions& o, int row_begin, int row_end, cv::Mat_<float>& value,
                    cv::Mat_<Score>& quality) {
  const RangeAxis& axis = canonical.ground_axis;
  const cv::Mat_<uchar>& mask = o.turns == TurnPings::kInclude ? canonical.mask_with_turns : canonical.mask;
  const int bins = axis.bins_per_side;
  const double preferred = o.preferred_range_fraction * bins * axis.bin_size_m;
  const int wr = q.window.y, wc = q.window.x;
  const int blocks = static_cast<int>(q.edges.size()) - 1;
#ifdef SSS_MOSAIC_AVX2
  const bool use_avx2 = o.simd && HasAvx2();
#endif
  for (Side side : {Side::kPort, Side::kStarboard}) {
    const std::vector<std::vector<Eigen::Vector2d>>& pos = q.position[side == Side::kPort ? 0 : 1];
    const std::vector<QuadUse>& use = q.use[side == Side::kPort ? 0 : 1];
    for (int p = 0; p + 1 < static_cast<int>(pos.size()); ++p) {
      const std::vector<Eigen::Vector2d>& current = pos[p];
      const std::vector<Eigen::Vector2d>& next = pos[p + 1];
      // The two canonical rows this ping pair samples (the last ping has no next: itself).
      const int p1 = std::min(p + 1, canonical.intensity.rows - 1);
      const CanonicalRows rows{{canonical.intensity[p], canonical.intensity[p1]}, {mask[p], mask[p1]}};
      for (int e = 0; e < blocks; ++e) {
        const int b0 = q.edges[e], b1 = q.edges[e + 1];
        const QuadUse quad_use = use[static_cast<size_t>(p) * blocks + e];
        if (quad_use == kNoPixel) continue;
        const Eigen::Vector2d a = current[e], bq = current[e + 1], c = next[e + 1], d = next[e];
        int row_min, row_max, col_min, col_max;
        QuadCells(grid, a, bq, c, d, &row_min, &row_max, &col_min, &col_max);
        row_min = std::max(row_min, row_begin);
        row_max = std::min(row_max, row_end - 1);
        if (row_min > row_max) continue;
        const QuadInverse inverse(a, bq, c, d, grid.resolution_m);
        if (!inverse.valid()) continue;
        // Along the quad, linear in s: the ground range's distance to the preferred one, in
        // score steps, and the canonical column.
        const double score0 = ((b0 + 0.5) * axis.bin_size_m - preferred) * kPerScoreStep;
        const double score1 = (b1 - b0) * axis.bin_size_m * kPerScoreStep;
        const double column0 = side == Side::kPort ? bins - 1 - b0 : bins + b0;
        const double column1 = side == Side::kPort ? -(b1 - b0) : (b1 - b0);
        // The cells of the quad, one row span at a time; the refinement and the mask test are
        // chosen once per quad (template arguments), not per cell.
        auto draw = [&]<QuadInverse::Refine kRefine, bool kAllUsable>() {
          for (int r = row_min; r <= row_max; ++r) {
            QuadInverse::Row row;
            if (!inverse.RowSpan(grid, r, col_min, col_max, &row)) continue;
            Score* const quality_row = quality[r - wr] - wc;  // indexed by grid column
            float* const value_row = value[r - wr] - wc;
            int col = row.c0;
#ifdef SSS_MOSAIC_AVX2
            if constexpr (kAllUsable && kRefine != QuadInverse::Refine::kNewton) {
              if (use_avx2) {
                const SpanArgs span{row.st0.x(), row.st0.y(), inverse.step().x(), inverse.step().y(),
                                    inverse.twist_in_quad().x(), inverse.twist_in_quad().y(),
                                    kRefine == QuadInverse::Refine::kChord ? inverse.chord_steps() : 0,
                                    score0, score1, column0, column1, rows.value[0], rows.value[1],
                                    canonical.intensity.cols};
                col = DrawSpanAvx2(span, row.c0, row.c1, quality_row, value_row);
              }
            }
#endif
            for (; col <= row.c1; ++col) {
              const Eigen::Vector2d offset(row.offset0.x(), row.offset0.y() + col * grid.resolution_m);
              double s = 0.0, t = 0.0;
              if (!inverse.Invert<kRefine>(offset, row.st0 + col * inverse.step(), &s, &t)) continue;
              const Score score = ScoreOfSteps(std::abs(score0 + s * score1));
              Score& best = quality_row[col];
              if (score >= best) continue;
              const float v = SampleCanonical<kAllUsable>(rows, canonical.intensity.cols, t, column0 + s * column1);
              if (!std::isfinite(v)) continue;
              value_row[col] = v;
              best = score;
            }
          }
        };
        using R = QuadInverse::Refine;
        const bool all = quad_use == kAllPixels;
        switch (inverse.refine()) {
          case R::kNone: all ? draw.template operator()<R::kNone, true>() : draw.template operator()<R::kNone, false>(); break;
          case R::kChord: all ? draw.template operator()<R::kChord, true>() : draw.template operator()<R::kChord, false>(); break;
          case R::kNewton: all ? draw.template operator()<R::kNewton, true>() : draw.template operator()<R::kNewton, false>(); break;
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
  if (columns_per_quad < 1 || bathymetry_columns_per_quad < 1)
    return "columns_per_quad, bathymetry_columns_per_quad: expected integers >= 1";
  if (!(margin_m >= 0.0)) return "margin_m: expected a number >= 0";
  if (!(max_sample_spacing_m > 0.0)) return "max_sample_spacing_m: expected a number > 0";
  if (!(consistency_cell_m > 0.0) || !std::isfinite(consistency_cell_m))
    return "consistency_cell_m: expected a number > 0";
  if (threads < 0) return "threads: expected an integer >= 0";
  if (!(band_memory_mib >= 0.0) || !std::isfinite(band_memory_mib)) return "band_memory_mib: expected a number >= 0";
  return "";
}

std::string ConsistencyOptions::Check() const {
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

// One mosaic while it is built: the grid, its fine (sub-cell) twin and the blend's accumulators.
struct MosaicBuilder {
  Mosaic mosaic;
  GroundGrid fine;
  int k = 1;                   // fine cells per mosaic cell side
  int row0 = 0;                // fine row of the grid where the matrices below (and the coverage) start
  cv::Mat_<float> value;       // fine: best-range sample so far (where rank > 0), or (average) unused
  cv::Mat_<Score> rank;        // fine: kWorst - its range score (higher is better), 0 = no sample
  cv::Mat_<double> sum;        // fine, average blend: sum of the samples
  cv::Mat_<uint16_t> count;    // fine, average blend: number of samples
};

// A swath rasterised for one mosaic: its window of the fine grid.
struct SwathRaster {
  cv::Rect window;  // fine cells
  cv::Mat_<float> value;
  cv::Mat_<Score> quality;
};

// Merges the fine rows [row_begin, row_end) of a swath into its mosaic: the blend, and the
// coverage count when mosaic cells are the fine cells (else `cells`, the swath on mosaic cells,
// counts it). Swaths must come in swath order for each cell (the best-range blend keeps the first
// of equal scores); disjoint row ranges may be merged at the same time.
void MergeSwathRows(const SwathRaster& raster, const cv::Mat_<float>& cells, const MosaicOptions& o, MosaicBuilder& b,
                    int row_begin, int row_end) {
  const cv::Rect& w = raster.window;
  Mosaic& m = b.mosaic;
  const bool count_here = b.k == 1;  // mosaic cells are the fine cells: count coverage in this pass
  for (int y = std::max(row_begin, w.y); y < std::min(row_end, w.y + w.height); ++y) {
    const int r = y - w.y;
    const float* value = raster.value[r];
    const Score* quality = raster.quality[r];
    uchar* coverage = count_here ? m.coverage[y - b.row0] + w.x : nullptr;
    if (o.blend == Blend::kBestRange) {
      Score* best = b.rank[y - b.row0] + w.x;
      float* out = b.value[y - b.row0] + w.x;
      for (int c = 0; c < w.width; ++c) {
        const float v = value[c];
        if (!std::isfinite(v)) continue;
        const Score rank = kWorst - quality[c];
        if (rank > best[c]) best[c] = rank, out[c] = v;
        if (count_here && coverage[c] < 255) ++coverage[c];
      }
    } else {
      double* sum = b.sum[y - b.row0] + w.x;
      uint16_t* count = b.count[y - b.row0] + w.x;
      for (int c = 0; c < w.width; ++c) {
        const float v = value[c];
        if (!std::isfinite(v)) continue;
        sum[c] += v;
        ++count[c];
        if (count_here && coverage[c] < 255) ++coverage[c];
      }
    }
  }
  if (count_here) return;
  // The swath on mosaic cells (its window is aligned to k): mosaic rows of these fine rows.
  const cv::Rect mw(w.x / b.k, w.y / b.k, cells.cols, cells.rows);
  const int coverage_row0 = b.row0 / b.k;
  for (int r = std::max(row_begin / b.k, mw.y); r < std::min(row_end / b.k, mw.y + mw.height); ++r)
    for (int c = 0; c < mw.width; ++c)
      if (std::isfinite(cells(r - mw.y, c)) && m.coverage(r - coverage_row0, mw.x + c) < 255)
        ++m.coverage(r - coverage_row0, mw.x + c);
}

// A swath's consistency layer: the mean log intensity of its mosaic cells (`cells`, the swath on
// mosaic cells) per consistency cell. Touches only the layer: swaths in any order.
void MakeSwathLayer(const SwathRaster& raster, const cv::Mat_<float>& cells, const MosaicBuilder& b, SwathLayer& layer) {
  const cv::Rect& w = raster.window;
  const Mosaic& m = b.mosaic;
  const cv::Rect mw(w.x / b.k, w.y / b.k, cells.cols, cells.rows);
  const int f = m.layer_factor;
  const int r_begin = mw.y / f, r_end = std::min(m.layer_rows, (mw.y + mw.height + f - 1) / f);
  const int c_begin = mw.x / f, c_end = std::min(m.layer_cols, (mw.x + mw.width + f - 1) / f);
  layer.cells = cv::Rect(c_begin, r_begin, std::max(0, c_end - c_begin), std::max(0, r_end - r_begin));
  layer.log_mean = cv::Mat_<float>(layer.cells.height, layer.cells.width, kNaN);
  layer.seen = cv::Mat_<uint16_t>(layer.cells.height, layer.cells.width, uint16_t{0});
  for (int r = r_begin; r < r_end; ++r)
    for (int c = c_begin; c < c_end; ++c) {
      LogMean mean;
      for (int rr = std::max(r * f, mw.y); rr < std::min((r + 1) * f, mw.y + mw.height); ++rr) {
        const float* row = cells[rr - mw.y] - mw.x;
        for (int cc = std::max(c * f, mw.x); cc < std::min((c + 1) * f, mw.x + mw.width); ++cc) mean.Add(row[cc]);
      }
      if (mean.count() > 0) layer.log_mean(r - r_begin, c - c_begin) = static_cast<float>(mean.Mean());
      layer.seen(r - r_begin, c - c_begin) = static_cast<uint16_t>(mean.count());
    }
}

// Mosaic rows merged by one task (a band: 32 m at 0.25 m cells).
constexpr int kMergeBandRows = 128;

// Sub-cells per mosaic cell side: the rasterised cells are at most max_sample_spacing_m.
int SubCells(const MosaicOptions& o) {
  return std::max(1, static_cast<int>(std::ceil(o.resolution_m / o.max_sample_spacing_m - 1e-9)));
}

// A mosaic's builder: its grid, consistency grid and layers, without accumulators (Allocate).
MosaicBuilder StartMosaic(const SwathSource& swaths, const std::vector<image::SwathGeoreference>& geos,
                          const MosaicOptions& o) {
  MosaicBuilder b;
  Mosaic& m = b.mosaic;
  m.grid = GridAround(swaths, geos, o);
  // Rasterise on sub-cells of at most max_sample_spacing_m, then average them into the cells.
  b.k = SubCells(o);
  b.fine = m.grid;
  b.fine.resolution_m = m.grid.resolution_m / b.k;
  b.fine.rows *= b.k;
  b.fine.cols *= b.k;
  m.layer_factor = std::max(1, static_cast<int>(std::lround(o.consistency_cell_m / m.grid.resolution_m)));
  m.layer_rows = m.grid.rows / m.layer_factor;
  m.layer_cols = m.grid.cols / m.layer_factor;
  m.layers.resize(swaths.swaths);
  return b;
}

// The accumulators and the coverage of mosaic rows [row0, row0 + rows) (whole grid: 0, grid.rows).
void Allocate(MosaicBuilder& b, const MosaicOptions& o, int row0, int rows) {
  b.row0 = row0 * b.k;
  const int fine_rows = rows * b.k;
  // The grids take memory only where swaths are drawn (a bounding box of two blocks is half empty).
  if (o.blend == Blend::kBestRange) {
    b.value = LazyZeroMat<float>(fine_rows, b.fine.cols);
    b.rank = LazyZeroMat<Score>(fine_rows, b.fine.cols);
  } else {
    b.sum = LazyZeroMat<double>(fine_rows, b.fine.cols);
    b.count = LazyZeroMat<uint16_t>(fine_rows, b.fine.cols);
  }
  b.mosaic.coverage = LazyZeroMat<uchar>(rows, b.mosaic.grid.cols);
}

Mosaic FinishMosaic(MosaicBuilder& b, const MosaicOptions& o) {
  if (o.blend == Blend::kBestRange) {
    ParallelFor(0, b.value.rows, [&](int r) {  // no sample: NaN (bands of rows: `campaign`'s grid is 1.1 GB)
      float* value = b.value[r];
      const Score* rank = b.rank[r];
      for (int c = 0; c < b.value.cols; ++c)
        if (rank[c] == 0) value[c] = kNaN;
    }, o.threads, 64);
    b.rank.release();
    b.mosaic.intensity = BlockMean(b.value, b.k);
  } else {
    cv::Mat_<float> blended(b.sum.rows, b.sum.cols, kNaN);
    for (int r = 0; r < blended.rows; ++r)
      for (int c = 0; c < blended.cols; ++c)
        if (b.count(r, c) > 0) blended(r, c) = static_cast<float>(b.sum(r, c) / b.count(r, c));
    b.sum.release();
    b.count.release();
    b.mosaic.intensity = BlockMean(blended, b.k);
  }
  b.value.release();
  return std::move(b.mosaic);
}

}  // namespace

GroundGrid MosaicGrid(const SwathSource& swaths, const std::vector<image::SwathGeoreference>& geos,
                      const MosaicOptions& o) {
  return GridAround(swaths, geos, o);
}

UsableBins UsableBinsOf(const image::CanonicalSwath& canonical, TurnPings turns) {
  const RangeAxis& axis = canonical.ground_axis;
  const cv::Mat_<uchar>& mask = turns == TurnPings::kInclude ? canonical.mask_with_turns : canonical.mask;
  UsableBins out;
  out.per_ping.assign(mask.rows, {-1, -1, -1, -1});
  for (int p = 0; p < mask.rows; ++p)
    for (Side side : {Side::kPort, Side::kStarboard}) {
      int* const bins = &out.per_ping[p][side == Side::kPort ? 0 : 2];
      // The first usable bin from near range out, the last from far range in (the bins between
      // need not be read: most of a swath's mask is usable).
      auto usable = [&](int b) { return mask(p, axis.ColumnOfBin(b, side)) != 0; };
      int first = 0;
      while (first < axis.bins_per_side && !usable(first)) ++first;
      if (first == axis.bins_per_side) continue;
      int last = axis.bins_per_side - 1;
      while (!usable(last)) --last;
      bins[0] = first;
      bins[1] = last;
    }
  return out;
}

std::vector<Mosaic> BuildMosaics(const std::vector<image::CanonicalSwath>& canonical,
                                 const std::vector<std::vector<image::SwathGeoreference>>& geos,
                                 const MosaicOptions& o, const std::function<void(int swath)>& swath_drawn) {
  return BuildMosaics(InMemory(canonical, o.turns), geos, o, swath_drawn);
}

SwathSource InMemory(const std::vector<image::CanonicalSwath>& canonical, TurnPings turns) {
  SwathSource source;
  source.swaths = static_cast<int>(canonical.size());
  // Each swath's usable bins found once (every mosaic's grid asks for them).
  auto usable = std::make_shared<std::vector<UsableBins>>();
  for (const image::CanonicalSwath& c : canonical) usable->push_back(UsableBinsOf(c, turns));
  source.usable = [usable](int s) { return (*usable)[s]; };
  // Not owned: the caller's images.
  source.load = [&canonical](int s) {
    return std::shared_ptr<const image::CanonicalSwath>(std::shared_ptr<void>(), &canonical[s]);
  };
  source.load_pings = [&canonical](int s, int ping_begin, int ping_end) {
    return std::make_shared<const image::CanonicalSwath>(PingRows(canonical[s], ping_begin, ping_end));
  };
  return source;
}

namespace {

// One swath's pings drawn into one mosaic.
struct DrawJob {
  int swath = 0, mosaic = 0;
  int ping_begin = 0, ping_end = 0;  // the pings drawn, [begin, end)
};

// Draws `jobs` into their builders' fine rows [row_begin, row_end) (the rows the builders hold),
// `batch` at a time, each batch merged in job order: the jobs must be in swath order within each
// mosaic (the jobs of a swath next to each other, so that its pings are loaded once for all of
// them). Each job's consistency layer goes to its builder's layers[swath]. `load` gives a job's
// pings (row 0 = ping_begin); `batch_done(j)` is called once jobs [0, j) are merged.
void DrawJobs(const std::vector<DrawJob>& jobs,
              const std::function<std::shared_ptr<const image::CanonicalSwath>(const DrawJob&)>& load,
              const std::vector<const std::vector<image::SwathGeoreference>*>& geos, const MosaicOptions& o,
              const std::vector<MosaicBuilder*>& builders, int row_begin, int row_end,
              const std::function<void(int jobs_done)>& batch_done) {
  const int batch = std::max(1, o.threads > 0 ? o.threads : HardwareThreads());
  std::vector<SwathRaster> rasters(batch);
  std::vector<SwathQuads> quads(batch);
  // Each batch slot's window buffers are kept from batch to batch (fresh ones cost a page fault
  // per 4 KiB, measured: a tenth of the mosaics' time), grown without copying, on huge pages
  // (`paper`: 50 000 of the run's 125 000 page faults were these buffers' on 4 KiB pages).
  std::vector<cv::Mat> slot_value(batch), slot_quality(batch);  // 1 x capacity
  auto reserve = [](cv::Mat& buffer, size_t cells, int type) {
    if (buffer.total() >= cells) return;
    buffer.release();
    buffer.allocator = HugePageAllocator();
    buffer.create(1, static_cast<int>(cells), type);
  };
  const int jobs_count = static_cast<int>(jobs.size());
  // The pings of this batch's jobs (and of the next batch's, when a swath's jobs span both).
  std::map<int, std::shared_ptr<const image::CanonicalSwath>> loaded;
  for (int first = 0; first < jobs_count; first += batch) {
    const int last = std::min(jobs_count, first + batch);
    for (int j = first; j < last; ++j)
      if (!loaded.count(jobs[j].swath)) {
        loaded[jobs[j].swath] = load(jobs[j]);
        if (loaded[jobs[j].swath] == nullptr)
          throw std::invalid_argument("BuildMosaics: the source has no swath " + std::to_string(jobs[j].swath));
      }
    ParallelFor(first, last, [&](int j) {
      const DrawJob& job = jobs[j];
      const MosaicBuilder& b = *builders[job.mosaic];
      const int slot = j - first;
      quads[slot] = MakeQuads(*loaded.at(job.swath), (*geos[job.mosaic])[job.swath], b.fine, o, b.k, job.ping_begin);
      SwathRaster& raster = rasters[slot];
      // (RasteriseSwath draws into the window's rows only: the band's.)
      quads[slot].window &= cv::Rect(0, row_begin, b.fine.cols, row_end - row_begin);
      raster.window = quads[slot].window;
      const size_t cells = static_cast<size_t>(raster.window.area());
      reserve(slot_value[slot], cells, cv::DataType<float>::type);
      reserve(slot_quality[slot], cells, cv::DataType<Score>::type);
      std::fill_n(slot_value[slot].ptr<float>(), cells, kNaN);
      std::fill_n(slot_quality[slot].ptr<Score>(), cells, kWorst);
      raster.value = cv::Mat_<float>(raster.window.height, raster.window.width, slot_value[slot].ptr<float>());
      raster.quality = cv::Mat_<Score>(raster.window.height, raster.window.width, slot_quality[slot].ptr<Score>());
    }, o.threads);
    // Each swath drawn in bands of its rows, enough of them for every thread even when the batch
    // has fewer swaths than threads (the last one of an odd count, one mosaic).
    const int parts = 2 * ((batch + (last - first) - 1) / (last - first));
    ParallelFor(0, (last - first) * parts, [&](int task) {
      const int slot = task / parts, part = task % parts;
      const DrawJob& job = jobs[first + slot];
      const cv::Rect& w = rasters[slot].window;
      RasteriseSwath(*loaded.at(job.swath), quads[slot], builders[job.mosaic]->fine, o, w.y + w.height * part / parts,
                     w.y + w.height * (part + 1) / parts, rasters[slot].value, rasters[slot].quality);
    }, o.threads);
    // Each swath on mosaic cells and its consistency layer: one job each.
    std::vector<cv::Mat_<float>> cells(last - first);
    ParallelFor(first, last, [&](int j) {
      MosaicBuilder& b = *builders[jobs[j].mosaic];
      cells[j - first] = BlockMean(rasters[j - first].value, b.k);
      MakeSwathLayer(rasters[j - first], cells[j - first], b, b.mosaic.layers[jobs[j].swath]);
    }, o.threads);
    // The merges, band by band of mosaic rows: different mosaics and different bands touch
    // different memory; within a band, each mosaic's swaths go in swath order.
    const int mosaics = static_cast<int>(builders.size());
    int bands = 0;
    for (const MosaicBuilder* b : builders)
      bands = std::max(bands, ((row_end - row_begin) / b->k + kMergeBandRows - 1) / kMergeBandRows);
    ParallelFor(0, mosaics * bands, [&](int task) {
      const int m = task % mosaics, band = task / mosaics;
      MosaicBuilder& b = *builders[m];
      const int band_begin = row_begin + band * kMergeBandRows * b.k;
      const int band_end = std::min(row_end, band_begin + kMergeBandRows * b.k);
      for (int j = first; j < last; ++j) {
        if (jobs[j].mosaic != m) continue;
        const SwathRaster& raster = rasters[j - first];
        if (raster.window.y >= band_end || raster.window.y + raster.window.height <= band_begin) continue;
        MergeSwathRows(raster, cells[j - first], o, b, band_begin, band_end);
      }
    }, o.threads);
    // The pings no later job needs.
    for (auto it = loaded.begin(); it != loaded.end();)
      it = last < jobs_count && it->first == jobs[last].swath ? std::next(it) : loaded.erase(it);
    if (batch_done) batch_done(last);
  }
}

}  // namespace

std::vector<Mosaic> BuildMosaics(const SwathSource& swaths, const std::vector<std::vector<image::SwathGeoreference>>& geos,
                                 const MosaicOptions& o, const std::function<void(int swath)>& swath_drawn) {
  for (const std::vector<image::SwathGeoreference>& g : geos)
    if (static_cast<int>(g.size()) != swaths.swaths) throw std::invalid_argument("BuildMosaics: one georeference per swath");
  std::vector<Mosaic> out(geos.size());
  if (swaths.swaths == 0) return out;
  std::vector<MosaicBuilder> builders;
  for (const std::vector<image::SwathGeoreference>& g : geos) {
    builders.push_back(StartMosaic(swaths, g, o));
    Allocate(builders.back(), o, 0, builders.back().mosaic.grid.rows);
  }
  // Jobs swath-major (every mosaic of swath 0, then of swath 1, ...), every ping of each.
  const int mosaics = static_cast<int>(geos.size());
  std::vector<DrawJob> jobs;
  for (int s = 0; s < swaths.swaths; ++s)
    for (int m = 0; m < mosaics; ++m) jobs.push_back({s, m, 0, geos[m][s].NumPings()});
  std::vector<MosaicBuilder*> pointers;
  std::vector<const std::vector<image::SwathGeoreference>*> geo_pointers;
  for (int m = 0; m < mosaics; ++m) pointers.push_back(&builders[m]), geo_pointers.push_back(&geos[m]);
  int drawn = 0;  // swaths merged into every mosaic so far
  int rows = 0;
  for (const MosaicBuilder& b : builders) rows = std::max(rows, b.fine.rows);
  DrawJobs(jobs, [&](const DrawJob& job) { return swaths.load(job.swath); }, geo_pointers, o, pointers, 0, rows,
           [&](int jobs_done) {
             for (; drawn < jobs_done / mosaics; ++drawn)
               if (swath_drawn) swath_drawn(drawn);
           });
  for (int m = 0; m < mosaics; ++m) out[m] = FinishMosaic(builders[m], o);
  return out;
}

namespace {

// Per ping pair p of a swath (pings p and p + 1), the fine rows [first, last] its drawn quads may
// reach (a few more: the set of pings a band needs may be larger, never smaller); first > last
// when it has no usable pixel. From the UsableBins: a drawn quad's block holds a usable bin of
// one of its two pings.
std::vector<std::array<int, 2>> PingPairRows(const UsableBins& usable, const image::SwathGeoreference& geo,
                                             const GroundGrid& fine, const MosaicOptions& o) {
  const RangeAxis& axis = geo.ground_axis();
  const int step = ColumnsPerQuad(geo, o);
  const std::vector<int> edges = QuadEdges(axis.bins_per_side, step);
  const int blocks = static_cast<int>(edges.size()) - 1;
  // Flat seabed: a ping's ground positions are linear in range, so the extreme edges bound the
  // others; over bathymetry every edge is taken.
  const bool linear = geo.model() == image::SeabedModel::kFlat;
  const int pings = std::min(geo.NumPings(), static_cast<int>(usable.per_ping.size()));
  std::vector<std::array<int, 2>> rows(std::max(0, pings - 1), std::array<int, 2>{1, 0});
  for (int p = 0; p + 1 < pings; ++p) {
    Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
    for (Side side : {Side::kPort, Side::kStarboard}) {
      const int k = side == Side::kPort ? 0 : 2;
      int nearest = std::numeric_limits<int>::max(), farthest = -1;
      for (int q : {p, p + 1})
        if (usable.per_ping[q][k] >= 0) {
          nearest = std::min(nearest, usable.per_ping[q][k]);
          farthest = std::max(farthest, usable.per_ping[q][k + 1]);
        }
      if (farthest < 0) continue;
      // Blocks [e_lo, e_hi] hold the usable bins (a bin on an edge is in the blocks either side).
      const int e_lo = std::max(0, std::min(nearest / step, blocks - 1) - 1);
      const int e_hi = std::min(farthest / step, blocks - 1);
      for (int q : {p, p + 1})
        for (int e = e_lo; e <= e_hi + 1; e += linear ? std::max(1, e_hi + 1 - e_lo) : 1) {
          const Eigen::Vector2d v = geo.SampleGround(q, side, (edges[e] + 0.5) * axis.bin_size_m).point_world_m.head<2>();
          lo = lo.cwiseMin(v);
          hi = hi.cwiseMax(v);
        }
    }
    if (lo.x() > hi.x()) continue;
    // QuadCells' rows, one more either side.
    rows[p] = {static_cast<int>(std::floor((fine.north_max_m - hi.x()) / fine.resolution_m - 0.5)) - 1,
               static_cast<int>(std::ceil((fine.north_max_m - lo.x()) / fine.resolution_m - 0.5)) + 1};
  }
  return rows;
}

// A swath's layer from its layers of several bands (disjoint rows of consistency cells).
SwathLayer JoinLayers(const std::vector<SwathLayer>& parts) {
  SwathLayer layer;
  for (const SwathLayer& part : parts) layer.cells = layer.cells.area() == 0 ? part.cells : layer.cells | part.cells;
  layer.log_mean = cv::Mat_<float>(layer.cells.height, layer.cells.width, kNaN);
  layer.seen = cv::Mat_<uint16_t>(layer.cells.height, layer.cells.width, uint16_t{0});
  for (const SwathLayer& part : parts) {
    const cv::Rect at(part.cells.tl() - layer.cells.tl(), part.cells.size());
    part.log_mean.copyTo(layer.log_mean(at));
    part.seen.copyTo(layer.seen(at));
  }
  return layer;
}

}  // namespace

Mosaic DrawMosaicInBands(const SwathSource& swaths, const std::vector<image::SwathGeoreference>& geos,
                         const MosaicOptions& o, const std::function<void(const MosaicBand&)>& band_done) {
  if (static_cast<int>(geos.size()) != swaths.swaths)
    throw std::invalid_argument("DrawMosaicInBands: one georeference per swath");
  if (const std::string e = o.Check(); !e.empty()) throw std::invalid_argument("DrawMosaicInBands: " + e);
  MosaicBuilder b = StartMosaic(swaths, geos, o);
  const GroundGrid& grid = b.mosaic.grid;
  if (swaths.swaths == 0 || grid.rows <= 0 || grid.cols <= 0) return std::move(b.mosaic);
  // Bands of whole consistency cells, so that each cell's layer is made in one band.
  const int f = b.mosaic.layer_factor;
  const double per_fine_cell = o.blend == Blend::kBestRange ? sizeof(float) + sizeof(Score) : sizeof(double) + sizeof(uint16_t);
  const double row_bytes = static_cast<double>(grid.cols) * (b.k * b.k * per_fine_cell + 1.0);
  const double fitting = std::floor(o.band_memory_mib * 1024.0 * 1024.0 / row_bytes);
  const int band_rows = std::max(1, static_cast<int>(std::ceil(std::min(fitting, 1.0 * grid.rows) / f))) * f;
  std::vector<std::vector<std::array<int, 2>>> pair_rows(swaths.swaths);
  ParallelFor(0, swaths.swaths, [&](int s) { pair_rows[s] = PingPairRows(swaths.usable(s), geos[s], b.fine, o); },
              o.threads);
  std::vector<std::vector<SwathLayer>> layer_parts(swaths.swaths);
  const std::vector<const std::vector<image::SwathGeoreference>*> geo_pointers = {&geos};
  auto load = [&](const DrawJob& job) -> std::shared_ptr<const image::CanonicalSwath> {
    if (swaths.load_pings) return swaths.load_pings(job.swath, job.ping_begin, job.ping_end);
    std::shared_ptr<const image::CanonicalSwath> whole = swaths.load(job.swath);
    if (whole == nullptr) return nullptr;
    // (The rows share `whole`'s pixels, which stay while they are drawn.)
    return std::make_shared<const image::CanonicalSwath>(PingRows(*whole, job.ping_begin, job.ping_end));
  };
  for (int row0 = 0; row0 < grid.rows; row0 += band_rows) {
    const int rows = std::min(band_rows, grid.rows - row0);
    const int fine_begin = row0 * b.k, fine_end = (row0 + rows) * b.k;
    // Each swath's pings whose quads may reach the band (from the first such pair to the last).
    std::vector<DrawJob> jobs;
    for (int s = 0; s < swaths.swaths; ++s) {
      int first = -1, last = -1;
      for (int p = 0; p < static_cast<int>(pair_rows[s].size()); ++p)
        if (pair_rows[s][p][0] <= pair_rows[s][p][1] && pair_rows[s][p][0] < fine_end && pair_rows[s][p][1] >= fine_begin) {
          if (first < 0) first = p;
          last = p;
        }
      if (first >= 0) jobs.push_back({s, 0, first, last + 2});
    }
    Allocate(b, o, row0, rows);
    DrawJobs(jobs, load, geo_pointers, o, {&b}, fine_begin, fine_end, {});
    for (const DrawJob& job : jobs) {
      SwathLayer& part = b.mosaic.layers[job.swath];
      if (part.cells.area() > 0) layer_parts[job.swath].push_back(std::move(part));
      part = {};
    }
    Mosaic band = FinishMosaic(b, o);
    if (band_done) band_done(MosaicBand{row0, std::move(band.intensity), std::move(band.coverage)});
    b.mosaic = std::move(band);
    b.mosaic.intensity.release();
    b.mosaic.coverage.release();
  }
  for (int s = 0; s < swaths.swaths; ++s) b.mosaic.layers[s] = JoinLayers(layer_parts[s]);
  return std::move(b.mosaic);
}

image::CanonicalSwath PingRows(const image::CanonicalSwath& canonical, int ping_begin, int ping_end) {
  image::CanonicalSwath out;
  out.ground_axis = canonical.ground_axis;
  out.intensity = canonical.intensity.rowRange(ping_begin, ping_end);
  if (!canonical.mask.empty()) out.mask = canonical.mask.rowRange(ping_begin, ping_end);
  if (!canonical.mask_with_turns.empty()) out.mask_with_turns = canonical.mask_with_turns.rowRange(ping_begin, ping_end);
  return out;
}

Mosaic BuildMosaic(const std::vector<image::CanonicalSwath>& canonical,
                   const std::vector<image::SwathGeoreference>& geos, const MosaicOptions& o) {
  if (canonical.size() != geos.size()) throw std::invalid_argument("BuildMosaic: one georeference per swath");
  return std::move(BuildMosaics(canonical, {geos}, o)[0]);
}

ConsistencyReport MeasureConsistency(const Mosaic& mosaic, const ConsistencyOptions& o) {
  ConsistencyReport report;
  const GroundGrid& g = mosaic.grid;
  const int f = mosaic.layer_factor;
  const double min_seen = o.min_cell_fill * f * f;
  double weighted = 0.0;
  int weight = 0;
  for (size_t a = 0; a < mosaic.layers.size(); ++a)
    for (size_t b = a + 1; b < mosaic.layers.size(); ++b) {
      const SwathLayer& la = mosaic.layers[a];
      const SwathLayer& lb = mosaic.layers[b];
      const cv::Rect both = la.cells & lb.cells;  // outside its cells a swath sees nothing
      double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
      int n = 0;
      for (int r = both.y; r < both.y + both.height; ++r)
        for (int c = both.x; c < both.x + both.width; ++c) {
          const int ra = r - la.cells.y, ca = c - la.cells.x, rb = r - lb.cells.y, cb = c - lb.cells.x;
          if (la.seen(ra, ca) < min_seen || lb.seen(rb, cb) < min_seen) continue;
          const double x = la.log_mean(ra, ca), y = lb.log_mean(rb, cb);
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
