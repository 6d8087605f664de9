// The plain networks and flows the built-in families generate, checked
// against geometry derived from the parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "predictor/math.hpp"
#include "scenario/family_layout.hpp"
#include "scenario/routes_writer.hpp"

namespace trajfuse::sim {
namespace {

// Radius of the circle through three points, and the turning sign (+1 left).
std::pair<double, double> circle_through(const Point2& a, const Point2& b, const Point2& c) {
  const double cross = (b - a).x() * (c - b).y() - (b - a).y() * (c - b).x();
  const double r = (b - a).norm() * (c - b).norm() * (c - a).norm() / (2.0 * std::abs(cross));
  return {r, cross > 0 ? 1.0 : -1.0};
}

const PlainEdge& edge(const FamilyLayout& l, const std::string& id) {
  for (const auto& e : l.network.edges) {
    if (e.id == id) return e;
  }
  throw std::runtime_error("no edge " + id);
}

TEST(ArcPoints, QuarterCircleLeftEndsWhereGeometrySays) {
  double end_heading = 0.0;
  const auto pts = arc_points({0.0, 0.0}, 0.0, 10.0, kPi / 2, 1.0, &end_heading);
  // Centre (0, 10): a left quarter turn from heading east ends at (10, 10) heading north.
  EXPECT_NEAR(pts.back().x(), 10.0, 1e-12);
  EXPECT_NEAR(pts.back().y(), 10.0, 1e-12);
  EXPECT_NEAR(end_heading, kPi / 2, 1e-12);
  for (const auto& p : pts) EXPECT_NEAR((p - Point2(0.0, 10.0)).norm(), 10.0, 1e-9);
  EXPECT_EQ(pts.size(), 17u);  // 15.7 m at most 1 m apart: 16 pieces
}

TEST(CurvesLayout, BendsHaveTheRequestedRadiiAndBothSigns) {
  const CurvesRoad road;
  const FamilyLayout l = layout_curves(road, Traffic{});
  std::map<double, std::set<double>> signs;  // radius -> turning signs seen
  int bends = 0;
  for (const auto& e : l.network.edges) {
    if (e.shape.empty()) continue;  // straights
    ++bends;
    const std::size_t m = e.shape.size() / 2;
    const auto [r, sign] = circle_through(e.shape.front(), e.shape[m], e.shape.back());
    signs[std::round(r)].insert(sign);
    // Bend speed limit: min(speed limit, sqrt(lateral_accel * R)).
    EXPECT_NEAR(e.speed, std::min(road.speed_limit, std::sqrt(road.lateral_accel * r)), 1e-6) << e.id;
    EXPECT_EQ(e.id.find(sign > 0 ? "left" : "right") != std::string::npos, true) << e.id;
  }
  EXPECT_EQ(bends, 2 * static_cast<int>(road.radii.size()));
  for (double r : road.radii) EXPECT_EQ(signs[r], (std::set<double>{-1.0, 1.0})) << r;
  // Left and right bends of equal angle cancel: the road ends heading east again.
  const PlainEdge& last = l.network.edges.back();
  EXPECT_TRUE(last.shape.empty());
  EXPECT_EQ(l.main_route.size(), l.network.edges.size());
}

TEST(RoundaboutLayout, RingRunsCounterClockwiseOnItsRadius) {
  const RoundaboutRoad road;
  const FamilyLayout l = layout_roundabout(road, Traffic{});
  for (int i = 0; i < road.arms; ++i) {
    const PlainEdge& ring = edge(l, "ring_" + std::to_string(i));
    for (const auto& p : ring.shape) EXPECT_NEAR(p.norm(), road.radius, 1e-9);
    const auto [r, sign] = circle_through(ring.shape.front(), ring.shape[ring.shape.size() / 2], ring.shape.back());
    EXPECT_NEAR(r, road.radius, 1e-6);
    EXPECT_EQ(sign, 1.0);  // counter-clockwise = turning left
  }
  ASSERT_EQ(l.network.roundabouts.size(), 1u);
  EXPECT_EQ(l.network.roundabouts[0].edges.size(), static_cast<std::size_t>(road.arms));
  // Flows between every ordered pair of different arms.
  EXPECT_EQ(l.flows.size(), static_cast<std::size_t>(road.arms * (road.arms - 1)));
  EXPECT_EQ(l.main_route.front(), "in_0");
  EXPECT_EQ(l.main_route.back(), "out_2");
}

TEST(OnrampLayout, AccelerationLaneLeadsNowhereAndMainLanesLineUp) {
  const OnrampMergeRoad road;
  const FamilyLayout l = layout_onramp_merge(road, Traffic{});
  std::set<int> merge_lanes_out;
  for (const auto& c : l.network.connections) {
    if (c.from == "merge") merge_lanes_out.insert(c.from_lane);
    if (c.from == "upstream") {
      EXPECT_EQ(c.to_lane, c.from_lane + 1);
    }
    if (c.from == "ramp") {
      EXPECT_EQ(c.to_lane, 0);
    }
  }
  EXPECT_EQ(merge_lanes_out.count(0), 0u);  // lane 0 of the merge ends: ramp vehicles must change lanes
  EXPECT_EQ(merge_lanes_out.size(), static_cast<std::size_t>(road.lanes));
  EXPECT_EQ(edge(l, "merge").lanes, road.lanes + 1);
  // Demand split: the ramp carries ramp_share of it.
  double ramp = 0, total = 0;
  for (const auto& f : l.flows) {
    total += f.per_hour;
    if (f.from == "ramp") ramp += f.per_hour;
  }
  EXPECT_NEAR(ramp / total, road.ramp_share, 1e-12);
}

TEST(UrbanGridLayout, FlowsJoinEveryPairOfArmsAndJunctionsAreSignalised) {
  const UrbanGridRoad road;  // 3 x 3: 3 arms on each of the 4 sides
  const FamilyLayout l = layout_urban_grid(road, Traffic{});
  EXPECT_EQ(l.flows.size(), 12u * 11u);
  int signals = 0;
  for (const auto& n : l.network.nodes) signals += n.type == "traffic_light";
  EXPECT_EQ(signals, road.rows * road.cols);
  // Two-way streets between neighbours: 2 x (rows x (cols - 1) + cols x (rows - 1)), plus 2 per arm.
  EXPECT_EQ(l.network.edges.size(), 2u * (3u * 2u + 3u * 2u) + 2u * 12u);
}

TEST(Flows, NoFlowAsksForMoreThanOneVehicleASecond) {
  Traffic t;
  t.demand = 9000.0;  // 3 lanes: 3000 per lane
  const FamilyLayout l = layout_highway(HighwayRoad{}, t);
  ASSERT_EQ(l.flows.size(), 3u);
  for (const auto& f : l.flows) EXPECT_DOUBLE_EQ(f.per_hour, 3000.0);
  t.demand = 12000.0;  // 4000 per lane
  EXPECT_ANY_THROW(layout_highway(HighwayRoad{}, t));
}

TEST(RoutesXml, VehicleTypesCarryDriverParametersAndShares) {
  Scenario s = default_scenario(Family::kHighway);
  const FamilyLayout l = layout_family(s);
  const std::string xml = routes_xml(s, l);
  EXPECT_NE(xml.find("<vType id=\"car\" vClass=\"passenger\" probability=\"0.72\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("id=\"car_assertive\" vClass=\"passenger\" probability=\"0.18\""), std::string::npos);
  EXPECT_NE(xml.find("id=\"truck\" vClass=\"truck\" probability=\"0.1\""), std::string::npos);
  EXPECT_NE(xml.find("sigma=\"0.5\" tau=\"1\""), std::string::npos);
  EXPECT_NE(xml.find("lcAssertive=\"3\""), std::string::npos);
  // 4500 veh/h over 3 lanes: 1500/h = 0.416667 per second per lane.
  EXPECT_NE(xml.find("probability=\"0.416667\" from=\"highway\" to=\"highway\" departLane=\"0\""), std::string::npos);
}

}  // namespace
}  // namespace trajfuse::sim
