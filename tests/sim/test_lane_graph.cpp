// The map context of samples (sim/lane_graph.hpp) on hand-built lane graphs.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/lane_graph.hpp"
#include "sim/recorder.hpp"
#include "sim/vehicle_geometry.hpp"

namespace trajfuse::sim {
namespace {

double polyline_length(const std::vector<Point2>& pts) {
  double s = 0.0;
  for (std::size_t i = 1; i < pts.size(); ++i) s += (pts[i] - pts[i - 1]).norm();
  return s;
}

TrackPoint at(double x, double y, const std::string& lane) {
  TrackPoint p;
  p.x = x;
  p.y = y;
  p.lane = lane;
  return p;
}

// A 100 m two-lane road "in" (lanes in_0 at y = -4.8, in_1 at y = -1.6)
// splitting at x = 100 through junction lanes into "left" (north-east) and
// "right" (south-east), each 100 m long.
std::vector<LaneInfo> fork() {
  const double s = std::sqrt(0.5);
  return {
      {"in_0", "in", {{0.0, -4.8}, {100.0, -4.8}}, {":j_0"}, false},
      {"in_1", "in", {{0.0, -1.6}, {100.0, -1.6}}, {":j_1"}, false},
      {":j_0", ":j", {{100.0, -4.8}, {105.0, -4.8}}, {"right_0"}, true},
      {":j_1", ":j", {{100.0, -1.6}, {105.0, -1.6}}, {"left_0"}, true},
      {"left_0", "left", {{105.0, -1.6}, {105.0 + 100.0 * s, -1.6 + 100.0 * s}}, {}, false},
      {"right_0", "right", {{105.0, -4.8}, {105.0 + 100.0 * s, -4.8 - 100.0 * s}}, {}, false},
  };
}

TEST(LaneGraph, FollowsEverySuccessorAndTheOtherLanesOfTheRoad) {
  const LaneGraph g(fork(), MapConfig{50.0, 2.0});
  // On in_0, 80 m along: 20 m of in_0, 5 m of :j_0, 25 m of right_0 -- and
  // in_1 is alongside, so 20 m of it, 5 m of :j_1 and 25 m of left_0 as well.
  const auto lanes = g.lanes_ahead(at(80.0, -4.8, "in_0"));
  std::map<std::string, double> covered;
  for (const auto& l : lanes) covered[l.lane] = polyline_length(l.points);
  ASSERT_EQ(covered.size(), 6u);
  EXPECT_NEAR(covered["in_0"], 20.0, 1e-9);
  EXPECT_NEAR(covered["in_1"], 20.0, 1e-9);
  EXPECT_NEAR(covered[":j_0"], 5.0, 1e-9);
  EXPECT_NEAR(covered[":j_1"], 5.0, 1e-9);
  EXPECT_NEAR(covered["right_0"], 25.0, 1e-9);
  EXPECT_NEAR(covered["left_0"], 25.0, 1e-9);
  // Nearest first: the two lanes the vehicle is alongside open the list.
  EXPECT_EQ(lanes[0].lane, "in_0");
  EXPECT_EQ(lanes[1].lane, "in_1");
  // Centrelines start abreast of the vehicle.
  EXPECT_NEAR(lanes[0].points.front().x(), 80.0, 1e-9);
  EXPECT_NEAR(lanes[1].points.front().x(), 80.0, 1e-9);
}

TEST(LaneGraph, StopsAtTheRangeWithinTheFirstLane) {
  const LaneGraph g(fork(), MapConfig{30.0, 2.0});
  const auto lanes = g.lanes_ahead(at(10.0, -1.6, "in_1"));
  ASSERT_EQ(lanes.size(), 2u);  // in_1 and its sibling in_0, 30 m each
  for (const auto& l : lanes) {
    EXPECT_NEAR(polyline_length(l.points), 30.0, 1e-9);
    EXPECT_NEAR(l.points.back().x(), 40.0, 1e-9);
  }
}

TEST(LaneGraph, PointsAreEvenlySpacedWithBothEndsKept) {
  const LaneGraph g(fork(), MapConfig{7.0, 2.0});
  const auto lanes = g.lanes_ahead(at(0.0, -4.8, "in_0"));
  ASSERT_FALSE(lanes.empty());
  const auto& pts = lanes[0].points;
  ASSERT_EQ(pts.size(), 5u);  // 0, 2, 4, 6, 7
  EXPECT_NEAR(pts[3].x(), 6.0, 1e-12);
  EXPECT_NEAR(pts[4].x(), 7.0, 1e-12);
}

TEST(LaneGraph, AVehicleOnAJunctionLaneSeesOnlyWhatFollowsIt) {
  const LaneGraph g(fork(), MapConfig{50.0, 2.0});
  const auto lanes = g.lanes_ahead(at(102.0, -1.6, ":j_1"));
  ASSERT_EQ(lanes.size(), 2u);  // no siblings inside a junction
  EXPECT_EQ(lanes[0].lane, ":j_1");
  EXPECT_EQ(lanes[1].lane, "left_0");
  EXPECT_NEAR(polyline_length(lanes[1].points), 47.0, 1e-9);
}

TEST(LaneGraph, UnknownLaneGivesNoMap) {
  const LaneGraph g(fork(), MapConfig{});
  EXPECT_TRUE(g.lanes_ahead(at(0.0, 0.0, "elsewhere_0")).empty());
  EXPECT_TRUE(g.lanes_ahead(at(0.0, 0.0, "")).empty());
}

TEST(VehicleGeometry, CompassDegreesBecomeRadiansCounterClockwiseFromEast) {
  EXPECT_NEAR(compass_to_heading(90.0), 0.0, 1e-15);           // east
  EXPECT_NEAR(compass_to_heading(0.0), kPi / 2, 1e-15);        // north
  EXPECT_NEAR(compass_to_heading(180.0), -kPi / 2, 1e-15);     // south
  EXPECT_NEAR(std::abs(compass_to_heading(270.0)), kPi, 1e-15);  // west
  EXPECT_NEAR(compass_to_heading(60.0), kPi / 6, 1e-15);       // 30 degrees above east
}

TEST(VehicleGeometry, CentreIsHalfALengthBehindTheFrontBumper) {
  const Point2 c = centre_from_front({10.0, 20.0}, kPi / 2, 5.0);  // heading north
  EXPECT_NEAR(c.x(), 10.0, 1e-12);
  EXPECT_NEAR(c.y(), 17.5, 1e-12);
  const Point2 d = centre_from_front({0.0, 0.0}, kPi / 6, 10.0);
  EXPECT_NEAR(d.x(), -5.0 * std::sqrt(3.0) / 2.0, 1e-12);
  EXPECT_NEAR(d.y(), -2.5, 1e-12);
}

TEST(VehicleGeometry, TheEdgeIsTheLaneIdWithoutItsIndex) {
  EXPECT_EQ(edge_of_lane("highway_0"), "highway");
  EXPECT_EQ(edge_of_lane("my_long_edge_12"), "my_long_edge");
  EXPECT_EQ(edge_of_lane(":J1_0_2"), ":J1_0");  // junction-internal lane of internal edge ":J1_0"
  EXPECT_EQ(edge_of_lane("r1c0-r1c1_0"), "r1c0-r1c1");
}

}  // namespace
}  // namespace trajfuse::sim
