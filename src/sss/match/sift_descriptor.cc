#include "sss/match/sift_descriptor.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <numbers>
#include <stdexcept>

#ifdef __x86_64__
#include <immintrin.h>
#endif

#include <opencv2/core/hal/hal.hpp>
#include <opencv2/imgproc.hpp>

#include "sss/core/cpu.h"
#include "sss/core/parallel.h"

namespace sss::match {

std::string SiftDescriptorOptions::Check() const {
  if (!(sigma_px > 0.0 && std::isfinite(sigma_px))) return "sigma_px must be > 0";
  if (!(image_blur_px >= 0.0 && image_blur_px < sigma_px)) return "image_blur_px must be in [0, sigma_px)";
  if (!(cell_scales > 0.0 && std::isfinite(cell_scales))) return "cell_scales must be > 0";
  if (!(clip > 0.0 && clip <= 1.0)) return "clip must be in (0, 1]";
  if (!(integer_scale > 0.0 && std::isfinite(integer_scale))) return "integer_scale must be > 0";
  if (threads < 0) return "threads must be >= 0";
  return {};
}

namespace {

constexpr int kCells = kSiftCells, kBins = kSiftOrientations;
// The histogram: a cell of margin on each side (each pixel adds into the 2 x 2 cells around it),
// 8 orientations per cell (a pixel adds into its two nearest, wrapping from 7 to 0), and two
// copies, for the window's even and odd columns, so that neighbouring pixels, which mostly add
// into the same bins, do not each wait for the other's sum; the copies are added at the end.
constexpr int kSide = kCells + 2;
constexpr int kCopy = kSide * kSide * kBins;
constexpr int kHistogramSize = 2 * kCopy;
constexpr float kCentre = kCells / 2 - 0.5f;  // a pixel's cell coordinate = its turned offset / cell + this

// Each pixel's gradient on the pyramid's first layer: magnitude and angle (degrees, [0, 360)),
// by central differences; 0 on the outer rows and columns, which have no gradient (they add
// nothing to any window).
struct Gradients {
  cv::Mat_<float> magnitude, degrees;
};

Gradients GradientsOf(const cv::Mat& image_8u, const SiftDescriptorOptions& o) {
  cv::Mat_<float> layer;
  image_8u.convertTo(layer, CV_32F);
  const double sigma = std::sqrt(std::max(o.sigma_px * o.sigma_px - o.image_blur_px * o.image_blur_px, 0.01));
  cv::GaussianBlur(layer, layer, cv::Size(), sigma, sigma);
  Gradients g{cv::Mat_<float>::zeros(layer.size()), cv::Mat_<float>::zeros(layer.size())};
  const int inner = layer.cols - 2;
  if (layer.rows < 3 || inner < 1) return g;
  std::vector<float> dx(inner), dy(inner);
  for (int r = 1; r + 1 < layer.rows; ++r) {
    const float* up = layer[r - 1];
    const float* mid = layer[r];
    const float* down = layer[r + 1];
    for (int c = 1; c <= inner; ++c) {
      dx[c - 1] = mid[c + 1] - mid[c - 1];
      dy[c - 1] = up[c] - down[c];  // rows run down: up the image is positive
    }
    cv::hal::magnitude32f(dx.data(), dy.data(), &g.magnitude(r, 1), inner);
    cv::hal::fastAtan32f(dy.data(), dx.data(), &g.degrees(r, 1), inner, true);
  }
  return g;
}

// The window of one keypoint size: its radius and the Gaussian weight of each offset, which
// depends on the distance only (the window's rotation does not change it).
struct Window {
  float size = -1.0f;
  float cell_px = 0.0f;
  int radius = 0;
  std::vector<float> weight;  // (2 radius + 1)^2, row-major

