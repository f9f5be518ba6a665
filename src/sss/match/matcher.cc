#include "sss/match/matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/core/hal/hal.hpp>

#include "sss/core/cpu.h"
#include "sss/core/pose.h"

#ifdef SSS_HAVE_AVX2_KERNELS
#include <immintrin.h>
#endif

namespace sss::match {
namespace {

// Keypoint indices on a square grid of geo positions, sorted by cell (row, then column, then
// index) so that a search walks each row of cells as one contiguous run, found by binary search,
// instead of one hash lookup per cell. Visits the candidates in the order of the cells (row-major)
// and by index within a cell. Keypoints whose position is not finite are never found.
class GeoIndex {
 public:
  GeoIndex(const std::vector<Eigen::Vector2d>& positions, double cell_m) : positions_(positions), cell_(cell_m) {
    for (size_t k = 0; k < positions.size(); ++k)
      if (positions[k].allFinite()) entries_.push_back({Cell(positions[k]), static_cast<int>(k)});
    std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
      return a.cell != b.cell ? a.cell < b.cell : a.index < b.index;
    });
    for (size_t e = 0; e < entries_.size(); ++e)
      if (rows_.empty() || rows_.back().row != entries_[e].cell.first) rows_.push_back({entries_[e].cell.first, e});
  }
  template <class F>
  void ForEachWithin(const Eigen::Vector2d& p, double radius, F&& f) const {
    if (!p.allFinite() || !(radius >= 0.0)) return;
    const int64_t reach = static_cast<int64_t>(std::min(std::ceil(radius / cell_), 1e9));
    const auto [i0, j0] = Cell(p);
    auto row = std::lower_bound(rows_.begin(), rows_.end(), i0 - reach,
                                [](const RowStart& r, int64_t i) { return r.row < i; });
    for (; row != rows_.end() && row->row <= i0 + reach; ++row) {
      const size_t end = row + 1 == rows_.end() ? entries_.size() : (row + 1)->first;
      auto it = std::lower_bound(entries_.begin() + static_cast<std::ptrdiff_t>(row->first),
                                 entries_.begin() + static_cast<std::ptrdiff_t>(end), j0 - reach,
                                 [](const Entry& e, int64_t j) { return e.cell.second < j; });
      for (; it != entries_.begin() + static_cast<std::ptrdiff_t>(end) && it->cell.second <= j0 + reach; ++it)
        if ((positions_[it->index] - p).squaredNorm() <= radius * radius) f(it->index);
    }
  }

 private:
  using CellKey = std::pair<int64_t, int64_t>;  // (north, east) cell
  struct Entry {
    CellKey cell;
    int index;
  };
  struct RowStart {
    int64_t row;
    size_t first;  // entries_ index
  };
  CellKey Cell(const Eigen::Vector2d& p) const {
    return {static_cast<int64_t>(std::floor(p.x() / cell_)), static_cast<int64_t>(std::floor(p.y() / cell_))};
  }
  const std::vector<Eigen::Vector2d>& positions_;
  double cell_;
  std::vector<Entry> entries_;
  std::vector<RowStart> rows_;
};

// The squared L2 distance of two 8-bit vectors, exactly (< 2^31 for n < 2^15).
int32_t SquaredDistanceU8(const uchar* a, const uchar* b, int n) {
  int32_t sum = 0;
  for (int k = 0; k < n; ++k) {
    const int32_t diff = static_cast<int32_t>(a[k]) - static_cast<int32_t>(b[k]);
    sum += diff * diff;
  }
  return sum;
}

#ifdef SSS_HAVE_AVX2_KERNELS
// The same, 32 bytes at a time (|a - b| by saturated differences, squared and paired by madd:
// integer arithmetic, so exactly the same sum); the last n % 32 by the scalar loop.
[[gnu::target("avx2")]] int32_t SquaredDistanceU8Avx2(const uchar* a, const uchar* b, int n) {
  const __m256i zero = _mm256_setzero_si256();
  __m256i acc = zero;
  int k = 0;
  for (; k + 32 <= n; k += 32) {
    const __m256i va = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(a + k));
    const __m256i vb = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b + k));
    const __m256i diff = _mm256_or_si256(_mm256_subs_epu8(va, vb), _mm256_subs_epu8(vb, va));
    const __m256i lo = _mm256_unpacklo_epi8(diff, zero), hi = _mm256_unpackhi_epi8(diff, zero);
    acc = _mm256_add_epi32(acc, _mm256_add_epi32(_mm256_madd_epi16(lo, lo), _mm256_madd_epi16(hi, hi)));
  }
  const __m128i half = _mm_add_epi32(_mm256_castsi256_si128(acc), _mm256_extracti128_si256(acc, 1));
  const __m128i quarter = _mm_add_epi32(half, _mm_shuffle_epi32(half, _MM_SHUFFLE(1, 0, 3, 2)));
  const __m128i one = _mm_add_epi32(quarter, _mm_shuffle_epi32(quarter, _MM_SHUFFLE(2, 3, 0, 1)));
  return _mm_cvtsi128_si32(one) + SquaredDistanceU8(a + k, b + k, n - k);
}
#endif

