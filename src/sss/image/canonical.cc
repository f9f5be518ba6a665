#include "sss/image/canonical.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Dense>

#include "sss/core/cpu.h"
#include "sss/core/parallel.h"
#include "sss/core/statistics.h"

#ifdef SSS_HAVE_AVX2_KERNELS
#include <immintrin.h>
#endif

namespace sss::image {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Linear interpolation of one raw ping at a fractional column; NaN outside the row.
float SampleRow(const float* row, int columns, double column) {
  if (!(column >= 0.0) || column > columns - 1) return kNaN;
  const int c0 = std::min(static_cast<int>(column), columns - 2);
  const double t = column - c0;
  return static_cast<float>((1.0 - t) * row[c0] + t * row[c0 + 1]);
}

// One side of one ping on the flat seabed, for ResampleFlatSideAvx2: the scalar loop's inputs.
struct FlatSideArgs {
  const float* raw;       // the raw ping
  int raw_cols;
  double bin_size_m;      // ground bin
  double along2;          // the flat seabed's along-down distance, squared, m^2
  double per_height2;     // 1 / height^2, 1/m^2
  bool has_height;        // height > 0
  double max_lambert;     // 1 / min cos^2(incidence)
  double slant_centre, per_slant_bin;
  bool port;              // columns (and raw samples) run towards lower indices
  bool lambertian;
  double first_usable_range_m;
  int usable_bin_begin, usable_bin_end;  // outside: masked (nadir, outer)
  bool glitch, turn;
};

#ifdef SSS_HAVE_AVX2_KERNELS
// Bins [0, bins - bins % 4) of one side, four at a time: the scalar loop's arithmetic operation by
// operation (no FMA, the same roundings), so both give the same bits. Returns the bins done.
[[gnu::target("avx2")]] int ResampleFlatSideAvx2(const FlatSideArgs& a, int bins, int first_col, float* intensity,
                                                 uchar* with_turns, uchar* mask) {
  const __m256d half = _mm256_set1_pd(0.5), one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
  const __m256d bin_size = _mm256_set1_pd(a.bin_size_m), along2 = _mm256_set1_pd(a.along2);
  const __m256d per_height2 = _mm256_set1_pd(a.per_height2), max_lambert = _mm256_set1_pd(a.max_lambert);
  const __m256d centre = _mm256_set1_pd(a.slant_centre), per_bin = _mm256_set1_pd(a.per_slant_bin);
  const __m256d last_column = _mm256_set1_pd(a.raw_cols - 1);
  const __m256d first_usable = _mm256_set1_pd(a.first_usable_range_m);
  const __m128i max_c0 = _mm_set1_epi32(a.raw_cols - 2), zero_i = _mm_setzero_si128();
  const __m128 abs_mask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff)), infinity = _mm_set1_ps(INFINITY);
  const __m128 nan = _mm_set1_ps(NAN);
  int bin = 0;
  for (; bin + 4 <= bins; bin += 4) {
    const __m256d b = _mm256_add_pd(_mm256_set_pd(bin + 3, bin + 2, bin + 1, bin), half);
    const __m256d ground = _mm256_mul_pd(b, bin_size);
    const __m256d slant2 = _mm256_add_pd(_mm256_mul_pd(ground, ground), along2);
    const __m256d slant = _mm256_sqrt_pd(slant2);
    // lambert = height > 0 && slant2 > 0 ? min(slant2 / height^2, max) : max
    __m256d lambert = max_lambert;
    if (a.has_height) {
      const __m256d scaled = _mm256_mul_pd(slant2, per_height2);
      const __m256d smaller = _mm256_blendv_pd(scaled, max_lambert, _mm256_cmp_pd(max_lambert, scaled, _CMP_LT_OQ));
      lambert = _mm256_blendv_pd(max_lambert, smaller, _mm256_cmp_pd(slant2, zero, _CMP_GT_OQ));
    }
    const __m256d offset = _mm256_mul_pd(slant, per_bin);
    const __m256d column = a.port ? _mm256_sub_pd(centre, offset) : _mm256_add_pd(centre, offset);
    // SampleRow: NaN outside [0, raw_cols - 1]; else linear between c0 and c0 + 1.
    const __m256d inside = _mm256_and_pd(_mm256_cmp_pd(column, zero, _CMP_GE_OQ),
                                         _mm256_cmp_pd(column, last_column, _CMP_LE_OQ));
    __m128i c0 = _mm_min_epi32(_mm256_cvttpd_epi32(_mm256_and_pd(column, inside)), max_c0);
    c0 = _mm_max_epi32(c0, zero_i);  // (outside lanes read column 0, then become NaN)
    const __m256d t = _mm256_sub_pd(column, _mm256_cvtepi32_pd(c0));
    const __m256d r0 = _mm256_cvtps_pd(_mm_i32gather_ps(a.raw, c0, 4));
    const __m256d r1 = _mm256_cvtps_pd(_mm_i32gather_ps(a.raw + 1, c0, 4));
    __m128 value = _mm256_cvtpd_ps(_mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(one, t), r0), _mm256_mul_pd(t, r1)));
    const __m128i inside_lanes = _mm_and_si128(_mm_set1_epi32(_mm256_movemask_pd(inside)), _mm_set_epi32(8, 4, 2, 1));
    value = _mm_blendv_ps(nan, value, _mm_castsi128_ps(_mm_cmpgt_epi32(inside_lanes, zero_i)));
    if (a.lambertian) {
      const __m128 finite = _mm_cmplt_ps(_mm_and_ps(value, abs_mask), infinity);
      const __m128 corrected = _mm256_cvtpd_ps(_mm256_mul_pd(_mm256_cvtps_pd(value), lambert));
      value = _mm_blendv_ps(value, corrected, finite);
    }
    const int finite_bits = _mm_movemask_ps(_mm_cmplt_ps(_mm_and_ps(value, abs_mask), infinity));
    const int reach_bits = _mm256_movemask_pd(_mm256_cmp_pd(slant, first_usable, _CMP_GE_OQ));
    if (a.port) {
      _mm_storeu_ps(intensity + first_col - bin - 3, _mm_shuffle_ps(value, value, _MM_SHUFFLE(0, 1, 2, 3)));
    } else {
      _mm_storeu_ps(intensity + first_col + bin, value);
    }
    for (int k = 0; k < 4; ++k) {
      const int col = a.port ? first_col - bin - k : first_col + bin + k;
      const bool usable = (finite_bits >> k & 1) && !a.glitch && bin + k >= a.usable_bin_begin &&
                          bin + k < a.usable_bin_end && (reach_bits >> k & 1);
      with_turns[col] = usable ? 255 : 0;
      mask[col] = usable && !a.turn ? 255 : 0;
    }
  }
  return bin;
}
#endif

