#include "sss/image/footprint.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace sss::image {

std::string FootprintOptions::Check() const {
  if (!(max_ground_range_m >= 0.0)) return "max_ground_range_m: expected a number >= 0";
  if (ping_step < 1) return "ping_step: expected an integer >= 1";
  if (!(raster_cell_m > 0.0)) return "raster_cell_m: expected a number > 0";
  if (!(min_overlap_fraction >= 0.0 && min_overlap_fraction <= 1.0))
    return "min_overlap_fraction: expected a number in [0, 1]";
  return "";
}

std::vector<Eigen::Vector2d> SwathFootprint(const SwathGeoreference& geo, const FootprintOptions& o) {
  const double range = o.max_ground_range_m > 0.0
                           ? o.max_ground_range_m
                           : geo.ground_axis().bins_per_side * geo.ground_axis().bin_size_m;
  std::vector<int> pings;
  for (int p = 0; p < geo.NumPings(); p += o.ping_step) pings.push_back(p);
  if (geo.NumPings() > 0 && pings.back() != geo.NumPings() - 1) pings.push_back(geo.NumPings() - 1);
  std::vector<Eigen::Vector2d> polygon;
  for (int p : pings) polygon.push_back(geo.SampleGround(p, Side::kPort, range).point_world_m.head<2>());
  for (auto it = pings.rbegin(); it != pings.rend(); ++it)
    polygon.push_back(geo.SampleGround(*it, Side::kStarboard, range).point_world_m.head<2>());
  return polygon;
}

std::vector<SwathOverlap> OverlapReport::Overlapping(double min_overlap_fraction) const {
  std::vector<SwathOverlap> out;
  for (const SwathOverlap& p : pairs)
    if (p.fraction >= min_overlap_fraction) out.push_back(p);
  return out;
}

OverlapReport MeasureOverlaps(const std::vector<std::vector<Eigen::Vector2d>>& footprints,
                              const FootprintOptions& o) {
  OverlapReport report;
  if (footprints.empty()) return report;
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const auto& polygon : footprints)
    for (const Eigen::Vector2d& v : polygon) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const int rows = static_cast<int>(std::ceil((hi.x() - lo.x()) / o.raster_cell_m)) + 2;
  const int cols = static_cast<int>(std::ceil((hi.y() - lo.y()) / o.raster_cell_m)) + 2;
  // Turns make footprints self-overlap; filling with the non-zero rule covers them once.
  std::vector<cv::Mat1b> rasters;
  for (const auto& polygon : footprints) {
    std::vector<cv::Point> points;
    for (const Eigen::Vector2d& v : polygon)
      points.emplace_back(static_cast<int>(std::lround((v.y() - lo.y()) / o.raster_cell_m)),
                          static_cast<int>(std::lround((v.x() - lo.x()) / o.raster_cell_m)));
    cv::Mat1b raster(rows, cols, uchar{0});
    std::vector<std::vector<cv::Point>> contours{points};
    cv::drawContours(raster, contours, 0, cv::Scalar(1), cv::FILLED);
    report.footprint_area_m2.push_back(cv::countNonZero(raster) * o.raster_cell_m * o.raster_cell_m);
    rasters.push_back(raster);
  }
  for (size_t a = 0; a < rasters.size(); ++a)
    for (size_t b = a + 1; b < rasters.size(); ++b) {
      const double area = cv::countNonZero(rasters[a] & rasters[b]) * o.raster_cell_m * o.raster_cell_m;
      if (area <= 0.0) continue;
      const double smaller = std::min(report.footprint_area_m2[a], report.footprint_area_m2[b]);
      report.pairs.push_back({static_cast<int>(a), static_cast<int>(b), area, smaller > 0 ? area / smaller : 0.0});
    }
  return report;
}

}  // namespace sss::image