// `simd`: MatchOptions::simd.
double DescriptorDistance(const SwathFeatures& s, int i, const SwathFeatures& d, int j, bool simd) {
  if (s.binary)
    return cv::hal::normHamming(s.descriptors.ptr<uchar>(i), d.descriptors.ptr<uchar>(j), s.descriptors.cols);
  const int n = s.descriptors.cols;
  if (s.descriptors.type() == CV_8U) {  // SIFT's integer values: the exact squared distance (< 2^31)
    const uchar* a = s.descriptors.ptr<uchar>(i);
    const uchar* b = d.descriptors.ptr<uchar>(j);
#ifdef SSS_HAVE_AVX2_KERNELS
    if (simd && HasAvx2()) return std::sqrt(static_cast<double>(SquaredDistanceU8Avx2(a, b, n)));
#endif
    return std::sqrt(static_cast<double>(SquaredDistanceU8(a, b, n)));
  }
  const Eigen::Map<const Eigen::VectorXf> a(s.descriptors.ptr<float>(i), n), b(d.descriptors.ptr<float>(j), n);
  return std::sqrt(static_cast<double>((a - b).squaredNorm()));
}

int PingOf(const cv::KeyPoint& kp, const std::vector<double>& distance_m) {
  return std::clamp(static_cast<int>(std::lround(kp.pt.y)), 0, static_cast<int>(distance_m.size()) - 1);
}

// The nearest descriptor among the candidates, and the second nearest for the ratio test.
struct Choice {
  int best_index = -1, candidates = 0;
  double best = std::numeric_limits<double>::infinity(), second = best;

  void Offer(int j, double distance) {
    ++candidates;
    if (distance < best) {
      second = best;
      best = distance;
      best_index = j;
    } else if (distance < second) {
      second = distance;
    }
  }
  // The absolute bound, and the ratio test when there is more than one candidate (a single
  // candidate is accepted on the bound alone, as in the paper).
  bool Accept(double ratio, double max_distance) const {
    return best_index >= 0 && best <= max_distance && (candidates == 1 || best <= ratio * second);
  }
};

// Near-neighbour search with the descriptor tests, source -> target, among the keypoints of the
// coarse rank, within the DR-uncertainty (or fixed) radius.
// `max_radius_m` caps the search radius (infinity = none); *capped tells whether it did.
std::vector<TentativeMatch> CoarseMatches(const SwathForMatching& src, const SwathForMatching& dst, const MatchOptions& o,
                                          double max_radius_m, bool* capped) {
  const SwathFeatures& s = *src.features;
  const SwathFeatures& d = *dst.features;
  std::vector<TentativeMatch> out;
  if (s.keypoints.empty() || d.keypoints.empty()) return out;
  auto coarse = [&](const cv::KeyPoint& kp) { return o.coarse_max_rank < 0 || kp.class_id <= o.coarse_max_rank; };
  std::vector<Eigen::Vector2d> positions;
  std::vector<int> targets;
  std::vector<double> target_at;  // distance along the survey at each target's ping, m
  for (size_t j = 0; j < d.keypoints.size(); ++j)
    if (coarse(d.keypoints[j])) {
      positions.push_back(d.position_m[j]);
      targets.push_back(static_cast<int>(j));
      target_at.push_back((*dst.distance_m)[PingOf(d.keypoints[j], *dst.distance_m)]);
    }
  const double dst_lo = dst.distance_m->front(), dst_hi = dst.distance_m->back();
  auto radius_for = [&](double travelled) {
    const double r = o.search == SearchRadius::kFixed ? o.radius_m : o.radius_m + o.drift_fraction * travelled;
    if (r <= max_radius_m) return r;
    *capped = true;
    return max_radius_m;
  };
  const GeoIndex index(positions, std::max(o.radius_m, 4.0));
  for (size_t i = 0; i < s.keypoints.size(); ++i) {
    if (!coarse(s.keypoints[i])) continue;
    const double at = (*src.distance_m)[PingOf(s.keypoints[i], *src.distance_m)];
    // The farthest target ping of the pair bounds the travelled distance from above.
    const double travelled = std::max(std::abs(at - dst_lo), std::abs(at - dst_hi));
    Choice choice;
    index.ForEachWithin(s.position_m[i], radius_for(travelled), [&](int k) {
      const int j = targets[k];
      // The exact travelled distance between these two pings.
      if (o.search == SearchRadius::kDeadReckoningUncertainty) {
        const double r = radius_for(std::abs(at - target_at[k]));
        if ((d.position_m[j] - s.position_m[i]).squaredNorm() > r * r) return;
      }
      choice.Offer(j, DescriptorDistance(s, static_cast<int>(i), d, j, o.simd));
    });
    if (choice.Accept(o.ratio, o.max_descriptor_distance)) out.push_back({static_cast<int>(i), choice.best_index, choice.best});
  }
  return out;
}

