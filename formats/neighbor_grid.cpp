#include "formats/neighbor_grid.hpp"

#include <algorithm>
#include <cmath>

namespace trajfuse {

std::int64_t NeighborGrid::cell_of(double v) const {
  // Clamped so that a far-off or huge coordinate cannot overflow the key;
  // clamping only merges cells, which the exact distance test then sorts out.
  const double c = std::isfinite(v) ? std::clamp(std::floor(v / cell_), -1e9, 1e9) : 0.0;
  return static_cast<std::int64_t>(c);
}

std::uint64_t NeighborGrid::key(std::int64_t cx, std::int64_t cy) {
  return (static_cast<std::uint64_t>(cx + (1LL << 31)) << 32) ^ static_cast<std::uint64_t>(cy + (1LL << 31));
}

void NeighborGrid::build(std::span<const Point2> points, double radius) {
  points_ = points;
  radius_ = radius;
  cell_ = radius > 0 && std::isfinite(radius) ? radius : 1.0;
  sorted_.clear();
  sorted_.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    sorted_.emplace_back(key(cell_of(points[i].x()), cell_of(points[i].y())), static_cast<int>(i));
  }
  std::sort(sorted_.begin(), sorted_.end());
}

void NeighborGrid::within(const Point2& centre, std::vector<int>& out) const {
  out.clear();
  if (!std::isfinite(radius_)) {
    // No useful grid for an unbounded radius: every point qualifies by the same test.
    for (std::size_t i = 0; i < points_.size(); ++i) {
      if ((points_[i] - centre).norm() <= radius_) out.push_back(static_cast<int>(i));
    }
    return;
  }
  const std::int64_t cx = cell_of(centre.x()), cy = cell_of(centre.y());
  for (std::int64_t dx = -1; dx <= 1; ++dx) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      const std::uint64_t k = key(cx + dx, cy + dy);
      auto it = std::lower_bound(sorted_.begin(), sorted_.end(), std::make_pair(k, -1));
      for (; it != sorted_.end() && it->first == k; ++it) {
        const auto i = static_cast<std::size_t>(it->second);
        if ((points_[i] - centre).norm() <= radius_) out.push_back(it->second);
      }
    }
  }
  std::sort(out.begin(), out.end());
}

}  // namespace trajfuse
