// Generic tracks CSV import: INTERACTION-style columns at 10 Hz, resampled
// to 2 Hz by interpolation in time, never across a gap. Expected positions
// are computed by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "formats/csv_import.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/sample.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

constexpr const char* kHeader = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n";

std::string row(int id, int frame, long t_ms, const char* type, double x, double y, double vx, double psi) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%d,%d,%ld,%s,%.6f,%.6f,%.6f,0,%.6f,4.5,1.8\n", id, frame, t_ms, type, x, y, vx, psi);
  return buf;
}

// Track 1: t = 0..7000 ms every 100 ms, x = 10 t.  Track 2: x = t^2, psi = 0.1 t,
// rows at 40..1040 ms and 1540..3040 ms (a 500 ms gap).  Track 3: a pedestrian.
std::string interaction_file() {
  std::string text = kHeader;
  for (int f = 0; f <= 70; ++f) text += row(1, f, 100L * f, "car", 10.0 * 0.1 * f, 0.0, 10.0, 0.0);
  for (long t = 40; t <= 3040; t += 100) {
    if (t > 1040 && t < 1540) continue;
    const double s = static_cast<double>(t) / 1000.0;
    text += row(2, static_cast<int>(t / 100), t, "car", s * s, 3.0, 2.0 * s, 0.1 * s);
  }
  for (int f = 0; f <= 70; ++f) text += row(3, f, 100L * f, "pedestrian/bicycle", 5.0, 0.05 * f, 0.5, 1.5);
  return text;
}

CsvImportResult import_text(const test::TempDir& dir, const std::string& text, const CsvImportConfig& config) {
  test::write_file(dir.file("rec.csv"), text);
  CsvImportRequest req;
  req.path = dir.file("rec.csv");
  req.rate_hz = 10.0;
  return import_csv_tracks(req, config, 0.5);
}

const Track* track_of(const CsvImportResult& r, const std::string& agent, std::size_t piece) {
  std::size_t seen = 0;
  for (const auto& t : r.tracks) {
    if (t.agent == agent && seen++ == piece) return &t;
  }
  return nullptr;
}

TEST(CsvImport, ResamplesTenHertzToTwoHertzByInterpolationInTime) {
  test::TempDir dir;
  const auto r = import_text(dir, interaction_file(), CsvImportConfig{});
  // Track 2, grid t = 500 lies between rows 440 (x 0.1936) and 540 (x 0.2916), w = 0.6:
  // x = 0.4 * 0.1936 + 0.6 * 0.2916 = 0.2524; psi = 0.4 * 0.044 + 0.6 * 0.054 = 0.05;
  // speed |v| = 0.4 * 0.88 + 0.6 * 1.08 = 1.0.  t = 1000: 0.4 * 0.8836 + 0.6 * 1.0816 = 1.0024.
  const Track* a = track_of(r, "2", 0);
  ASSERT_NE(a, nullptr);
  ASSERT_EQ(a->points.size(), 2U);
  EXPECT_EQ(a->points[0].t_ms, 500);
  EXPECT_NEAR(a->points[0].x, 0.2524, 1e-9);
  EXPECT_NEAR(a->points[0].y, 3.0, 1e-9);
  EXPECT_NEAR(*a->points[0].heading, 0.05, 1e-9);
  EXPECT_NEAR(*a->points[0].speed, 1.0, 1e-9);
  EXPECT_EQ(a->points[1].t_ms, 1000);
  EXPECT_NEAR(a->points[1].x, 1.0024, 1e-9);
}

TEST(CsvImport, NothingIsInterpolatedAcrossAGap) {
  test::TempDir dir;
  const auto r = import_text(dir, interaction_file(), CsvImportConfig{});
  // 1500 falls between rows 1040 and 1540 (500 ms > 1.5 periods): no point; a new piece
  // starts at 2000: 0.4 * 3.7636 + 0.6 * 4.1616 = 4.0024, 2500: 6.2524, 3000: 9.0024.
  const Track* b = track_of(r, "2", 1);
  ASSERT_NE(b, nullptr);
  ASSERT_EQ(b->points.size(), 3U);
  EXPECT_EQ(b->points[0].t_ms, 2000);
  EXPECT_NEAR(b->points[0].x, 4.0024, 1e-9);
  EXPECT_NEAR(b->points[1].x, 6.2524, 1e-9);
  EXPECT_NEAR(b->points[2].x, 9.0024, 1e-9);
  EXPECT_EQ(track_of(r, "2", 2), nullptr);
  EXPECT_EQ(r.stats.gaps, 1U);
}

TEST(CsvImport, GridPointsOnRowsTakeTheRowsExactly) {
  test::TempDir dir;
  const auto r = import_text(dir, interaction_file(), CsvImportConfig{});
  const Track* t = track_of(r, "1", 0);
  ASSERT_NE(t, nullptr);
  ASSERT_EQ(t->points.size(), 15U);  // 0, 500, ..., 7000
  for (std::size_t k = 0; k < 15; ++k) {
    EXPECT_EQ(t->points[k].t_ms, static_cast<std::int64_t>(500 * k));
    EXPECT_NEAR(t->points[k].x, 5.0 * static_cast<double>(k), 1e-9);
  }
  EXPECT_NEAR(*t->points[3].length, 4.5, 1e-12);
}