// Median of each column over usable rows, smoothed by a moving average, normalised to median 1.
std::vector<double> GainCurve(const cv::Mat_<float>& corrected, const cv::Mat_<uchar>& mask,
                              int smoothing_bins, int threads) {
  const int cols = corrected.cols;
  std::vector<double> raw(cols, std::numeric_limits<double>::quiet_NaN());
  // Columns are independent; each task gathers a block of them row by row (walking one column
  // down the image would touch a cache line per value).
  constexpr int kBlock = 32;
  ParallelFor(0, (cols + kBlock - 1) / kBlock, [&](int block) {
    const int c0 = block * kBlock, c1 = std::min(cols, c0 + kBlock);
    std::vector<std::vector<float>> column_values(c1 - c0);
    for (std::vector<float>& v : column_values) v.reserve(corrected.rows);
    for (int r = 0; r < corrected.rows; ++r) {
      const float* value = corrected[r];
      const uchar* usable = mask[r];
      for (int c = c0; c < c1; ++c)
        if (usable[c] && std::isfinite(value[c])) column_values[c - c0].push_back(value[c]);
    }
    for (int c = c0; c < c1; ++c)
      if (column_values[c - c0].size() >= 8)  // the median, as Median's rank (exactly its value)
        raw[c] = OrderStatistics(column_values[c - c0], {QuartileRanks(column_values[c - c0].size())[1]})[0];
  }, threads);
  // Smooth log(gain) with a local quadratic least-squares fit over +-smoothing_bins columns on
  // the same side: unlike a moving average it does not flatten the steep, curved gain near nadir.
  std::vector<double> smooth(cols, std::numeric_limits<double>::quiet_NaN());
  const int half = cols / 2;
  for (int c = 0; c < cols; ++c) {
    if (!std::isfinite(raw[c]) || raw[c] <= 0.0) continue;
    const int lo = c < half ? 0 : half, hi = c < half ? half - 1 : cols - 1;
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
    int count = 0;
    for (int k = std::max(lo, c - smoothing_bins); k <= std::min(hi, c + smoothing_bins); ++k) {
      if (!std::isfinite(raw[k]) || raw[k] <= 0.0) continue;
      const double x = k - c;
      const Eigen::Vector3d basis(1.0, x, x * x);
      normal += basis * basis.transpose();
      rhs += basis * std::log(raw[k]);
      ++count;
    }
    smooth[c] = count >= 5 ? std::exp(normal.ldlt().solve(rhs)(0)) : raw[c];
  }
  std::vector<float> finite;
  for (double g : smooth)
    if (std::isfinite(g) && g > 0.0) finite.push_back(static_cast<float>(g));
  const double median = finite.empty() ? 1.0 : Median(finite);
  // Columns without enough usable data keep the nearest valid gain on their side.
  for (int side = 0; side < 2; ++side) {
    const int lo = side == 0 ? 0 : half, hi = side == 0 ? half : cols;
    double last = median;
    for (int c = (side == 0 ? hi - 1 : lo); side == 0 ? c >= lo : c < hi; c += (side == 0 ? -1 : 1)) {
      if (std::isfinite(smooth[c]) && smooth[c] > 0.0) last = smooth[c];
      else smooth[c] = last;
    }
  }
  for (double& g : smooth) g /= median;
  return smooth;
}

}  // namespace

