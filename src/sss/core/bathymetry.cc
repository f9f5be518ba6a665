#include "sss/core/bathymetry.h"

#include <algorithm>
#include <cmath>

namespace sss {
namespace {

struct Cell {
  int r0, c0;
  double fr, fc;  // fractions in [0, 1] towards r0 + 1, c0 + 1
};

Cell Locate(const BathymetryGrid& g, double north_m, double east_m) {
  const double r = std::clamp((north_m - g.origin_north_m) / g.cell_size_m, 0.0, g.Rows() - 1.0);
  const double c = std::clamp((east_m - g.origin_east_m) / g.cell_size_m, 0.0, g.Cols() - 1.0);
  Cell cell{std::min(static_cast<int>(r), std::max(g.Rows() - 2, 0)),
            std::min(static_cast<int>(c), std::max(g.Cols() - 2, 0)), 0.0, 0.0};
  cell.fr = r - cell.r0;
  cell.fc = c - cell.c0;
  return cell;
}

}  // namespace

bool BathymetryGrid::Contains(double north_m, double east_m) const {
  if (Empty()) return false;
  const double r = (north_m - origin_north_m) / cell_size_m;
  const double c = (east_m - origin_east_m) / cell_size_m;
  return r >= 0.0 && c >= 0.0 && r <= Rows() - 1.0 && c <= Cols() - 1.0;
}

double BathymetryGrid::DepthAt(double north_m, double east_m) const {
  const Cell k = Locate(*this, north_m, east_m);
  const int r1 = std::min(k.r0 + 1, Rows() - 1);
  const int c1 = std::min(k.c0 + 1, Cols() - 1);
  const double top = (1.0 - k.fc) * depth_m(k.r0, k.c0) + k.fc * depth_m(k.r0, c1);
  const double bottom = (1.0 - k.fc) * depth_m(r1, k.c0) + k.fc * depth_m(r1, c1);
  return (1.0 - k.fr) * top + k.fr * bottom;
}

Eigen::Vector2d BathymetryGrid::GradientAt(double north_m, double east_m) const {
  const Cell k = Locate(*this, north_m, east_m);
  const int r1 = std::min(k.r0 + 1, Rows() - 1);
  const int c1 = std::min(k.c0 + 1, Cols() - 1);
  const double d00 = depth_m(k.r0, k.c0), d01 = depth_m(k.r0, c1);
  const double d10 = depth_m(r1, k.c0), d11 = depth_m(r1, c1);
  const double d_dr = (1.0 - k.fc) * (d10 - d00) + k.fc * (d11 - d01);
  const double d_dc = (1.0 - k.fr) * (d01 - d00) + k.fr * (d11 - d10);
  return {d_dr / cell_size_m, d_dc / cell_size_m};
}

}  // namespace sss
