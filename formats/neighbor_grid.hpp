#pragma once
// The points of one tick in a uniform grid, for the neighbours of every
// sample (formats/windows.cpp): a query looks at 3 x 3 cells instead of every
// vehicle, so a tick of N vehicles costs O(N) rather than O(N^2). The answer
// is exactly the brute-force one: the same distance test on the same numbers.
#include <cstdint>
#include <span>
#include <vector>

#include "predictor/types.hpp"

namespace trajfuse {

class NeighborGrid {
 public:
  // Cells are `radius` wide (radius > 0), so every point within `radius` of
  // a query lies in the 3 x 3 cells around it.
  void build(std::span<const Point2> points, double radius);
  // Appends to `out` (cleared first) the index of every point p with
  // (p - centre).norm() <= radius, ascending.
  void within(const Point2& centre, std::vector<int>& out) const;

 private:
  std::int64_t cell_of(double v) const;
  static std::uint64_t key(std::int64_t cx, std::int64_t cy);

  std::span<const Point2> points_;
  double radius_ = 0.0, cell_ = 1.0;
  std::vector<std::pair<std::uint64_t, int>> sorted_;  // (cell key, point index), by key then index
};

}  // namespace trajfuse
