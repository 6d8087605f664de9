#include "sim/lane_graph.hpp"

#include "predictor/lane_cut.hpp"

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
    l.arc = arc_lengths(l.shape);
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

std::vector<LaneCenterline> LaneGraph::lanes_ahead(const TrackPoint& now) const { return lanes_ahead(now, nullptr); }

std::vector<LaneCenterline> LaneGraph::lanes_ahead(const TrackPoint& now, std::vector<LaneCut>* cuts) const {
  if (cuts != nullptr) cuts->clear();
  const auto it = index_.find(now.lane);
  if (it == index_.end() || config_.range <= 0) return {};
  const Point2 p(now.x, now.y);

  // Dijkstra over lanes: `entry` is the distance driven from the vehicle to
  // the lane's start (negative for lanes the vehicle is already alongside).
  // Per-lane state lives in scratch arrays kept between calls and reset
  // lane by lane (only the lanes touched), not allocated per vehicle: a city
  // has thousands of lanes and a call reaches a dozen.
  struct Scratch {
    std::vector<double> entry, start;  // start: where along the lane the covered stretch begins
    std::vector<char> done;
    std::vector<int> touched;
  };
  thread_local Scratch scratch;
  const std::size_t n = lanes_.size();
  if (scratch.entry.size() < n) {
    scratch.entry.resize(n, std::numeric_limits<double>::infinity());
    scratch.start.resize(n, 0.0);
    scratch.done.resize(n, 0);
  }
  struct Reset {
    Scratch& s;
    ~Reset() {
      for (int lane : s.touched) {
        const auto i = static_cast<std::size_t>(lane);
        s.entry[i] = std::numeric_limits<double>::infinity();
        s.start[i] = 0.0;
        s.done[i] = 0;
      }
      s.touched.clear();
    }
  } reset{scratch};
  std::vector<double>& entry = scratch.entry;
  std::vector<double>& start = scratch.start;
  std::vector<char>& done = scratch.done;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  auto reach = [&](int lane, double e, double from) {
    const auto i = static_cast<std::size_t>(lane);
    if (e < entry[i]) {
      if (entry[i] == std::numeric_limits<double>::infinity()) scratch.touched.push_back(lane);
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
  std::vector<int> order;
  while (!queue.empty()) {
    const auto [e, lane] = queue.top();
    queue.pop();
    const auto i = static_cast<std::size_t>(lane);
    if (done[i] || e > entry[i]) continue;
    done[i] = 1;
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
    out.push_back({l.id, cut_polyline(l.shape, l.arc, from, to, config_.point_spacing)});
    if (cuts != nullptr) cuts->push_back({l.id, from, to, config_.point_spacing});
  }
  return out;
}

const std::vector<Point2>* LaneGraph::shape(const std::string& lane) const {
  const auto it = index_.find(lane);
  return it == index_.end() ? nullptr : &lanes_[static_cast<std::size_t>(it->second)].shape;
}

}  // namespace trajfuse::sim