// Every source keypoint searched among all target keypoints within guided_radius_m of where the
// model predicts it.
std::vector<TentativeMatch> GuidedMatches(const SwathForMatching& src, const SwathForMatching& dst, const GeoModel& model,
                                     const MatchOptions& o) {
  const SwathFeatures& s = *src.features;
  const SwathFeatures& d = *dst.features;
  std::vector<TentativeMatch> out;
  if (s.keypoints.empty() || d.keypoints.empty()) return out;
  const GeoIndex index(d.position_m, std::max(o.guided_radius_m, 1.0));
  for (size_t i = 0; i < s.keypoints.size(); ++i) {
    const double at = (*src.distance_m)[PingOf(s.keypoints[i], *src.distance_m)];
    Choice choice;
    index.ForEachWithin(s.position_m[i] + model.At(at), o.guided_radius_m,
                        [&](int j) { choice.Offer(j, DescriptorDistance(s, static_cast<int>(i), d, j, o.simd)); });
    if (choice.Accept(o.guided_ratio, o.max_descriptor_distance))
      out.push_back({static_cast<int>(i), choice.best_index, choice.best});
  }
  return out;
}

// Least-squares geo model through the given samples (a constant when they span too little).
GeoModel FitGeoModel(const std::vector<int>& samples, const std::vector<double>& along,
                     const std::vector<Eigen::Vector2d>& delta, double mean_along, double min_baseline) {
  GeoModel m;
  m.mean_along_m = mean_along;
  if (samples.empty()) return m;
  double lo = along[samples[0]], hi = lo;
  Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d rhs = Eigen::Matrix2d::Zero();  // columns: north, east
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int k : samples) {
    lo = std::min(lo, along[k]);
    hi = std::max(hi, along[k]);
    const Eigen::Vector2d basis(1.0, along[k] - mean_along);
    normal += basis * basis.transpose();
    rhs += basis * delta[k].transpose();
    sum += delta[k];
  }
  if (hi - lo < min_baseline || std::abs(normal.determinant()) < 1e-9) {
    m.offset_m = sum / static_cast<double>(samples.size());
    return m;
  }
  const Eigen::Matrix2d coeffs = normal.ldlt().solve(rhs);
  m.offset_m = coeffs.row(0).transpose();
  m.slope = coeffs.row(1).transpose();
  return m;
}

// One direction, source -> target: the coarse stage, then the guided stage around its model.
struct DirectionResult {
  std::vector<TentativeMatch> matches;  // final inliers
  int tentative = 0, coarse_inliers = 0, guided_inliers = 0;
  SlidingFit model;
};

