// urban_grid: rows x cols signalised junctions `block_length` apart, two-way
// streets, and an arm leaving every border junction on each open side.
// Traffic flows between every pair of arms (U-turns excluded), so SUMO's
// routes mix straight runs with left and right turns.
#include <string>

#include "scenario/family_layout.hpp"

namespace trajfuse::sim {

namespace {

std::string junction(int r, int c) { return "r" + std::to_string(r) + "c" + std::to_string(c); }

struct Arm {
  std::string outer;     // node at the arm's far end
  std::string junction;  // border junction it joins
  std::string in, out;   // edge ids
};

}  // namespace

FamilyLayout layout_urban_grid(const UrbanGridRoad& road, const Traffic& traffic) {
  FamilyLayout l;
  PlainNetwork& net = l.network;
  const double s = road.block_length, a = road.arm_length;
  for (int r = 0; r < road.rows; ++r) {
    for (int c = 0; c < road.cols; ++c) {
      net.nodes.push_back({junction(r, c), {c * s, r * s}, "traffic_light"});
    }
  }
  auto street = [&](const std::string& from, const std::string& to) {
    net.edges.push_back({from + "-" + to, from, to, road.lanes, road.speed_limit, {}, "right"});
  };
  for (int r = 0; r < road.rows; ++r) {
    for (int c = 0; c < road.cols; ++c) {
      if (c + 1 < road.cols) {
        street(junction(r, c), junction(r, c + 1));
        street(junction(r, c + 1), junction(r, c));
      }
      if (r + 1 < road.rows) {
        street(junction(r, c), junction(r + 1, c));
        street(junction(r + 1, c), junction(r, c));
      }
    }
  }

  std::vector<Arm> arms;
  auto add_arm = [&](const std::string& name, const std::string& j, const Point2& pos) {
    net.nodes.push_back({name, pos, "priority"});
    Arm arm{name, j, "in_" + name, "out_" + name};
    net.edges.push_back({arm.in, name, j, road.lanes, road.speed_limit, {}, "right"});
    net.edges.push_back({arm.out, j, name, road.lanes, road.speed_limit, {}, "right"});
    arms.push_back(arm);
  };
  const double top = (road.rows - 1) * s, right = (road.cols - 1) * s;
  for (int r = 0; r < road.rows; ++r) {
    add_arm("west" + std::to_string(r), junction(r, 0), {-a, r * s});
    add_arm("east" + std::to_string(r), junction(r, road.cols - 1), {right + a, r * s});
  }
  for (int c = 0; c < road.cols; ++c) {
    add_arm("south" + std::to_string(c), junction(0, c), {c * s, -a});
    add_arm("north" + std::to_string(c), junction(road.rows - 1, c), {c * s, top + a});
  }

  const double pairs = static_cast<double>(arms.size() * (arms.size() - 1));
  for (const auto& from : arms) {
    for (const auto& to : arms) {
      if (from.outer == to.outer) continue;
      add_lane_flows(l, from.outer + "_to_" + to.outer, from.in, to.out, traffic.demand / pairs, 1);
    }
  }
  net.netconvert_options = {"--tls.default-type", "static",
                            "--tls.green.time", std::to_string(road.green_time),
                            "--tls.yellow.time", std::to_string(road.yellow_time)};

  // The ego's route: straight across the middle row, west to east.
  const int mid = road.rows / 2;
  l.main_route.push_back("in_west" + std::to_string(mid));
  for (int c = 0; c + 1 < road.cols; ++c) l.main_route.push_back(junction(mid, c) + "-" + junction(mid, c + 1));
  l.main_route.push_back("out_east" + std::to_string(mid));
  return l;
}

}  // namespace trajfuse::sim
