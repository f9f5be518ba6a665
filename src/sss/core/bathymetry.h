#pragma once
// A regular seabed depth grid in the world frame (NED).

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace sss {

// Cell (row, col) has its centre at north = origin_north_m + row * cell_size_m and
// east = origin_east_m + col * cell_size_m; its value is the seabed depth (world z, positive
// down), m. Rows therefore run northwards (row 0 is the southern edge).
struct BathymetryGrid {
  double origin_north_m = 0.0;  // north of the centre of cell (0, 0), m
  double origin_east_m = 0.0;   // east of the centre of cell (0, 0), m
  double cell_size_m = 0.5;     // cell edge, m
  cv::Mat_<float> depth_m;      // seabed depth per cell, m (positive down)

  bool Empty() const { return depth_m.empty(); }
  int Rows() const { return depth_m.rows; }
  int Cols() const { return depth_m.cols; }
  // True when (north, east) lies inside the grid's cell centres.
  bool Contains(double north_m, double east_m) const;
  // Bilinear depth, m; positions outside the grid take the nearest border value.
  double DepthAt(double north_m, double east_m) const;
  // (d depth / d north, d depth / d east) of the bilinear surface, dimensionless.
  Eigen::Vector2d GradientAt(double north_m, double east_m) const;
};

}  // namespace sss