DirectionResult MatchDirection(const SwathForMatching& src, const SwathForMatching& dst, const MatchOptions& o,
                               bool mirrored) {
  DirectionResult out;
  // Attempts, cheapest first: the capped radius before the full DR bound (only when the cap bound
  // a search), the strongest keypoints before all of them (a thin overlap strip may need all).
  constexpr double kNoCap = std::numeric_limits<double>::infinity();
  const double first_radius_m =
      o.search == SearchRadius::kDeadReckoningUncertainty && o.first_radius_max_m > 0.0 ? o.first_radius_max_m : kNoCap;
  std::vector<TentativeMatch> coarse;
  bool capped = false;
  auto attempt = [&](double max_radius_m, bool all_ranks) {
    MatchOptions options = o;
    if (all_ranks) options.coarse_max_rank = -1;
    coarse = CoarseMatches(src, dst, options, max_radius_m, &capped);
    out.model = SlidingCheck(coarse, src, dst, options, mirrored);
    return static_cast<int>(out.model.inliers.size()) >= o.min_inliers;
  };
  const bool ranked = o.coarse_max_rank >= 0;
  const bool found = attempt(first_radius_m, false) || (ranked && attempt(first_radius_m, true));
  if (!found && capped && !attempt(kNoCap, false) && ranked) attempt(kNoCap, true);
  out.tentative = static_cast<int>(coarse.size());
  out.coarse_inliers = static_cast<int>(out.model.inliers.size());
  if (out.coarse_inliers < o.min_inliers) return out;
  if (!o.guided) {
    for (int k : out.model.inliers) out.matches.push_back(coarse[k]);
    return out;
  }
  const std::vector<TentativeMatch> guided = GuidedMatches(src, dst, out.model.geo, o);
  SlidingFit fine = SlidingCheck(guided, src, dst, o, mirrored);
  out.guided_inliers = static_cast<int>(fine.inliers.size());
  for (int k : fine.inliers) out.matches.push_back(guided[k]);
  out.model = std::move(fine);
  return out;
}

// The tentative matches of a geo-model check, by component: along-survey distance from the mean
// and the DR offset (north, east).
struct GeoSamples {
  std::vector<double> along_from_mean, north, east;

  // Squared residual of sample k under `m` (m.At(along) subtracted from the offset, component
  // by component, then x^2 + y^2: what Eigen's (delta - m.At(along)).squaredNorm() computes).
  double Residual2(int k, const GeoModel& m) const {
    const double n = north[k] - (m.offset_m.x() + along_from_mean[k] * m.slope.x());
    const double e = east[k] - (m.offset_m.y() + along_from_mean[k] * m.slope.y());
    return n * n + e * e;
  }
  // Whether more than `to_beat` samples have Residual2 < threshold2; stops as soon as the rest
  // could not make it. `simd`: MatchOptions::simd.
  bool MoreBelowThan(const GeoModel& m, double threshold2, int to_beat, bool simd) const {
#ifdef SSS_HAVE_AVX2_KERNELS
    if (simd && HasAvx2()) return MoreBelowThanAvx2(m, threshold2, to_beat);
#endif
    const int n = static_cast<int>(north.size());
    int c = 0;
    for (int k = 0; k < n; ++k) {
      if (c + (n - k) <= to_beat) return false;
      c += Residual2(k, m) < threshold2 ? 1 : 0;
    }
    return c > to_beat;
  }
#ifdef SSS_HAVE_AVX2_KERNELS
  // Four samples at a time, the same operations (no FMA: the same roundings), the stop tested
  // every four (the answer is the same).
  [[gnu::target("avx2")]] bool MoreBelowThanAvx2(const GeoModel& m, double threshold2, int to_beat) const {
    const int n = static_cast<int>(north.size());
    const __m256d ox = _mm256_set1_pd(m.offset_m.x()), oy = _mm256_set1_pd(m.offset_m.y());
    const __m256d sx = _mm256_set1_pd(m.slope.x()), sy = _mm256_set1_pd(m.slope.y());
    const __m256d limit = _mm256_set1_pd(threshold2);
    int c = 0, k = 0;
    for (; k + 4 <= n; k += 4) {
      if (c + (n - k) <= to_beat) return false;
      const __m256d a = _mm256_loadu_pd(along_from_mean.data() + k);
      const __m256d dn = _mm256_sub_pd(_mm256_loadu_pd(north.data() + k), _mm256_add_pd(ox, _mm256_mul_pd(a, sx)));
      const __m256d de = _mm256_sub_pd(_mm256_loadu_pd(east.data() + k), _mm256_add_pd(oy, _mm256_mul_pd(a, sy)));
      const __m256d r2 = _mm256_add_pd(_mm256_mul_pd(dn, dn), _mm256_mul_pd(de, de));
      c += __builtin_popcount(static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(r2, limit, _CMP_LT_OQ))));
    }
    for (; k < n; ++k) {
      if (c + (n - k) <= to_beat) return false;
      c += Residual2(k, m) < threshold2 ? 1 : 0;
    }
    return c > to_beat;
  }
