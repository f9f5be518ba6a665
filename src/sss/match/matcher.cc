#include "sss/match/matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include <opencv2/core.hpp>

#include "sss/core/pose.h"

namespace sss::match {
namespace {

// Buckets of keypoint indices on a square grid of geo positions.
class GeoIndex {
 public:
  GeoIndex(const std::vector<Eigen::Vector2d>& positions, double cell_m) : positions_(positions), cell_(cell_m) {
    for (size_t i = 0; i < positions.size(); ++i) buckets_[Key(positions[i])].push_back(static_cast<int>(i));
  }
  template <class F>
  void ForEachWithin(const Eigen::Vector2d& p, double radius, F&& f) const {
    const int reach = static_cast<int>(std::ceil(radius / cell_));
    const auto [i0, j0] = Cell(p);
    for (int di = -reach; di <= reach; ++di)
      for (int dj = -reach; dj <= reach; ++dj) {
        auto it = buckets_.find(Pack(i0 + di, j0 + dj));
        if (it == buckets_.end()) continue;
        for (int k : it->second)
          if ((positions_[k] - p).squaredNorm() <= radius * radius) f(k);
      }
  }

 private:
  std::pair<int, int> Cell(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::floor(p.x() / cell_)), static_cast<int>(std::floor(p.y() / cell_))};
  }
  static int64_t Pack(int i, int j) { return (static_cast<int64_t>(i) << 32) ^ static_cast<uint32_t>(j); }
  int64_t Key(const Eigen::Vector2d& p) const {
    const auto [i, j] = Cell(p);
    return Pack(i, j);
  }
  const std::vector<Eigen::Vector2d>& positions_;
  double cell_;
  std::unordered_map<int64_t, std::vector<int>> buckets_;
};

double DescriptorDistance(const cv::Mat& a, int i, const cv::Mat& b, int j, bool binary) {
  return cv::norm(a.row(i), b.row(j), binary ? cv::NORM_HAMMING : cv::NORM_L2);
}

struct Tentative {
  int from, to;  // keypoint indices in the source and target swath
  double distance;
};

// Near-neighbour search with the descriptor tests, source -> target.
std::vector<Tentative> NearNeighbourMatches(const SwathForMatching& src, const SwathForMatching& dst,
                                            const MatchOptions& o) {
  const SwathFeatures& s = *src.features;
  const SwathFeatures& d = *dst.features;
  std::vector<Tentative> out;
  if (s.keypoints.empty() || d.keypoints.empty()) return out;
  // Largest radius any pair of pings can need, for the index cell.
  const double dst_lo = dst.distance_m->front(), dst_hi = dst.distance_m->back();
  auto radius_for = [&](double travelled) {
    return o.search == SearchRadius::kFixed ? o.radius_m : o.radius_m + o.drift_fraction * travelled;
  };
  const GeoIndex index(d.position_m, std::max(o.radius_m, 4.0));
  for (size_t i = 0; i < s.keypoints.size(); ++i) {
    const int ping = std::clamp(static_cast<int>(std::lround(s.keypoints[i].pt.y)), 0,
                                static_cast<int>(src.distance_m->size()) - 1);
    const double at = (*src.distance_m)[ping];
    // The farthest target ping of the pair bounds the travelled distance from above.
    const double travelled = std::max(std::abs(at - dst_lo), std::abs(at - dst_hi));
    double best = std::numeric_limits<double>::infinity(), second = best;
    int best_index = -1, candidates = 0;
    index.ForEachWithin(s.position_m[i], radius_for(travelled), [&](int j) {
      // The exact travelled distance between these two pings.
      if (o.search == SearchRadius::kDeadReckoningUncertainty) {
        const int pj = std::clamp(static_cast<int>(std::lround(d.keypoints[j].pt.y)), 0,
                                  static_cast<int>(dst.distance_m->size()) - 1);
        const double r = radius_for(std::abs(at - (*dst.distance_m)[pj]));
        if ((d.position_m[j] - s.position_m[i]).squaredNorm() > r * r) return;
      }
      ++candidates;
      const double dist = DescriptorDistance(s.descriptors, static_cast<int>(i), d.descriptors, j, s.binary);
      if (dist < best) {
        second = best;
        best = dist;
        best_index = j;
      } else if (dist < second) {
        second = dist;
      }
    });
    if (best_index < 0 || best > o.max_descriptor_distance) continue;
    if (candidates > 1 && best > o.ratio * second) continue;
    out.push_back({static_cast<int>(i), best_index, best});
  }
  return out;
}

struct SlidingResult {
  std::vector<int> inliers;  // indices into the tentative list
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();  // kGeoOffset: model at the mean source distance
  Eigen::Vector2d slope = Eigen::Vector2d::Zero();     // kGeoOffset: d offset / d distance
  double row_offset = 0.0;                             // kRowOffset
};