TEST(CsvImport, APieceNeverSpansAGapEvenWithoutAGridTimeInside) {
  // Rows every 100 ms to 500, then from 700: the 200 ms gap holds no grid time.
  std::vector<TrackPoint> rows;
  for (std::int64_t t : {0, 100, 200, 300, 400, 500, 700, 800, 900, 1000}) {
    TrackPoint p;
    p.t_ms = t;
    p.x = static_cast<double>(t);
    rows.push_back(p);
  }
  const auto pieces = resample_points(rows, 0, 500, 150.0);
  ASSERT_EQ(pieces.size(), 2U);
  ASSERT_EQ(pieces[0].size(), 2U);
  EXPECT_EQ(pieces[0][1].t_ms, 500);
  ASSERT_EQ(pieces[1].size(), 1U);
  EXPECT_EQ(pieces[1][0].t_ms, 1000);
}

TEST(CsvImport, HeadingInterpolatesAlongTheShorterArc) {
  std::vector<TrackPoint> rows(2);
  rows[0].t_ms = 400;
  rows[0].heading = 3.0;
  rows[1].t_ms = 600;
  rows[1].heading = -3.0;  // 2 pi - 6 = 0.283 rad further counter-clockwise
  const auto pieces = resample_points(rows, 0, 500, 1000.0);
  ASSERT_EQ(pieces.size(), 1U);
  // halfway: 3.0 + 0.5 * (2 pi - 6) = pi exactly, wrapped to [-pi, pi) -> -pi
  EXPECT_NEAR(std::cos(*pieces[0][0].heading), -1.0, 1e-9);
}

TEST(CsvImport, CliImportsInteractionColumnsWithoutAMappingAndFiltersTypes) {
  test::TempDir dir;
  test::write_file(dir.file("rec.csv"), interaction_file());
  const auto r = test::run_cli("import csv --tracks " + dir.file("rec.csv") + " --rate 10 --types car --scene DR_USA --out " +
                               dir.file("s.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Only track 1 has 15 consecutive 2 Hz points: 15 - 13 = 2 windows (now at 3500 and 4000).
  const auto samples = read_samples(dir.file("s.jsonl"));
  ASSERT_EQ(samples.size(), 2U);
  EXPECT_EQ(samples[0].id, "DR_USA/1/3500");
  EXPECT_EQ(samples[1].id, "DR_USA/1/4000");
  EXPECT_EQ(samples[0].source, "csv");
  EXPECT_TRUE(samples[0].map.empty());
  const auto m = read_json_file(dir.file("s.jsonl.manifest.json"));
  EXPECT_EQ(m["format"], "trajfuse.import_manifest/1");
  EXPECT_EQ(m["counts"]["rows_kept"], 71 + 27);
  EXPECT_EQ(m["counts"]["gaps"], 1);
}

TEST(CsvImport, ColumnMappingReadsOtherLayouts) {
  test::TempDir dir;
  test::write_file(dir.file("a.csv"),
                   "id,time_s,px,py\n7,0.0,0,0\n7,0.5,1,0\n7,1.0,2,0\n");
  CsvImportConfig c;
  c.columns = CsvColumns{};
  apply_column_mapping(c.columns, "agent=id,time=time_s,x=px,y=py,heading=,vx=,vy=,length=,width=,type=", "--columns");
  c.time_unit = "s";
  CsvImportRequest req;
  req.path = dir.file("a.csv");
  req.rate_hz = 2.0;
  const auto r = import_csv_tracks(req, c, 0.5);
  ASSERT_EQ(r.tracks.size(), 1U);
  EXPECT_EQ(r.tracks[0].points.size(), 3U);
  EXPECT_EQ(r.tracks[0].scene, "a");
  EXPECT_NEAR(r.tracks[0].points[2].x, 2.0, 1e-12);
}

TEST(CsvImport, MissingColumnIsAnErrorNamingIt) {
  test::TempDir dir;
  test::write_file(dir.file("b.csv"), "track_id,timestamp_ms,x\n1,0,0\n");
  const auto r = test::run_cli("import csv --tracks " + dir.file("b.csv") + " --rate 10 --out " + dir.file("s.jsonl"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("b.csv:1: column 'y' (mapped to y) is not in the header"), std::string::npos) << r.err;
}

TEST(CsvImport, BadNumberNamesLineAndColumn) {
  test::TempDir dir;
  std::string text = kHeader;
  text += row(1, 0, 0, "car", 0, 0, 0, 0);
  text += "1,1,100,car,abc,0,0,0,0,4.5,1.8\n";
  test::write_file(dir.file("c.csv"), text);
  const auto r = test::run_cli("import csv --tracks " + dir.file("c.csv") + " --rate 10 --out " + dir.file("s.jsonl"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("c.csv:3: column 'x' 'abc' is not a finite number"), std::string::npos) << r.err;
}

TEST(CsvImport, RepeatedTimeOfOneAgentIsAnError) {
  test::TempDir dir;
  std::string text = kHeader;
  text += row(1, 0, 0, "car", 0, 0, 0, 0);
  text += row(1, 1, 0, "car", 1, 0, 0, 0);
  test::write_file(dir.file("d.csv"), text);
  CsvImportRequest req;
  req.path = dir.file("d.csv");
  req.rate_hz = 10;
  EXPECT_THROW(import_csv_tracks(req, CsvImportConfig{}, 0.5), InputError);
}

}  // namespace
}  // namespace trajfuse
