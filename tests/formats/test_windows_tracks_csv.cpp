// Tracks CSV (formats/tracks_csv.hpp): the format windows read and the SUMO
// recorder writes.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "formats/tracks_csv.hpp"
#include "predictor/errors.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

using test::TempDir;
using test::write_file;

Track sample_track() {
  Track tr;
  tr.source = "sumo";
  tr.scene = "highway/1";
  tr.agent = "main.3";
  tr.type = "car";
  for (int i = 0; i < 3; ++i) {
    TrackPoint p;
    p.t_ms = 60000 + 500 * i;
    p.x = 1592.6278 + i;
    p.y = -8.0;
    p.heading = 0.523599;
    p.speed = 29.3391;
    p.accel = -0.11;
    p.length = 4.5;
    p.width = 1.8;
    p.lane = "highway_0";
    p.edge = "highway";
    quantize_track_point(p);
    tr.points.push_back(p);
  }
  return tr;
}

std::string header() { return std::string(kTracksCsvHeader) + "\n"; }

TEST(TracksCsv, WritesTheArchitectureHeaderAndFixedDecimals) {
  std::ostringstream out;
  write_tracks_csv(out, {sample_track()});
  const std::string text = out.str();
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "source,scene,agent,t,x,y,heading,speed,accel,length,width,type,lane,edge");
  EXPECT_NE(text.find("\nsumo,highway/1,main.3,60.000,1592.6278,-8.0000,0.523599,29.3391,-0.1100,4.500,1.800,car,"
                      "highway_0,highway\n"),
            std::string::npos)
      << text;
}

TEST(TracksCsv, RoundTripGivesBackTheSameDoubles) {
  TempDir dir;
  const Track tr = sample_track();
  write_tracks_csv(dir.file("t.csv"), {tr});
  const TrackSet back = read_tracks_csv(dir.file("t.csv"));
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].agent, tr.agent);
  EXPECT_EQ(back[0].scene, tr.scene);
  EXPECT_EQ(back[0].type, tr.type);
  ASSERT_EQ(back[0].points.size(), tr.points.size());
  for (std::size_t i = 0; i < tr.points.size(); ++i) {
    const auto &a = tr.points[i], &b = back[0].points[i];
    EXPECT_EQ(a.t_ms, b.t_ms);
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.heading, b.heading);
    EXPECT_EQ(a.speed, b.speed);
    EXPECT_EQ(a.accel, b.accel);
    EXPECT_EQ(a.length, b.length);
    EXPECT_EQ(a.width, b.width);
    EXPECT_EQ(a.lane, b.lane);
    EXPECT_EQ(a.edge, b.edge);
  }
}

TEST(TracksCsv, QuantizedValuesSurviveFormattingForAnyMagnitude) {
  // Property: the decimal the writer prints parses back to the quantized double.
  std::mt19937_64 gen(42);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int i = 0; i < 2000; ++i) {
    const double q = quantize(u(gen), kPositionDecimals);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", kPositionDecimals, q);
    EXPECT_EQ(std::strtod(buf, nullptr), q) << buf;
  }
  EXPECT_EQ(std::signbit(quantize(-0.00001, kPositionDecimals)), false);  // no "-0.0000"
}

TEST(TracksCsv, EmptyFieldsAreMissingValues) {
  TempDir dir;
  write_file(dir.file("t.csv"), header() + "csv,scene1,7,0.5,1,2,,,,,,,,\n");
  const TrackSet t = read_tracks_csv(dir.file("t.csv"));
  ASSERT_EQ(t.size(), 1u);
  const TrackPoint& p = t[0].points[0];
  EXPECT_EQ(p.t_ms, 500);
  EXPECT_FALSE(p.heading.has_value());
  EXPECT_FALSE(p.speed.has_value());
  EXPECT_FALSE(p.length.has_value());
  EXPECT_EQ(p.lane, "");
}

TEST(TracksCsv, RowsOfOneAgentAreGroupedAndSortedByTime) {
  TempDir dir;
  write_file(dir.file("t.csv"), header() + "s,sc,b,1.0,1,0,,,,,,car,,\n" + "s,sc,a,0.5,0,0,,,,,,car,,\n" +
                                    "s,sc,b,0.5,0,0,,,,,,car,,\n");
  const TrackSet t = read_tracks_csv(dir.file("t.csv"));
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].agent, "a");
  EXPECT_EQ(t[1].agent, "b");
  ASSERT_EQ(t[1].points.size(), 2u);
  EXPECT_EQ(t[1].points[0].t_ms, 500);
  EXPECT_EQ(t[1].points[1].t_ms, 1000);
}

TEST(TracksCsv, FieldsWithCommasAreQuotedAndReadBack) {
  Track tr = sample_track();
  tr.agent = "veh,\"x\"";
  TempDir dir;
  write_tracks_csv(dir.file("t.csv"), {tr});
  EXPECT_NE(test::read_file(dir.file("t.csv")).find("\"veh,\"\"x\"\"\""), std::string::npos);
  EXPECT_EQ(read_tracks_csv(dir.file("t.csv"))[0].agent, tr.agent);
}

void expect_error(const std::string& body, const std::string& needle, bool with_header = true) {
  TempDir dir;
  write_file(dir.file("t.csv"), (with_header ? header() : "") + body);
  try {
    read_tracks_csv(dir.file("t.csv"));
    FAIL() << "no error for: " << body;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(TracksCsv, BadInputIsAnErrorNamingLineAndColumn) {
  expect_error("s,sc,a,0.5,abc,0,,,,,,car,,\n", "t.csv:2: column 'x'");
  expect_error("s,sc,a,0.5,1,0,,,,,,car,,\ns,sc,a,1.0,1,nan,,,,,,car,,\n", "t.csv:3: column 'y'");
  expect_error("s,sc,a,0.0005,1,0,,,,,,car,,\n", "column 't' must be a time in seconds aligned");
  expect_error("s,sc,a,0.5,1,0,,,\n", "expected 14 fields, found 9");
  expect_error("s,,a,0.5,1,0,,,,,,car,,\n", "column 'scene' must not be empty");
  expect_error("s,sc,a,0.5,1,0,,,,,,car,,\ns,sc,a,0.5,2,0,,,,,,car,,\n", "two rows at t=500 ms");
  expect_error("s,sc,a,0.5,1,0,,,,,,car,,\ns,sc,a,1.0,2,0,,,,,,truck,,\n", "column 'type' changes");
  expect_error("agent,t,x,y\n", "t.csv:1: header must be", false);
}

TEST(TracksCsv, SecondsToMillisecondsAcceptsOnlyWholeMilliseconds) {
  EXPECT_EQ(seconds_to_ms("12.345"), 12345);
  EXPECT_EQ(seconds_to_ms("-0.5"), -500);
  EXPECT_FALSE(seconds_to_ms("0.0001").has_value());
  EXPECT_FALSE(seconds_to_ms("x").has_value());
  EXPECT_FALSE(seconds_to_ms("").has_value());
}

}  // namespace
}  // namespace trajfuse
