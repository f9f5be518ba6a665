#pragma once
// Swath footprints on the seabed as polygons, and the overlap between every pair of swaths.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sss/image/georeference.h"

namespace sss::image {

struct FootprintOptions {
  double max_ground_range_m = 0.0;  // outer edge of the footprint, m; 0 = the ground axis' end
  int ping_step = 10;               // a polygon vertex every this many pings (plus the last)
  double raster_cell_m = 1.0;       // cell of the raster used to measure overlap areas, m
  // A pair overlaps when the shared area is at least this share of the smaller footprint.
  // The paper's reference used bounding-box IoU > 0.4; a polygon share is stricter and exact.
  double min_overlap_fraction = 0.05;

  std::string Check() const;
};

// Polygon (world north, east), m: the port outer edge forwards, then the starboard outer edge
// backwards, at ground range max_ground_range_m.
std::vector<Eigen::Vector2d> SwathFootprint(const SwathGeoreference& georeference,
                                            const FootprintOptions& options);

struct SwathOverlap {
  int swath_a = 0, swath_b = 0;  // swath_a < swath_b
  double area_m2 = 0.0;          // shared area
  double fraction = 0.0;         // area / smaller footprint's area
};

struct OverlapReport {
  std::vector<double> footprint_area_m2;  // per swath
  std::vector<SwathOverlap> pairs;        // every pair with non-zero overlap
  // The pairs with fraction >= options.min_overlap_fraction.
  std::vector<SwathOverlap> Overlapping(double min_overlap_fraction) const;
};

OverlapReport MeasureOverlaps(const std::vector<std::vector<Eigen::Vector2d>>& footprints,
                              const FootprintOptions& options);

}  // namespace sss::image