#endif
};

}  // namespace

SlidingFit SlidingCheck(const std::vector<TentativeMatch>& tentative, const SwathForMatching& src,
                           const SwathForMatching& dst, const MatchOptions& o, bool mirrored) {
  SlidingFit best;
  const int n = static_cast<int>(tentative.size());
  if (n < 2) return best;
  const SwathFeatures& s = *src.features;
  const SwathFeatures& d = *dst.features;
  const int dst_rows = static_cast<int>(dst.distance_m->size());
  std::vector<double> along(n), rows(n);
  std::vector<Eigen::Vector2d> delta(n);
  double mean_along = 0.0;
  for (int k = 0; k < n; ++k) {
    const cv::KeyPoint& ks = s.keypoints[tentative[k].from];
    const cv::KeyPoint& kd = d.keypoints[tentative[k].to];
    along[k] = (*src.distance_m)[PingOf(ks, *src.distance_m)];
    mean_along += along[k] / n;
    delta[k] = d.position_m[tentative[k].to] - s.position_m[tentative[k].from];
    const double target_row = mirrored ? dst_rows - 1 - kd.pt.y : kd.pt.y;
    rows[k] = target_row - ks.pt.y;
  }

  cv::RNG rng(o.seed);
  // Inlier: residual < threshold, tested on squares (no square root per match and hypothesis).
  const double threshold = o.sliding == SlidingModel::kRowOffset ? o.row_threshold : o.geo_threshold_m;
  const double threshold2 = threshold * threshold;
  // The geo model's samples by component, for the inlier test and its four-at-a-time count.
  GeoSamples samples;
  if (o.sliding == SlidingModel::kGeoOffset) {
    samples.along_from_mean.resize(n), samples.north.resize(n), samples.east.resize(n);
    for (int k = 0; k < n; ++k)
      samples.along_from_mean[k] = along[k] - mean_along, samples.north[k] = delta[k].x(), samples.east[k] = delta[k].y();
  }
  auto inlier = [&](int k, const SlidingFit& m) {
    if (o.sliding == SlidingModel::kRowOffset) return std::abs(rows[k] - m.row_offset) < threshold;
    return samples.Residual2(k, m.geo) < threshold2;
  };
  auto consensus = [&](SlidingFit& m) {
    m.inliers.clear();
    for (int k = 0; k < n; ++k)
      if (inlier(k, m)) m.inliers.push_back(k);
  };
  // A hypothesis is only counted; the inliers are listed for the ones that beat the best. The
  // count stops once even all the remaining matches could not beat `to_beat` (the answer, "not
  // more than to_beat", is the same).
  auto beats = [&](const SlidingFit& m, int to_beat) {
    if (o.sliding == SlidingModel::kGeoOffset) return samples.MoreBelowThan(m.geo, threshold2, to_beat, o.simd);
    int c = 0;
    for (int k = 0; k < n; ++k) {
      if (c + (n - k) <= to_beat) return false;
      c += inlier(k, m) ? 1 : 0;
    }
    return c > to_beat;
  };
  for (int it = 0; it < o.ransac_iterations; ++it) {
    const int i = rng.uniform(0, n);
    int j = rng.uniform(0, n - 1);
    if (j >= i) ++j;
    SlidingFit model;
    if (o.sliding == SlidingModel::kRowOffset)
      model.row_offset = 0.5 * (rows[i] + rows[j]);
    else
      model.geo = FitGeoModel({i, j}, along, delta, mean_along, o.min_slope_baseline_m);
    if (!beats(model, static_cast<int>(best.inliers.size()))) continue;
    consensus(model);
    best = std::move(model);
  }
  if (best.inliers.size() >= 2) {
    SlidingFit refit;
    if (o.sliding == SlidingModel::kRowOffset) {
      double sum = 0.0;
      for (int k : best.inliers) sum += rows[k];
      refit.row_offset = sum / static_cast<double>(best.inliers.size());
    } else {
      refit.geo = FitGeoModel(best.inliers, along, delta, mean_along, o.min_slope_baseline_m);
    }
    consensus(refit);
    if (refit.inliers.size() >= best.inliers.size()) best = std::move(refit);
  }
  if (o.sliding == SlidingModel::kRowOffset)
    best.geo = FitGeoModel(best.inliers, along, delta, mean_along, o.min_slope_baseline_m);
  return best;
}