// RANSAC on the sliding model. Deterministic for a seed.
SlidingResult SlidingCheck(const std::vector<Tentative>& tentative, const SwathForMatching& src,
                           const SwathForMatching& dst, const MatchOptions& o, bool mirrored) {
  SlidingResult best;
  const int n = static_cast<int>(tentative.size());
  if (n < 2) return best;
  const SwathFeatures& s = *src.features;
  const SwathFeatures& d = *dst.features;
  const int dst_rows = static_cast<int>(dst.distance_m->size());
  std::vector<double> along(n), rows(n);
  std::vector<Eigen::Vector2d> delta(n);
  for (int k = 0; k < n; ++k) {
    const cv::KeyPoint& ks = s.keypoints[tentative[k].from];
    const cv::KeyPoint& kd = d.keypoints[tentative[k].to];
    const int ping = std::clamp(static_cast<int>(std::lround(ks.pt.y)), 0, static_cast<int>(src.distance_m->size()) - 1);
    along[k] = (*src.distance_m)[ping];
    delta[k] = d.position_m[tentative[k].to] - s.position_m[tentative[k].from];
    const double target_row = mirrored ? dst_rows - 1 - kd.pt.y : kd.pt.y;
    rows[k] = target_row - ks.pt.y;
  }
  double mean_along = 0.0;
  for (double a : along) mean_along += a / n;

  cv::RNG rng(o.seed);
  auto residual = [&](int k, const SlidingResult& m) {
    if (o.sliding == SlidingModel::kRowOffset) return std::abs(rows[k] - m.row_offset);
    return (delta[k] - (m.offset_m + (along[k] - mean_along) * m.slope)).norm();
  };
  const double threshold = o.sliding == SlidingModel::kRowOffset ? o.row_threshold : o.geo_threshold_m;
  for (int it = 0; it < o.ransac_iterations; ++it) {
    const int i = rng.uniform(0, n);
    int j = rng.uniform(0, n - 1);
    if (j >= i) ++j;
    SlidingResult model;
    if (o.sliding == SlidingModel::kRowOffset) {
      model.row_offset = 0.5 * (rows[i] + rows[j]);
    } else if (std::abs(along[i] - along[j]) > 20.0) {
      model.slope = (delta[j] - delta[i]) / (along[j] - along[i]);
      model.offset_m = delta[i] + (mean_along - along[i]) * model.slope;
    } else {
      model.offset_m = 0.5 * (delta[i] + delta[j]);
    }
    for (int k = 0; k < n; ++k)
      if (residual(k, model) < threshold) model.inliers.push_back(k);
    if (model.inliers.size() > best.inliers.size()) best = std::move(model);
  }
  // Refit on the inliers (least squares) and take the final consensus.
  if (best.inliers.size() >= 2) {
    SlidingResult refit = best;
    refit.inliers.clear();
    if (o.sliding == SlidingModel::kRowOffset) {
      double sum = 0.0;
      for (int k : best.inliers) sum += rows[k];
      refit.row_offset = sum / best.inliers.size();
    } else {
      Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
      Eigen::Matrix<double, 2, 2> rhs = Eigen::Matrix2d::Zero();  // columns: north, east
      for (int k : best.inliers) {
        const Eigen::Vector2d basis(1.0, along[k] - mean_along);
        normal += basis * basis.transpose();
        rhs += basis * delta[k].transpose();
      }
      if (std::abs(normal.determinant()) > 1e-9) {
        const Eigen::Matrix2d coeffs = normal.ldlt().solve(rhs);
        refit.offset_m = coeffs.row(0).transpose();
        refit.slope = coeffs.row(1).transpose();
      }
    }
    for (int k = 0; k < n; ++k)
      if (residual(k, refit) < threshold) refit.inliers.push_back(k);
    if (refit.inliers.size() >= best.inliers.size()) best = std::move(refit);
  }
  return best;
}

}  // namespace

std::string MatchOptions::Check() const {
  if (!(radius_m > 0.0)) return "radius_m: expected a number > 0";
  if (!(drift_fraction >= 0.0)) return "drift_fraction: expected a number >= 0";
  if (!(ratio > 0.0 && ratio <= 1.0)) return "ratio: expected a number in (0, 1]";
  if (!(max_descriptor_distance > 0.0)) return "max_descriptor_distance: expected a number > 0";
  if (!(row_threshold > 0.0)) return "row_threshold: expected a number > 0";
  if (!(geo_threshold_m > 0.0)) return "geo_threshold_m: expected a number > 0";
  if (ransac_iterations < 1) return "ransac_iterations: expected an integer >= 1";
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
  const bool mirrored = std::abs(WrapAngle(a.heading_rad - b.heading_rad)) > M_PI / 2;
  const std::vector<Tentative> ab = NearNeighbourMatches(a, b, o);
  const std::vector<Tentative> ba = NearNeighbourMatches(b, a, o);
  result.tentative_ab = static_cast<int>(ab.size());
  result.tentative_ba = static_cast<int>(ba.size());
  const SlidingResult sab = SlidingCheck(ab, a, b, o, mirrored);
  const SlidingResult sba = SlidingCheck(ba, b, a, o, mirrored);
  result.inliers_ab = static_cast<int>(sab.inliers.size());
  result.inliers_ba = static_cast<int>(sba.inliers.size());

  // The two directions agree when their offsets are opposite (within the threshold): merge.
  bool agree = false;
  if (o.sliding == SlidingModel::kRowOffset)
    agree = std::abs(sab.row_offset + sba.row_offset) < o.row_threshold;
  else
    agree = (sab.offset_m + sba.offset_m).norm() < o.geo_threshold_m;
  std::map<std::pair<int, int>, double> pairs;  // (keypoint a, keypoint b) -> distance
  const bool use_ab = agree || sab.inliers.size() >= sba.inliers.size();
  const bool use_ba = agree || !use_ab;
  if (use_ab)
    for (int k : sab.inliers) pairs.emplace(std::make_pair(ab[k].from, ab[k].to), ab[k].distance);
  if (use_ba)
    for (int k : sba.inliers) pairs.emplace(std::make_pair(ba[k].to, ba[k].from), ba[k].distance);
  if (static_cast<int>(pairs.size()) < o.min_inliers) return result;
  for (const auto& [key, distance] : pairs) {
    const cv::KeyPoint& ka = a.features->keypoints[key.first];
    const cv::KeyPoint& kb = b.features->keypoints[key.second];
    result.matches.push_back({key.first, key.second, ka.pt.y, ka.pt.x, kb.pt.y, kb.pt.x, distance});
  }
  return result;
}

}  // namespace sss::match