  void Make(float keypoint_size, const SiftDescriptorOptions& o, int max_radius) {
    size = keypoint_size;
    cell_px = static_cast<float>(o.cell_scales) * (keypoint_size * 0.5f);
    // The window reaches the turned square's corner, with half a cell more for the interpolation.
    radius = std::min(static_cast<int>(std::lround(cell_px * std::numbers::sqrt2 * (kCells + 1) * 0.5)), max_radius);
    const int side = 2 * radius + 1;
    weight.resize(static_cast<size_t>(side) * side);
    // Gaussian of sigma = half the window's width (kCells / 2 cells), in cell units.
    const float exp_scale = -1.0f / (kCells * kCells * 0.5f);
    const float inv_cell2 = 1.0f / (cell_px * cell_px);
    for (int i = -radius; i <= radius; ++i)
      for (int j = -radius; j <= radius; ++j)
        weight[static_cast<size_t>(i + radius) * side + (j + radius)] =
            std::exp(static_cast<float>(i * i + j * j) * inv_cell2 * exp_scale);
  }
};

// One row of a keypoint's window: its pixels j_begin..j_end (inclusive) of the row i, turned by
// the keypoint's angle into cell coordinates, added into the histogram.
struct WindowRow {
  const float* magnitude;  // of the pixel j: magnitude[j], degrees[j], weight[j]
  const float* degrees;
  const float* weight;
  float fi, cos_t, sin_t;  // the row's offset; the angle's cosine and sine over the cell width
  float angle_deg;
  int j_first;             // the row's first pixel, for the copy each pixel adds into
};

void AddPixelsScalar(const WindowRow& w, int j_begin, int j_end, float* histogram) {
  const float bins_per_degree = kBins / 360.0f;
  for (int j = j_begin; j <= j_end; ++j) {
    const float fj = static_cast<float>(j);
    const float c_rot = fj * w.cos_t - w.fi * w.sin_t;
    const float r_rot = fj * w.sin_t + w.fi * w.cos_t;
    const float rbin = r_rot + kCentre, cbin = c_rot + kCentre;
    if (!(rbin > -1.0f && rbin < kCells && cbin > -1.0f && cbin < kCells)) continue;
    const float obin = (w.degrees[j] - w.angle_deg) * bins_per_degree;
    const float mag = w.magnitude[j] * w.weight[j];
    const float r0 = std::floor(rbin), c0 = std::floor(cbin), o0 = std::floor(obin);
    const float r = rbin - r0, c = cbin - c0, o = obin - o0;
    // Trilinear: the magnitude split between the two rows, columns and orientations around it.
    const float v_r1 = mag * r, v_r0 = mag - v_r1;
    const float v_rc11 = v_r1 * c, v_rc10 = v_r1 - v_rc11;
    const float v_rc01 = v_r0 * c, v_rc00 = v_r0 - v_rc01;
    const float lower = 1.0f - o;
    const int bin0 = static_cast<int>(o0) & (kBins - 1), bin1 = (bin0 + 1) & (kBins - 1);
    float* h = histogram + ((j - w.j_first) & 1) * kCopy +
               ((static_cast<int>(r0) + 1) * kSide + static_cast<int>(c0) + 1) * kBins;
    h[bin0] += v_rc00 * lower, h[bin1] += v_rc00 * o;
    h[kBins + bin0] += v_rc01 * lower, h[kBins + bin1] += v_rc01 * o;
    h[kSide * kBins + bin0] += v_rc10 * lower, h[kSide * kBins + bin1] += v_rc10 * o;
    h[(kSide + 1) * kBins + bin0] += v_rc11 * lower, h[(kSide + 1) * kBins + bin1] += v_rc11 * o;
  }
}

#ifdef SSS_HAVE_AVX2_KERNELS
// The same, eight pixels at a time: AddPixelsScalar's arithmetic operation by operation (no FMA,
// the same roundings, each copy's sums in the same order), so both give the same bits. Each
// pixel's two orientation weights are put into its cells' 8 bins as one vector, turned into place
// (the lanes other than its two orientations add exactly 0). Returns the pixels done.
[[gnu::target("avx2")]] int AddPixelsAvx2(const WindowRow& w, int j_begin, int j_end, float* histogram) {
  const __m256 bins_per_degree = _mm256_set1_ps(kBins / 360.0f);
  const __m256 cos_t = _mm256_set1_ps(w.cos_t), sin_t = _mm256_set1_ps(w.sin_t);
  const __m256 fi_sin = _mm256_set1_ps(w.fi * w.sin_t), fi_cos = _mm256_set1_ps(w.fi * w.cos_t);
  const __m256 centre = _mm256_set1_ps(kCentre), angle = _mm256_set1_ps(w.angle_deg);
  const __m256 below = _mm256_set1_ps(-1.0f), above = _mm256_set1_ps(static_cast<float>(kCells));
  const __m256 one = _mm256_set1_ps(1.0f);
  const __m256i lanes = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7), seven = _mm256_set1_epi32(kBins - 1);
  const __m256i side = _mm256_set1_epi32(kSide), margin = _mm256_set1_epi32(kSide + 1);
  const __m256 first = _mm256_setr_ps(1, 0, 0, 0, 0, 0, 0, 0), second = _mm256_setr_ps(0, 1, 0, 0, 0, 0, 0, 0);
  alignas(32) int cell[8], bin0[8];
  alignas(32) float lower[8], upper[8], v00[8], v01[8], v10[8], v11[8];
  int j = j_begin;
  for (; j + 7 <= j_end; j += 8) {
    const __m256 fj = _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(j), lanes));
    const __m256 c_rot = _mm256_sub_ps(_mm256_mul_ps(fj, cos_t), fi_sin);
    const __m256 r_rot = _mm256_add_ps(_mm256_mul_ps(fj, sin_t), fi_cos);
    const __m256 rbin = _mm256_add_ps(r_rot, centre), cbin = _mm256_add_ps(c_rot, centre);
    const __m256 inside = _mm256_and_ps(
        _mm256_and_ps(_mm256_cmp_ps(rbin, below, _CMP_GT_OQ), _mm256_cmp_ps(rbin, above, _CMP_LT_OQ)),
        _mm256_and_ps(_mm256_cmp_ps(cbin, below, _CMP_GT_OQ), _mm256_cmp_ps(cbin, above, _CMP_LT_OQ)));
    int todo = _mm256_movemask_ps(inside);
    if (todo == 0) continue;
    const __m256 obin = _mm256_mul_ps(_mm256_sub_ps(_mm256_loadu_ps(w.degrees + j), angle), bins_per_degree);
    const __m256 mag = _mm256_mul_ps(_mm256_loadu_ps(w.magnitude + j), _mm256_loadu_ps(w.weight + j));
    const __m256 r0 = _mm256_floor_ps(rbin), c0 = _mm256_floor_ps(cbin), o0 = _mm256_floor_ps(obin);
    const __m256 r = _mm256_sub_ps(rbin, r0), c = _mm256_sub_ps(cbin, c0), o = _mm256_sub_ps(obin, o0);
    const __m256 v_r1 = _mm256_mul_ps(mag, r), v_r0 = _mm256_sub_ps(mag, v_r1);
    const __m256 v_rc11 = _mm256_mul_ps(v_r1, c), v_rc10 = _mm256_sub_ps(v_r1, v_rc11);
    const __m256 v_rc01 = _mm256_mul_ps(v_r0, c), v_rc00 = _mm256_sub_ps(v_r0, v_rc01);
    // (Lanes outside the window are never added: their cells may lie outside the histogram.)
    const __m256i cells = _mm256_add_epi32(
        _mm256_add_epi32(_mm256_mullo_epi32(_mm256_cvttps_epi32(r0), side), _mm256_cvttps_epi32(c0)), margin);
    _mm256_store_si256(reinterpret_cast<__m256i*>(cell), cells);
    _mm256_store_si256(reinterpret_cast<__m256i*>(bin0), _mm256_and_si256(_mm256_cvttps_epi32(o0), seven));
    _mm256_store_ps(lower, _mm256_sub_ps(one, o));
    _mm256_store_ps(upper, o);
    _mm256_store_ps(v00, v_rc00), _mm256_store_ps(v01, v_rc01), _mm256_store_ps(v10, v_rc10), _mm256_store_ps(v11, v_rc11);
    const int parity = (j - w.j_first) & 1;
    for (; todo != 0; todo &= todo - 1) {
      const int lane = __builtin_ctz(static_cast<unsigned>(todo));
      const __m256i turn = _mm256_and_si256(_mm256_sub_epi32(lanes, _mm256_set1_epi32(bin0[lane])), seven);
      const __m256 spread = _mm256_add_ps(_mm256_mul_ps(_mm256_permutevar8x32_ps(first, turn), _mm256_set1_ps(lower[lane])),
                                          _mm256_mul_ps(_mm256_permutevar8x32_ps(second, turn), _mm256_set1_ps(upper[lane])));
      float* h = histogram + ((lane + parity) & 1) * kCopy + cell[lane] * kBins;
      _mm256_storeu_ps(h, _mm256_add_ps(_mm256_loadu_ps(h), _mm256_mul_ps(_mm256_set1_ps(v00[lane]), spread)));
      float* h01 = h + kBins;
      _mm256_storeu_ps(h01, _mm256_add_ps(_mm256_loadu_ps(h01), _mm256_mul_ps(_mm256_set1_ps(v01[lane]), spread)));
      float* h10 = h + kSide * kBins;
      _mm256_storeu_ps(h10, _mm256_add_ps(_mm256_loadu_ps(h10), _mm256_mul_ps(_mm256_set1_ps(v10[lane]), spread)));
      float* h11 = h + (kSide + 1) * kBins;
      _mm256_storeu_ps(h11, _mm256_add_ps(_mm256_loadu_ps(h11), _mm256_mul_ps(_mm256_set1_ps(v11[lane]), spread)));
    }
  }
  return j - j_begin;
}
#endif

