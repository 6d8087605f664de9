#include "predictor/lane_cut.hpp"

#include <algorithm>
#include <cmath>

namespace trajfuse {

std::vector<double> arc_lengths(const std::vector<Point2>& shape) {
  std::vector<double> arc;
  arc.reserve(shape.size());
  arc.push_back(0.0);
  for (std::size_t i = 1; i < shape.size(); ++i) arc.push_back(arc.back() + (shape[i] - shape[i - 1]).norm());
  return arc;
}

std::vector<Point2> cut_polyline(const std::vector<Point2>& shape, const std::vector<double>& arc, double from,
                                 double to, double spacing) {
  std::vector<Point2> pts;
  auto at = [&](double s) {
    auto it = std::upper_bound(arc.begin(), arc.end(), s);
    std::size_t i = static_cast<std::size_t>(
        std::clamp<std::ptrdiff_t>(it - arc.begin(), 1, static_cast<std::ptrdiff_t>(arc.size()) - 1));
    const double seg = arc[i] - arc[i - 1];
    const double u = seg > 0 ? std::clamp((s - arc[i - 1]) / seg, 0.0, 1.0) : 0.0;
    return Point2(shape[i - 1] + u * (shape[i] - shape[i - 1]));
  };
  const int n = std::max(1, static_cast<int>(std::ceil((to - from) / spacing - 1e-9)));
  pts.reserve(static_cast<std::size_t>(n) + 1);
  for (int k = 0; k <= n; ++k) pts.push_back(at(k == n ? to : from + k * spacing));
  return pts;
}

}  // namespace trajfuse
