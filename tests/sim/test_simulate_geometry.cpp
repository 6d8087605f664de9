// The recorder's geometry on networks whose geometry the test knows:
// centres half a length behind SUMO's front bumper, headings in radians
// counter-clockwise from +x, bends turning the way they are drawn.
#include <gtest/gtest.h>

#include <cmath>

#include "formats/tracks_csv.hpp"
#include "predictor/math.hpp"
#include "predictor/sample.hpp"
#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

using namespace test;

TEST(SimulateGeometry, CentreIsHalfALengthBehindTheBumperWithTheEdgeHeading) {
  TempDir dir;
  // One straight lane from the origin at 30 degrees above +x, 1000 m long.
  const double h = kPi / 6;
  const std::string net = make_network(
      dir, "line", "<node id=\"a\" x=\"0\" y=\"0\"/><node id=\"b\" x=\"866.0254038\" y=\"500\"/>\n",
      "<edge id=\"e\" from=\"a\" to=\"b\" numLanes=\"1\" speed=\"15\" spreadType=\"center\"/>\n");
  // SUMO stops a vehicle with its front bumper at the stop's endPos.
  write_file(dir.file("line.rou.xml"), R"(<routes>
  <vType id="long" length="10" width="2.5" accel="2" decel="4" sigma="0"/>
  <vType id="short" length="4" width="1.6" accel="2" decel="4" sigma="0"/>
  <vehicle id="v10" type="long" depart="0" departPos="20" departSpeed="0">
    <route edges="e"/><stop lane="e_0" endPos="300" duration="1000"/>
  </vehicle>
  <vehicle id="v4" type="short" depart="5" departPos="10" departSpeed="0">
    <route edges="e"/><stop lane="e_0" endPos="200" duration="1000"/>
  </vehicle>
</routes>
)");
  TempDir out;
  const auto r = simulate("--net " + net + " --routes " + dir.file("line.rou.xml") +
                          " --seed 1 --warmup 0 --duration 90 --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const TrackSet tracks = read_tracks_csv(out.file("tracks.csv"));
  ASSERT_EQ(tracks.size(), 2u);
  const Point2 dir_unit(std::cos(h), std::sin(h));
  for (const auto& tr : tracks) {
    const double length = tr.agent == "v10" ? 10.0 : 4.0;
    const double stop_front = tr.agent == "v10" ? 300.0 : 200.0;
    for (const auto& p : tr.points) {
      const Point2 c(p.x, p.y);
      EXPECT_NEAR(c.dot(Point2(-dir_unit.y(), dir_unit.x())), 0.0, 1e-3) << "off the lane centreline";
      EXPECT_NEAR(*p.heading, h, 1e-4);
      EXPECT_DOUBLE_EQ(*p.length, length);
    }
    // Stopped at the end of the run: centre = stop position - length / 2 along the lane.
    const TrackPoint& last = tr.points.back();
    EXPECT_NEAR(*last.speed, 0.0, 1e-9);
    EXPECT_NEAR(Point2(last.x, last.y).dot(dir_unit), stop_front - length / 2.0, 0.05) << tr.agent;
  }
}

// Points on a quarter circle, computed here from the circle itself.
std::string arc_shape(const Point2& centre, double radius, double from, double to, int n) {
  std::string s;
  for (int i = 0; i <= n; ++i) {
    const double a = from + (to - from) * i / n;
    s += (i ? " " : "") + std::to_string(centre.x() + radius * std::cos(a)) + "," +
         std::to_string(centre.y() + radius * std::sin(a));
  }
  return s;
}

TEST(SimulateGeometry, ALeftBendTurnsLeftAndARightBendTurnsRight) {
  TempDir dir;
  // East 200 m; a left quarter circle (radius 100, centre (200, 100)) to
  // heading north; north 200 m; a right quarter circle (centre (400, 300)) to
  // heading east; east 300 m.
  const std::string net = make_network(
      dir, "s",
      "<node id=\"a\" x=\"0\" y=\"0\"/><node id=\"b\" x=\"200\" y=\"0\"/><node id=\"c\" x=\"300\" y=\"100\"/>"
      "<node id=\"d\" x=\"300\" y=\"300\"/><node id=\"e\" x=\"400\" y=\"400\"/><node id=\"f\" x=\"700\" y=\"400\"/>\n",
      "<edge id=\"ab\" from=\"a\" to=\"b\" speed=\"10\" spreadType=\"center\"/>\n"
      "<edge id=\"bc\" from=\"b\" to=\"c\" speed=\"10\" spreadType=\"center\" shape=\"" +
          arc_shape({200, 100}, 100, -kPi / 2, 0.0, 40) +
          "\"/>\n"
          "<edge id=\"cd\" from=\"c\" to=\"d\" speed=\"10\" spreadType=\"center\"/>\n"
          "<edge id=\"de\" from=\"d\" to=\"e\" speed=\"10\" spreadType=\"center\" shape=\"" +
          arc_shape({400, 300}, 100, kPi, kPi / 2, 40) +
          "\"/>\n"
          "<edge id=\"ef\" from=\"e\" to=\"f\" speed=\"10\" spreadType=\"center\"/>\n");
  write_file(dir.file("s.rou.xml"), R"(<routes>
  <vType id="car" length="4.5" sigma="0"/>
  <flow id="f" type="car" begin="0" end="200" period="8" from="ab" to="ef" departSpeed="max"/>
</routes>
)");
  TempDir out;
  const auto r = simulate("--net " + net + " --routes " + dir.file("s.rou.xml") +
                          " --seed 2 --warmup 0 --duration 200 --out " + out.path().string());
  ASSERT_EQ(r.exit_code, 0) << r.err;

  for (const auto& tr : read_tracks_csv(out.file("tracks.csv"))) {
    for (const auto& p : tr.points) {
      if (p.edge == "ab" && p.x < 180) {
        EXPECT_NEAR(*p.heading, 0.0, 1e-3);
      }
      if (p.edge == "cd" && p.y > 120 && p.y < 280) {
        EXPECT_NEAR(*p.heading, kPi / 2, 1e-3);
      }
      if (p.edge == "ef" && p.x > 420) {
        EXPECT_NEAR(*p.heading, 0.0, 1e-3);
      }
    }
  }
  int left = 0, right = 0;
  for (const auto& s : read_samples(out.file("samples.jsonl"))) {
    const Point2 now = s.history.back();
    if (s.regime == "left") {
      ++left;
      EXPECT_LT(now.y(), 200.0) << s.id;  // only around the first bend
    } else if (s.regime == "right") {
      ++right;
      EXPECT_GT(now.y(), 200.0) << s.id;  // only around the second bend
    }
  }
  EXPECT_GT(left, 10);
  EXPECT_GT(right, 10);
}

}  // namespace
}  // namespace trajfuse::sim
