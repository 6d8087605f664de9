// curves: a winding one-way road, and roundabout: a ring with arms.
#include <algorithm>
#include <cmath>

#include "predictor/math.hpp"
#include "scenario/family_layout.hpp"

namespace trajfuse::sim {

FamilyLayout layout_curves(const CurvesRoad& road, const Traffic& traffic) {
  FamilyLayout l;
  PlainNetwork& net = l.network;
  Point2 pos(0.0, 0.0);
  double heading = 0.0;
  int k = 0;
  net.nodes.push_back({"c0", pos});
  auto add_segment = [&](std::vector<Point2> shape, double speed, const std::string& kind) {
    const std::string from = "c" + std::to_string(k), to = "c" + std::to_string(k + 1);
    pos = shape.back();
    net.nodes.push_back({to, pos});
    if (shape.size() == 2) shape.clear();  // straight: the nodes say it all
    const std::string id = "s" + std::to_string(k) + "_" + kind;
    net.edges.push_back({id, from, to, road.lanes, speed, std::move(shape), "center"});
    l.main_route.push_back(id);
    ++k;
  };
  auto straight = [&] {
    const Point2 end = pos + road.straight_length * Point2(std::cos(heading), std::sin(heading));
    add_segment({pos, end}, road.speed_limit, "straight");
  };
  auto bend = [&](double radius, double sign) {
    double end_heading = 0.0;
    auto pts = arc_points(pos, heading, radius, sign * road.bend_angle * kPi / 180.0, road.shape_step, &end_heading);
    heading = end_heading;
    // Drivers take a bend no faster than the lateral acceleration allows.
    const double speed = std::min(road.speed_limit, std::sqrt(road.lateral_accel * radius));
    add_segment(std::move(pts), speed, (sign > 0 ? "left" : "right") + std::string("_r") +
                                           std::to_string(static_cast<int>(std::lround(radius))));
  };
  straight();
  for (double r : road.radii) {
    bend(r, +1.0);
    straight();
    bend(r, -1.0);
    straight();
  }
  add_lane_flows(l, "main", l.main_route.front(), l.main_route.back(), traffic.demand, road.lanes);
  return l;
}

FamilyLayout layout_roundabout(const RoundaboutRoad& road, const Traffic& traffic) {
  FamilyLayout l;
  PlainNetwork& net = l.network;
  const int n = road.arms;
  auto angle = [&](int i) { return 2.0 * kPi * i / n; };
  PlainRoundabout ring;
  for (int i = 0; i < n; ++i) {
    const Point2 dir(std::cos(angle(i)), std::sin(angle(i)));
    net.nodes.push_back({"ring" + std::to_string(i), road.radius * dir});
    net.nodes.push_back({"arm" + std::to_string(i), (road.radius + road.arm_length) * dir});
    ring.nodes.push_back("ring" + std::to_string(i));
  }
  for (int i = 0; i < n; ++i) {
    // Counter-clockwise (right-hand traffic): from ring i to ring i+1 along the circle.
    const Point2 start = road.radius * Point2(std::cos(angle(i)), std::sin(angle(i)));
    auto shape = arc_points(start, angle(i) + kPi / 2, road.radius, 2.0 * kPi / n, road.shape_step);
    const std::string id = "ring_" + std::to_string(i);
    net.edges.push_back({id, "ring" + std::to_string(i), "ring" + std::to_string((i + 1) % n), road.ring_lanes,
                         road.ring_speed, std::move(shape), "center"});
    ring.edges.push_back(id);
    const std::string arm = "arm" + std::to_string(i), node = "ring" + std::to_string(i);
    net.edges.push_back({"in_" + std::to_string(i), arm, node, 1, road.arm_speed, {}, "right"});
    net.edges.push_back({"out_" + std::to_string(i), node, arm, 1, road.arm_speed, {}, "right"});
  }
  net.roundabouts.push_back(ring);

  const double pairs = static_cast<double>(n * (n - 1));
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      add_lane_flows(l, "arm" + std::to_string(i) + "_to_arm" + std::to_string(j), "in_" + std::to_string(i),
                     "out_" + std::to_string(j), traffic.demand / pairs, 1);
    }
  }
  // The ego enters at arm 0 and leaves at the arm opposite (or the one before it).
  const int exit = n / 2;
  l.main_route.push_back("in_0");
  for (int i = 0; i < exit; ++i) l.main_route.push_back("ring_" + std::to_string(i));
  l.main_route.push_back("out_" + std::to_string(exit));
  return l;
}

}  // namespace trajfuse::sim
