#include "sss/core/bathymetry.h"

#include <gtest/gtest.h>

namespace sss {
namespace {

BathymetryGrid PlaneGrid() {
  // depth = 20 + 0.1 * north - 0.05 * east on a 0.5 m grid starting at (10, -5).
  BathymetryGrid grid;
  grid.origin_north_m = 10.0;
  grid.origin_east_m = -5.0;
  grid.cell_size_m = 0.5;
  grid.depth_m.create(40, 30);
  for (int r = 0; r < grid.Rows(); ++r)
    for (int c = 0; c < grid.Cols(); ++c)
      grid.depth_m(r, c) = static_cast<float>(20.0 + 0.1 * (10.0 + 0.5 * r) - 0.05 * (-5.0 + 0.5 * c));
  return grid;
}

TEST(BathymetryTest, BilinearIsExactOnAPlane) {
  const BathymetryGrid grid = PlaneGrid();
  for (double n : {10.0, 11.3, 17.77, 29.5})
    for (double e : {-5.0, -2.2, 3.9, 9.5}) {
      EXPECT_NEAR(grid.DepthAt(n, e), 20.0 + 0.1 * n - 0.05 * e, 1e-5);
      const Eigen::Vector2d g = grid.GradientAt(n, e);
      EXPECT_NEAR(g.x(), 0.1, 1e-4);
      EXPECT_NEAR(g.y(), -0.05, 1e-4);
    }
}

TEST(BathymetryTest, ContainsAndClamp) {
  const BathymetryGrid grid = PlaneGrid();
  EXPECT_TRUE(grid.Contains(10.0, -5.0));
  EXPECT_FALSE(grid.Contains(9.9, 0.0));
  EXPECT_FALSE(grid.Contains(12.0, 10.0));
  EXPECT_NEAR(grid.DepthAt(0.0, -5.0), grid.DepthAt(10.0, -5.0), 1e-6);  // clamped to border
}

}  // namespace
}  // namespace sss
