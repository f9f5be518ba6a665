#pragma once
// The simulated seabed: a depth grid (the bathymetry) and an acoustic reflectivity map on the
// same cells, with the discrete objects placed on it.

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "sss/core/bathymetry.h"
#include "sss/sim/options.h"

namespace sss::sim {

// Axis-aligned world rectangle (NED), m.
struct Extent {
  double north_min_m = 0.0, north_max_m = 0.0;
  double east_min_m = 0.0, east_max_m = 0.0;
};

struct Seabed {
  BathymetryGrid bathymetry;    // depth (positive down) per cell
  cv::Mat_<float> reflectivity;  // backscatter strength per cell, 1 = mean sediment
  int trawl_marks = 0;
  int boulders = 0;
  int debris = 0;

  double ReflectivityAt(double north_m, double east_m) const;  // bilinear, border-clamped
};

// Generates the seabed over `extent` from `options`, deterministic in `seed`.
Seabed GenerateSeabed(const SeabedOptions& options, const Extent& extent, uint64_t seed,
                      int threads = 0);

// A flat seabed of uniform reflectivity (geometry tests and calibration).
Seabed FlatSeabed(const Extent& extent, double cell_size_m, double depth_m,
                  double reflectivity = 1.0);

// Raises a rectangular box (vertical walls, flat top) of `height_m` on `seabed`, centred at
// (north, east), `length_m` along north and `width_m` along east; its top has `reflectivity`.
void AddBox(Seabed& seabed, double north_m, double east_m, double length_m, double width_m,
            double height_m, double reflectivity);

}  // namespace sss::sim
