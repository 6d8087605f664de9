#include "sim/lane_graph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <tuple>

namespace trajfuse::sim {

LaneGraph::LaneGraph(const std::vector<LaneInfo>& lanes, const MapConfig& config) : config_(config) {
  lanes_.reserve(lanes.size());
  for (const auto& info : lanes) {
    index_.emplace(info.id, static_cast<int>(lanes_.size()));
    Lane l;
    l.id = info.id;
    l.shape = info.shape;
    l.arc.push_back(0.0);
    for (std::size_t i = 1; i < l.shape.size(); ++i) {
      l.arc.push_back(l.arc.back() + (l.shape[i] - l.shape[i - 1]).norm());
    }
    lanes_.push_back(std::move(l));
  }
  std::map<std::string, std::vector<int>> by_edge;
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    for (const auto& s : lanes[i].successors) {
      const auto it = index_.find(s);
      if (it != index_.end()) lanes_[i].next.push_back(it->second);
    }
    if (!lanes[i].internal) by_edge[lanes[i].edge].push_back(static_cast<int>(i));
  }
  for (const auto& [edge, members] : by_edge) {
    for (int m : members) {
      for (int o : members) {
        if (o != m) lanes_[static_cast<std::size_t>(m)].siblings.push_back(o);
      }
    }
  }
}

double LaneGraph::project(const Lane& lane, const Point2& p) const {
  double best_d = std::numeric_limits<double>::infinity(), best_s = 0.0;
  for (std::size_t i = 1; i < lane.shape.size(); ++i) {
    const Point2 a = lane.shape[i - 1], d = lane.shape[i] - a;
    const double len2 = d.squaredNorm();
    const double u = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    const double dist = (a + u * d - p).norm();
    if (dist < best_d) {
      best_d = dist;
      best_s = lane.arc[i - 1] + u * (lane.arc[i] - lane.arc[i - 1]);
    }
  }
  return best_s;
}

std::vector<Point2> LaneGraph::resample(const Lane& lane, double from, double to) const {
  std::vector<Point2> pts;
  auto at = [&](double s) {
    auto it = std::upper_bound(lane.arc.begin(), lane.arc.end(), s);
    std::size_t i = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - lane.arc.begin(), 1,
                                                                        static_cast<std::ptrdiff_t>(lane.arc.size()) - 1));
    const double seg = lane.arc[i] - lane.arc[i - 1];
    const double u = seg > 0 ? std::clamp((s - lane.arc[i - 1]) / seg, 0.0, 1.0) : 0.0;
    return Point2(lane.shape[i - 1] + u * (lane.shape[i] - lane.shape[i - 1]));
  };
  const int n = std::max(1, static_cast<int>(std::ceil((to - from) / config_.point_spacing - 1e-9)));
  for (int k = 0; k <= n; ++k) pts.push_back(at(k == n ? to : from + k * config_.point_spacing));
  return pts;
}

std::vector<LaneCenterline> LaneGraph::lanes_ahead(const TrackPoint& now) const {
  const auto it = index_.find(now.lane);
  if (it == index_.end() || config_.range <= 0) return {};
  const Point2 p(now.x, now.y);

  // Dijkstra over lanes: `entry` is the distance driven from the vehicle to
  // the lane's start (negative for lanes the vehicle is already alongside).
  const std::size_t n = lanes_.size();
  std::vector<double> entry(n, std::numeric_limits<double>::infinity());
  std::vector<double> start(n, 0.0);  // where along the lane the covered stretch begins
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  auto reach = [&](int lane, double e, double from) {
    const auto i = static_cast<std::size_t>(lane);
    if (e < entry[i]) {
      entry[i] = e;
      start[i] = from;
      queue.emplace(e, lane);
    }
  };
  const Lane& own = lanes_[static_cast<std::size_t>(it->second)];
  const double s_own = project(own, p);
  reach(it->second, -s_own, s_own);
  for (int sib : own.siblings) {
    const double s = project(lanes_[static_cast<std::size_t>(sib)], p);
    reach(sib, -s, s);
  }
  std::vector<bool> done(n, false);
  std::vector<int> order;
  while (!queue.empty()) {
    const auto [e, lane] = queue.top();
    queue.pop();
    const auto i = static_cast<std::size_t>(lane);
    if (done[i] || e > entry[i]) continue;
    done[i] = true;
    order.push_back(lane);
    const double end = entry[i] + lanes_[i].arc.back();
    if (end >= config_.range) continue;
    for (int nx : lanes_[i].next) reach(nx, end, 0.0);
  }

  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
    return std::tie(entry[ia], lanes_[ia].id) < std::tie(entry[ib], lanes_[ib].id);
  });
  std::vector<LaneCenterline> out;
  for (int lane : order) {
    const auto i = static_cast<std::size_t>(lane);
    const Lane& l = lanes_[i];
    const double from = start[i];
    const double to = std::min(l.arc.back(), config_.range - entry[i]);
    if (to - from <= 1e-6 || l.shape.size() < 2) continue;
    out.push_back({l.id, resample(l, from, to)});
  }
  return out;
}

}  // namespace trajfuse::sim
