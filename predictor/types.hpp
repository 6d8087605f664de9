#pragma once
// Value types shared by every component. Trajectories have a fixed capacity so
// that the candidate generator and fusion never allocate per call.
#include <Eigen/Core>
#include <span>

namespace trajfuse {

// Largest history length and horizon supported without heap allocation.
inline constexpr int kMaxSteps = 32;

using Point2 = Eigen::Vector2d;

// Time-major rows (x_t, y_t); row-major so that data() is x1,y1,x2,y2,...,
// the flattening of method.md section 6.
using Trajectory = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor, kMaxSteps, 2>;

// A history: positions oldest first, the last one is "now".
using HistoryView = std::span<const Point2>;

}  // namespace trajfuse
