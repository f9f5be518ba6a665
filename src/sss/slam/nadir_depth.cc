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
  const double fr = (point_m.x() - north_min_m_) / cell_m_, fc = (point_m.y() - east_min_m_) / cell_m_;
  const double reach = max_distance_m / cell_m_ + 1.0;  // cells, from the query's cell
  if (fr < -reach || fc < -reach || fr > rows_ + reach || fc > cols_ + reach) return std::nullopt;
  const long r0 = static_cast<long>(std::floor(fr)), c0 = static_cast<long>(std::floor(fc));
  std::optional<NadirDepth> best;
  // Square rings around the query's cell. A cell's mean nadir lies inside it, so every nadir in
  // ring k is at least (k - 1) cells away: stop once that exceeds the best distance found.
  const long rings = static_cast<long>(std::ceil(reach));
  for (long k = 0; k <= rings; ++k) {
    if (best && (k - 1) * cell_m_ > best->distance_m) break;
    for (long r = r0 - k; r <= r0 + k; ++r)
      for (long c = c0 - k; c <= c0 + k; c += (r == r0 - k || r == r0 + k || k == 0) ? 1 : 2 * k) {  // the ring only
        const Cell* cell = At(r, c);
        if (!cell) continue;
        const double d = std::hypot(cell->north_m - point_m.x(), cell->east_m - point_m.y());
        if (d <= max_distance_m && (!best || d < best->distance_m)) best = NadirDepth{cell->depth_m, d};
      }
  }
  return best;
}

}  // namespace sss::slam