std::string CanonicalOptions::Check() const {
  if (!(ground_bin_m >= 0.0) || !std::isfinite(ground_bin_m)) return "ground_bin_m: expected a number >= 0";
  if (ground_bins_per_side < 0) return "ground_bins_per_side: expected an integer >= 0";
  if (!(min_cos_incidence > 0.0 && min_cos_incidence <= 1.0)) return "min_cos_incidence: expected a number in (0, 1]";
  if (gain_smoothing_bins < 0) return "gain_smoothing_bins: expected an integer >= 0";
  if (!(black_spreads > 0.0) || !(white_spreads > 0.0)) return "black_spreads/white_spreads: expected numbers > 0";
  if (threads < 0) return "threads: expected an integer >= 0";
  if (const std::string m = masks.Check(); !m.empty()) return "masks." + m;
  return "";
}

RangeAxis CanonicalGroundAxis(const SonarDescription& sonar, const CanonicalOptions& o) {
  const double bin = o.ground_bin_m > 0.0 ? o.ground_bin_m : sonar.BinSizeM();
  const int bins = o.ground_bins_per_side > 0 ? o.ground_bins_per_side
                                              : static_cast<int>(std::ceil(sonar.max_range_m / bin));
  return {bins, bin};
}

SwathGeoreference MakeCanonicalGeoreference(const Trajectory& trajectory, const SonarDescription& sonar,
                                            const CanonicalOptions& options,
                                            const BathymetryGrid* bathymetry) {
  return SwathGeoreference(trajectory, sonar, CanonicalGroundAxis(sonar, options), options.seabed,
                           bathymetry);
}

