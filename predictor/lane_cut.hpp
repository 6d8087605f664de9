#pragma once
// A stretch of a lane centreline resampled at a fixed spacing: the one piece
// of code that makes a sample's `map` points, used by the lane graph that cuts
// them (sim/lane_graph.cpp) and by the compact samples reader that recomputes
// them from the stored cut (predictor/sample_compact.cpp). Both must run the
// very same arithmetic so that the recomputed points are bit-identical.
#include <string>
#include <vector>

#include "predictor/types.hpp"

namespace trajfuse {

// Where a sample's map entry came from: the points cut_polyline makes from
// lane `lane` with these numbers. The compact samples format stores this
// instead of the points.
struct LaneCut {
  std::string lane;
  double from = 0.0;     // m along the lane's full centreline
  double to = 0.0;
  double spacing = 0.0;  // m between points
};

// Cumulative length at each shape point (0 at the first).
std::vector<double> arc_lengths(const std::vector<Point2>& shape);

// Points every `spacing` metres from arc length `from` to `to` along `shape`
// (both ends kept; a last step shorter than `spacing` ends exactly at `to`).
// `arc` is arc_lengths(shape); shape has at least 2 points.
std::vector<Point2> cut_polyline(const std::vector<Point2>& shape, const std::vector<double>& arc, double from,
                                 double to, double spacing);

}  // namespace trajfuse