// The open interval of j where lo < a j + b < hi, intersected with [first, last] (inclusive);
// inv_a = 1 / a, once per keypoint.
void Narrow(float a, float inv_a, float b, float lo, float hi, int& first, int& last) {
  if (a == 0.0f) {
    if (!(b > lo && b < hi)) first = last + 1;
    return;
  }
  float from = (lo - b) * inv_a, to = (hi - b) * inv_a;
  if (a < 0.0f) std::swap(from, to);
  // A pixel of slack at either end (the exact test decides there), and no float beyond an int.
  if (from > first) first = static_cast<int>(std::floor(std::min(from, static_cast<float>(last + 1))));
  if (to < last) last = static_cast<int>(std::ceil(std::max(to, static_cast<float>(first - 1))));
}

void DescribeOne(const Gradients& g, const cv::KeyPoint& kp, const Window& win, const SiftDescriptorOptions& o,
                 bool use_avx2, float* histogram, uchar* out) {
  const int rows = g.magnitude.rows, cols = g.magnitude.cols;
  // (A keypoint far outside the image has no pixel in its window: clamped, it stays outside.)
  const int x = cvRound(std::clamp(kp.pt.x, -1e7f, 1e7f)), y = cvRound(std::clamp(kp.pt.y, -1e7f, 1e7f));
  float angle = 360.0f - kp.angle;  // OpenCV's: its keypoint angles turn the other way
  if (std::abs(angle - 360.0f) < FLT_EPSILON) angle = 0.0f;
  const float radians = angle * static_cast<float>(std::numbers::pi / 180.0);
  WindowRow row{};
  row.cos_t = std::cos(radians) / win.cell_px, row.sin_t = std::sin(radians) / win.cell_px;
  row.angle_deg = angle;
  const float inv_sin = row.sin_t != 0.0f ? 1.0f / row.sin_t : 0.0f, inv_cos = row.cos_t != 0.0f ? 1.0f / row.cos_t : 0.0f;
  std::fill(histogram, histogram + kHistogramSize, 0.0f);
  const int side = 2 * win.radius + 1;
  const int i_first = std::max(-win.radius, 1 - y), i_last = std::min(win.radius, rows - 2 - y);
  for (int i = i_first; i <= i_last; ++i) {
    row.fi = static_cast<float>(i);
    int j_first = std::max(-win.radius, 1 - x), j_last = std::min(win.radius, cols - 2 - x);
    // row bin = j sin_t + i cos_t + centre, column bin = j cos_t - i sin_t + centre, each in (-1, kCells)
    Narrow(row.sin_t, inv_sin, row.fi * row.cos_t + kCentre, -1.0f, kCells, j_first, j_last);
    Narrow(row.cos_t, inv_cos, -row.fi * row.sin_t + kCentre, -1.0f, kCells, j_first, j_last);
    if (j_first > j_last) continue;
    row.magnitude = g.magnitude[y + i] + x;
    row.degrees = g.degrees[y + i] + x;
    row.weight = &win.weight[static_cast<size_t>(i + win.radius) * side + win.radius];
    row.j_first = j_first;
    int done = 0;
#ifdef SSS_HAVE_AVX2_KERNELS
    if (use_avx2) done = AddPixelsAvx2(row, j_first, j_last, histogram);
#else
    (void)use_avx2;
#endif
    AddPixelsScalar(row, j_first + done, j_last, histogram);
  }
  // The two copies added; the margin cells dropped; normalised, clipped, normalised again.
  float values[kSiftLength];
  for (int r = 0; r < kCells; ++r)
    for (int c = 0; c < kCells; ++c) {
      const float* h = histogram + ((r + 1) * kSide + c + 1) * kBins;
      for (int b = 0; b < kBins; ++b) values[(r * kCells + c) * kBins + b] = h[b] + h[kCopy + b];
    }
  float norm2 = 0.0f;
  for (const float v : values) norm2 += v * v;
  const float threshold = std::sqrt(norm2) * static_cast<float>(o.clip);
  norm2 = 0.0f;
  for (float& v : values) {
    v = std::min(v, threshold);
    norm2 += v * v;
  }
  const float scale = static_cast<float>(o.integer_scale) / std::max(std::sqrt(norm2), FLT_EPSILON);
  for (int k = 0; k < kSiftLength; ++k) out[k] = cv::saturate_cast<uchar>(values[k] * scale);
}

}  // namespace

