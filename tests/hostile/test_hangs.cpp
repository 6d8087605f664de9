// Hostile input that used to hang: each must be exit 2 within the 20 s the
// runner allows, naming file, line and field.
#include <chrono>

#include "tests/hostile/hostile_support.hpp"

namespace trajfuse::hostile {
namespace {

using test::TempDir;

// INTERACTION-style rows of one agent at 10 Hz.
std::string csv_rows(int rows, long long first_ms = 0) {
  std::string s = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n";
  for (int i = 0; i < rows; ++i) {
    s += "1," + std::to_string(i + 1) + "," + std::to_string(first_ms + 100LL * i) + ",car," +
         std::to_string(i) + ",0,10,0,0,4.5,1.8\n";
  }
  return s;
}

TEST(HostileHangs, CsvImportWithOneStrayTimestampIsRefusedQuickly) {
  TempDir dir;
  // Line 42: one epoch-in-microseconds value among milliseconds.
  std::string csv = csv_rows(40);
  csv += "1,41,1000000000000000,car,41,0,10,0,0,4.5,1.8\n";
  test::write_file(dir.file("tracks.csv"), csv);
  const auto start = std::chrono::steady_clock::now();
  const auto r = run("import csv --tracks " + dir.file("tracks.csv") + " --rate 10 --out " + dir.file("s.jsonl"));
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  expect_refused(r, {dir.file("tracks.csv") + ":42:", "timestamp_ms", "24 h"}, dir.file("s.jsonl"));
  EXPECT_FALSE(exists(dir.file("s.jsonl.manifest.json")));
  EXPECT_LT(secs, 20.0);
}

TEST(HostileHangs, CsvImportAcrossALongGapStaysFast) {
  // 23 h between two pieces of one agent: inside the limit, and the gap
  // itself must cost nothing (it used to be walked grid point by grid point).
  TempDir dir;
  std::string csv = csv_rows(40);
  for (int i = 0; i < 40; ++i) {
    csv += "1," + std::to_string(100 + i) + "," + std::to_string(23LL * 3600 * 1000 + 100LL * i) + ",car," +
           std::to_string(i) + ",0,10,0,0,4.5,1.8\n";
  }
  test::write_file(dir.file("tracks.csv"), csv);
  const auto r = run("import csv --tracks " + dir.file("tracks.csv") + " --rate 10 --out " + dir.file("s.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("1 gaps -> 2 tracks"), std::string::npos) << r.err;
}

TEST(HostileHangs, SweepListOfAHundredMillionSeedsIsRefusedQuickly) {
  TempDir dir;
  const std::string config = dir.file("huge.yaml");
  test::write_file(config, "format: trajfuse.sweep-config/1\nname: huge\nscenarios:\n  highway: " +
                               test::source_dir() + "/scenarios/highway.yaml\nseeds: \"1..100000000\"\n");
  const auto r = run("sweep --config " + config + " --out " + dir.file("out") + " --list");
  if (r.err.find("without SUMO") != std::string::npos) GTEST_SKIP() << "built without SUMO";
  expect_refused(r, {config + ":5:", "'seeds'", "100000"}, dir.file("out"));
}

TEST(HostileHangs, SweepGridBeyondTheJobLimitIsRefused) {
  // 4 x 300 x 100 = 120000 jobs, no single axis over the limit.
  TempDir dir;
  const std::string config = dir.file("grid.yaml");
  std::string demands, speeds;
  for (int i = 0; i < 300; ++i) demands += (i ? ", " : "") + std::to_string(1000 + i);
  for (int i = 0; i < 4; ++i) speeds += (i ? ", " : "") + std::to_string(20 + i);
  test::write_file(config, "format: trajfuse.sweep-config/1\nname: grid\nscenarios:\n  highway: " +
                               test::source_dir() + "/scenarios/highway.yaml\nparameters:\n  traffic.demand: [" +
                               demands + "]\n  road.speed_limit: [" + speeds + "]\nseeds: \"1..100\"\n");
  const auto r = run("sweep --config " + config + " --out " + dir.file("out") + " --list");
  if (r.err.find("without SUMO") != std::string::npos) GTEST_SKIP() << "built without SUMO";
  expect_refused(r, {config, "120000 jobs", "'seeds'"}, dir.file("out"));
}

}  // namespace
}  // namespace trajfuse::hostile