std::string MatchOptions::Check() const {
  if (!(radius_m > 0.0)) return "radius_m: expected a number > 0";
  if (!(drift_fraction >= 0.0)) return "drift_fraction: expected a number >= 0";
  if (!(first_radius_max_m >= 0.0 && std::isfinite(first_radius_max_m)))
    return "first_radius_max_m: expected a number >= 0 (0 = no cap)";
  if (!(ratio > 0.0 && ratio <= 1.0)) return "ratio: expected a number in (0, 1]";
  if (!(max_descriptor_distance > 0.0)) return "max_descriptor_distance: expected a number > 0";
  if (!(row_threshold > 0.0)) return "row_threshold: expected a number > 0";
  if (!(geo_threshold_m > 0.0)) return "geo_threshold_m: expected a number > 0";
  if (coarse_max_rank < -1) return "coarse_max_rank: expected an integer >= -1";
  if (!(min_slope_baseline_m >= 0.0)) return "min_slope_baseline_m: expected a number >= 0";
  if (ransac_iterations < 1) return "ransac_iterations: expected an integer >= 1";
  if (!(guided_radius_m > 0.0)) return "guided_radius_m: expected a number > 0";
  if (!(guided_ratio > 0.0 && guided_ratio <= 1.0)) return "guided_ratio: expected a number in (0, 1]";
  if (min_inliers < 2) return "min_inliers: expected an integer >= 2";
  return "";
}

std::vector<std::vector<double>> DistanceAlongSurvey(const std::vector<Trajectory>& trajectories) {
  std::vector<std::vector<double>> out;
  double total = 0.0;
  const PingNav* previous = nullptr;
  for (const Trajectory& swath : trajectories) {
    std::vector<double> d;
    d.reserve(swath.size());
    for (const PingNav& ping : swath) {
      if (previous) total += (ping.position_m - previous->position_m).head<2>().norm();
      d.push_back(total);
      previous = &ping;
    }
    out.push_back(std::move(d));
  }
  return out;
}

PairMatches MatchSwathPair(const SwathForMatching& a, const SwathForMatching& b, const MatchOptions& o) {
  PairMatches result;
  result.swath_a = a.index;
  result.swath_b = b.index;
  const bool mirrored = std::abs(WrapAngle(a.heading_rad - b.heading_rad)) > std::numbers::pi / 2;
  const DirectionResult ab = MatchDirection(a, b, o, mirrored);
  const DirectionResult ba = MatchDirection(b, a, o, mirrored);
  result.tentative_ab = ab.tentative;
  result.tentative_ba = ba.tentative;
  result.inliers_ab = ab.coarse_inliers;
  result.inliers_ba = ba.coarse_inliers;
  result.guided_ab = ab.guided_inliers;
  result.guided_ba = ba.guided_inliers;

  // The two directions agree when their offsets are opposite (within the threshold): merge.
  // Otherwise keep the direction with more inliers.
  const bool both = !ab.matches.empty() && !ba.matches.empty();
  bool agree = false;
  if (both && o.sliding == SlidingModel::kRowOffset)
    agree = std::abs(ab.model.row_offset + ba.model.row_offset) < o.row_threshold;
  else if (both)
    agree = (ab.model.geo.offset_m + ba.model.geo.offset_m).norm() < o.geo_threshold_m;
  const bool use_ab = agree || ab.matches.size() >= ba.matches.size();
  const bool use_ba = agree || !use_ab;
  std::map<std::pair<int, int>, double> pairs;  // (keypoint a, keypoint b) -> distance
  if (use_ab)
    for (const TentativeMatch& t : ab.matches) pairs.emplace(std::make_pair(t.from, t.to), t.distance);
  if (use_ba)
    for (const TentativeMatch& t : ba.matches) pairs.emplace(std::make_pair(t.to, t.from), t.distance);
  if (static_cast<int>(pairs.size()) < o.min_inliers) return result;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (const auto& [key, distance] : pairs) {
    const cv::KeyPoint& ka = a.features->keypoints[key.first];
    const cv::KeyPoint& kb = b.features->keypoints[key.second];
    result.matches.push_back({key.first, key.second, ka.pt.y, ka.pt.x, kb.pt.y, kb.pt.x, distance});
    sum += b.features->position_m[key.second] - a.features->position_m[key.first];
  }
  result.offset_m = sum / static_cast<double>(pairs.size());
  return result;
}

}  // namespace sss::match