cv::Mat DescribeSift(const cv::Mat& image, const std::vector<cv::KeyPoint>& keypoints,
                     const SiftDescriptorOptions& o) {
  if (const std::string problem = o.Check(); !problem.empty())
    throw std::invalid_argument("SiftDescriptorOptions: " + problem);
  if (image.type() != CV_8UC1) throw std::invalid_argument("DescribeSift: the image must be 8-bit, one channel");
  cv::Mat descriptors(static_cast<int>(keypoints.size()), kSiftLength, CV_8U);
  if (keypoints.empty()) return descriptors;
  for (size_t k = 0; k < keypoints.size(); ++k) {
    const cv::KeyPoint& kp = keypoints[k];
    if (!(kp.size > 0.0f && std::isfinite(kp.size) && std::isfinite(kp.angle) && std::isfinite(kp.pt.x) &&
          std::isfinite(kp.pt.y)))
      throw std::invalid_argument("DescribeSift: keypoint " + std::to_string(k) +
                                  " needs a finite position and angle and a size > 0");
  }
  const Gradients g = GradientsOf(image, o);
  const int max_radius = static_cast<int>(std::sqrt(static_cast<double>(image.cols) * image.cols +
                                                    static_cast<double>(image.rows) * image.rows));
  const bool use_avx2 = o.simd && HasAvx2();
  // Blocks of keypoints on the workers, each with its own window weights and histogram (the last
  // swath of a survey is described while the other cores wait for its pairs).
  constexpr int kBlock = 512;
  const int blocks = static_cast<int>((keypoints.size() + kBlock - 1) / kBlock);
  ParallelFor(0, blocks, [&](int block) {
    Window w;
    alignas(32) float histogram[kHistogramSize];
    const size_t end = std::min(keypoints.size(), static_cast<size_t>(block + 1) * kBlock);
    for (size_t k = static_cast<size_t>(block) * kBlock; k < end; ++k) {
      if (keypoints[k].size != w.size) w.Make(keypoints[k].size, o, max_radius);
      DescribeOne(g, keypoints[k], w, o, use_avx2, histogram, descriptors.ptr<uchar>(static_cast<int>(k)));
    }
  }, o.threads);
  return descriptors;
}

}  // namespace sss::match