CanonicalSwath MakeCanonical(const Swath& swath, const SonarDescription& sonar,
                             const SwathGeoreference& geo, const CanonicalOptions& o) {
  if (geo.NumPings() != swath.waterfall.rows)
    throw std::invalid_argument("MakeCanonical: trajectory and waterfall have different ping counts");
  CanonicalSwath out;
  out.ground_axis = geo.ground_axis();
  const RangeAxis& axis = out.ground_axis;
  const int rows = swath.waterfall.rows, cols = axis.NumColumns();
  const int raw_cols = swath.waterfall.cols;
  out.intensity.create(rows, cols);
  out.mask.create(rows, cols);
  out.mask_with_turns.create(rows, cols);
  out.turn_pings = TurnPings(geo.trajectory(), o.masks);
  out.glitch_pings = GlitchPings(swath.waterfall, o.masks);
  const double min_cos2 = o.min_cos_incidence * o.min_cos_incidence;
  const bool lambertian = o.correction != IntensityCorrection::kNone;

  // Resample slant -> ground and divide out cos^2(incidence).
  const int nadir_bins = o.masks.nadir_mask_bins;
  const int outer_start = axis.bins_per_side - o.masks.outer_mask_bins;
  const RangeAxis slant_axis = sonar.SlantAxis();
  const bool flat = geo.model() == SeabedModel::kFlat;
  [[maybe_unused]] const bool use_avx2 = o.simd && HasAvx2();  // (no AVX2 kernel off x86-64)
  ParallelFor(0, rows, [&](int p) {
    const float* raw = swath.waterfall[p];
    const bool turn = out.turn_pings[p], glitch = out.glitch_pings[p];
    for (Side side : {Side::kPort, Side::kStarboard}) {
      const GroundSample nadir = geo.SampleGround(p, side, 0.0);
      const double first_usable_range = nadir.slant_range_m + o.masks.first_return_margin_bins * slant_axis.bin_size_m;
      const FlatSeabed seabed(geo.Frame(p, side));  // the flat model's slant ranges, without the seabed points
      // Pixels along this side's row: column bins_per_side - 1 - bin (port) or bins_per_side + bin.
      const int direction = side == Side::kPort ? -1 : 1;
      const int first_col = axis.ColumnOfBin(0, side);
      float* const intensity_row = out.intensity[p];
      uchar* const with_turns_row = out.mask_with_turns[p];
      uchar* const mask_row = out.mask[p];
      const double slant_centre = slant_axis.bins_per_side - 0.5;  // RangeAxis::ColumnOfRange, inlined
      const double per_slant_bin = 1.0 / slant_axis.bin_size_m;
      // Flat seabed: 1 / cos^2(incidence) = slant^2 / height^2, without a division per pixel.
      const double along2 = seabed.along_down_m * seabed.along_down_m;
      const double per_height2 = seabed.height_m > 0.0 ? 1.0 / (seabed.height_m * seabed.height_m) : 0.0;
      const double max_lambert = 1.0 / min_cos2;
      int bin = 0;
#ifdef SSS_HAVE_AVX2_KERNELS
      if (flat && use_avx2 && raw_cols >= 2) {
        const FlatSideArgs args{raw, raw_cols, axis.bin_size_m, along2, per_height2, seabed.height_m > 0.0,
                                max_lambert, slant_centre, per_slant_bin, side == Side::kPort, lambertian,
                                first_usable_range, nadir_bins, outer_start, glitch, turn};
        bin = ResampleFlatSideAvx2(args, axis.bins_per_side, first_col, intensity_row, with_turns_row, mask_row);
      }
#endif
      for (; bin < axis.bins_per_side; ++bin) {
        const int col = first_col + direction * bin;
        const double ground_range_m = (bin + 0.5) * axis.bin_size_m;
        double slant_range_m = 0.0, lambert = 1.0;  // lambert = 1 / max(cos^2(incidence), min_cos2)
        if (flat) {
          const double slant2 = ground_range_m * ground_range_m + along2;
          slant_range_m = std::sqrt(slant2);  // FlatSeabed::SlantRange
          lambert = seabed.height_m > 0.0 && slant2 > 0.0 ? std::min(slant2 * per_height2, max_lambert) : max_lambert;
        } else {
          const GroundSample g = geo.SampleGround(p, side, ground_range_m);
          slant_range_m = g.slant_range_m;
          const double c = std::max(g.cos_incidence, 0.0);
          lambert = 1.0 / std::max(c * c, min_cos2);
        }
        const double offset = slant_range_m * per_slant_bin;
        float value = SampleRow(raw, raw_cols, side == Side::kPort ? slant_centre - offset : slant_centre + offset);
        if (lambertian && std::isfinite(value)) value = static_cast<float>(value * lambert);
        const bool usable = std::isfinite(value) && !glitch && bin >= nadir_bins &&
                            bin < outer_start && slant_range_m >= first_usable_range;
        intensity_row[col] = value;
        with_turns_row[col] = usable ? 255 : 0;
        mask_row[col] = usable && !turn ? 255 : 0;
      }
    }
  }, o.threads, 16);

  out.gain.assign(cols, 1.0);
  if (o.correction == IntensityCorrection::kLambertianAndGain) {
    out.gain = GainCurve(out.intensity, out.mask, o.gain_smoothing_bins, o.threads);
    ParallelFor(0, rows, [&](int p) {
      for (int c = 0; c < cols; ++c) out.intensity(p, c) = static_cast<float>(out.intensity(p, c) / out.gain[c]);
    }, o.threads, 64);
  }

  return out;
}

cv::Mat_<uchar> Image8(const CanonicalSwath& canonical, const CanonicalOptions& o) {
  const cv::Mat_<float>& intensity = canonical.intensity;
  const cv::Mat_<uchar>& mask = canonical.mask.empty() ? canonical.mask_with_turns : canonical.mask;
  const int rows = intensity.rows, cols = intensity.cols;
  // The stretch from the usable pixels of every other ping.
  std::vector<float> logs;
  logs.reserve(static_cast<size_t>(rows) * cols / 4);
  for (int p = 0; p < rows; p += 2)
    for (int c = 0; c < cols; ++c)
      if (mask(p, c) && intensity(p, c) > 0.0f) logs.push_back(std::log(intensity(p, c)));
  const RobustLevels levels = RobustLevelsOf(logs);
  const double lo = levels.median - o.black_spreads * levels.spread, hi = levels.median + o.white_spreads * levels.spread;
  cv::Mat_<uchar> out(rows, cols);
  ParallelFor(0, rows, [&](int p) {
    for (int c = 0; c < cols; ++c) {
      const float v = intensity(p, c);
      const double level = std::isfinite(v) ? (std::log(std::max(v, 1e-12f)) - lo) / (hi - lo) : 0.0;
      out(p, c) = static_cast<uchar>(std::clamp(level, 0.0, 1.0) * 255.0 + 0.5);
    }
  }, o.threads, 64);
  return out;
}

}  // namespace sss::image
