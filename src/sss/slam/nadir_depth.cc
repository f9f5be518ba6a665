#include "sss/slam/nadir_depth.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sss::slam {
namespace {

constexpr double kMaxCells = 4e6;  // 128 MB of cells at most (a 10 x 10 km survey at 5 m)

bool Usable(const PingNav& p) {
  return p.position_m.allFinite() && std::isfinite(p.altitude_m) && p.altitude_m > 0.0;
}

}  // namespace

NadirDepthMap::NadirDepthMap(const std::vector<Trajectory>& navigation, double cell_m) : cell_m_(cell_m) {
  double n0 = std::numeric_limits<double>::infinity(), e0 = n0, n1 = -n0, e1 = -n0;
  for (const Trajectory& t : navigation)
    for (const PingNav& p : t)
      if (Usable(p)) {
        n0 = std::min(n0, p.position_m.x()), n1 = std::max(n1, p.position_m.x());
        e0 = std::min(e0, p.position_m.y()), e1 = std::max(e1, p.position_m.y());
      }
  if (!(n0 <= n1) || !(cell_m_ > 0.0)) return;
  // A survey spread over an absurd extent (a navigation outlier) gets coarser cells, not a grid
  // that does not fit in memory.
  cell_m_ = std::max(cell_m_, std::sqrt((n1 - n0 + cell_m_) * (e1 - e0 + cell_m_) / kMaxCells));
  north_min_m_ = n0, east_min_m_ = e0;
  rows_ = static_cast<long>(std::floor((n1 - n0) / cell_m_)) + 1;
  cols_ = static_cast<long>(std::floor((e1 - e0) / cell_m_)) + 1;
  cells_.assign(static_cast<size_t>(rows_ * cols_), Cell{});
  for (const Trajectory& t : navigation)
    for (const PingNav& p : t) {
      if (!Usable(p)) continue;
      const long r = std::min(rows_ - 1, static_cast<long>((p.position_m.x() - n0) / cell_m_));
      const long c = std::min(cols_ - 1, static_cast<long>((p.position_m.y() - e0) / cell_m_));
      Cell& cell = cells_[static_cast<size_t>(r * cols_ + c)];
      cell.north_m += p.position_m.x(), cell.east_m += p.position_m.y();
      cell.depth_m += p.position_m.z() + p.altitude_m;
      ++cell.pings;
    }
  for (Cell& cell : cells_)
    if (cell.pings > 0) cell.north_m /= cell.pings, cell.east_m /= cell.pings, cell.depth_m /= cell.pings;
}

const NadirDepthMap::Cell* NadirDepthMap::At(long row, long col) const {
  if (row < 0 || col < 0 || row >= rows_ || col >= cols_) return nullptr;
  const Cell& cell = cells_[static_cast<size_t>(row * cols_ + col)];
  return cell.pings > 0 ? &cell : nullptr;
}

std::optional<NadirDepth> NadirDepthMap::Nearest(const Eigen::Vector2d& point_m, double max_distance_m) const {
  if (cells_.empty() || !point_m.allFinite() || !(max_distance_m >= 0.0)) return std::nullopt;
  // Nothing within reach when the grid itself is further away.
  const double north_max_m = north_min_m_ + rows_ * cell_m_, east_max_m = east_min_m_ + cols_ * cell_m_;
  const double dn = std::max({0.0, north_min_m_ - point_m.x(), point_m.x() - north_max_m});
  const double de = std::max({0.0, east_min_m_ - point_m.y(), point_m.y() - east_max_m});
  if (std::hypot(dn, de) > max_distance_m) return std::nullopt;
  const long r0 = static_cast<long>(std::floor((point_m.x() - north_min_m_) / cell_m_));
  const long c0 = static_cast<long>(std::floor((point_m.y() - east_min_m_) / cell_m_));
  // Square rings around the query's cell, out to the reach or the far side of the grid. A cell's
  // mean nadir lies inside it, so every nadir in ring k is at least (k - 1) cells away: stop once
  // that exceeds the best distance found.
  const long to_far_side = std::max({r0, rows_ - 1 - r0, c0, cols_ - 1 - c0}) + 1;
  const long rings = std::min(to_far_side, static_cast<long>(std::ceil(max_distance_m / cell_m_)) + 1);
  std::optional<NadirDepth> best;
  auto consider = [&](long r, long c) {
    const Cell* cell = At(r, c);
    if (!cell) return;
    const double d = std::hypot(cell->north_m - point_m.x(), cell->east_m - point_m.y());
    if (d <= max_distance_m && (!best || d < best->distance_m)) best = NadirDepth{cell->depth_m, d};
  };
  const long outside = std::max({0L, -r0, r0 - (rows_ - 1), -c0, c0 - (cols_ - 1)});  // rings before miss the grid
  for (long k = outside; k <= rings; ++k) {
    if (best && (k - 1) * cell_m_ > best->distance_m) break;
    const long r_lo = std::max(0L, r0 - k), r_hi = std::min(rows_ - 1, r0 + k);
    const long c_lo = std::max(0L, c0 - k), c_hi = std::min(cols_ - 1, c0 + k);
    for (long r = r_lo; r <= r_hi; ++r) {
      if (r == r0 - k || r == r0 + k) {  // the ring's top and bottom rows, whole
        for (long c = c_lo; c <= c_hi; ++c) consider(r, c);
      } else {  // its two sides
        if (c0 - k >= 0) consider(r, c0 - k);
        if (k > 0 && c0 + k < cols_) consider(r, c0 + k);
      }
    }
  }
  return best;
}

}  // namespace sss::slam
