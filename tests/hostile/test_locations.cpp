// Bad input that used to be exit 3 "internal error" or an error without a
// location: each is exit 2 naming the file (and line where it has one) and
// the field.
#include "tests/hostile/hostile_support.hpp"

namespace trajfuse::hostile {
namespace {

using test::TempDir;
namespace fs = std::filesystem;

const char* kCsvHeader = "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n";

bool without_sumo(const test::CommandResult& r) { return r.err.find("without SUMO") != std::string::npos; }

TEST(HostileLocations, InvalidUtf8InACsvIdIsABadRow) {
  TempDir dir;
  test::write_file(dir.file("t.csv"), std::string(kCsvHeader) + "1,1,0,car,0,0,10,0,0,4.5,1.8\n" +
                                          "\xff,2,100,car,1,0,10,0,0,4.5,1.8\n");
  const auto r = run("import csv --tracks " + dir.file("t.csv") + " --rate 10 --out " + dir.file("s.jsonl"));
  expect_refused(r, {dir.file("t.csv") + ":3:", "'track_id'", "UTF-8"}, dir.file("s.jsonl"));
}

TEST(HostileLocations, DuplicateCsvHeaderColumnIsRefused) {
  TempDir dir;
  test::write_file(dir.file("t.csv"), "track_id,frame_id,timestamp_ms,agent_type,x,y,x,vx,vy,psi_rad,length,width\n"
                                      "1,1,0,car,0,0,0,10,0,0,4.5,1.8\n");
  const auto r = run("import csv --tracks " + dir.file("t.csv") + " --rate 10 --out " + dir.file("s.jsonl"));
  expect_refused(r, {dir.file("t.csv") + ":1:", "'x'", "twice"}, dir.file("s.jsonl"));
}

TEST(HostileLocations, CsvRowWithAHugeCoordinateIsRefused) {
  TempDir dir;
  test::write_file(dir.file("t.csv"), std::string(kCsvHeader) + "1,1,0,car,0,0,10,0,0,4.5,1.8\n" +
                                          "1,2,100,car,1e300,0,10,0,0,4.5,1.8\n");
  const auto r = run("import csv --tracks " + dir.file("t.csv") + " --rate 10 --out " + dir.file("s.jsonl"));
  expect_refused(r, {dir.file("t.csv") + ":3:", "'x'"}, dir.file("s.jsonl"));
}

TEST(HostileLocations, DuplicateYamlKeyIsRefusedWithItsLine) {
  TempDir dir;
  test::write_file(dir.file("p.yaml"), "sample:\n  dt: 0.5\n  history: 8\n  dt: 0.25\n");
  test::write_file(dir.file("in.jsonl"), sample_line("a") + "\n");
  const auto r = run("candidates --config " + dir.file("p.yaml") + " --in " + dir.file("in.jsonl") + " --out " +
                     dir.file("c.jsonl"));
  expect_refused(r, {dir.file("p.yaml") + ":4:", "'dt'", "twice"}, dir.file("c.jsonl"));
}

TEST(HostileLocations, NuScenesOverflowingNumberIsABadTable) {
  TempDir dir;
  const fs::path version = fs::path(dir.file("data")) / "v1.0-mini";
  fs::create_directories(version);
  // Every table holds the overflow, so whichever is read first reports it.
  for (const char* t : {"attribute", "calibrated_sensor", "category", "ego_pose", "instance", "log", "map", "sample",
                        "sample_annotation", "sample_data", "scene", "sensor", "visibility"}) {
    test::write_file((version / (std::string(t) + ".json")).string(),
                     "[\n{\"token\": \"0123456789abcdef0123456789abcdef\",\n \"x\": 1e400}\n]\n");
  }
  const auto r = run("import nuscenes --dataroot " + dir.file("data") + " --version v1.0-mini --split all --out " +
                     dir.file("s.jsonl"));
  expect_refused(r, {version.string(), ".json:3:", "out of range"}, dir.file("s.jsonl"));
}

TEST(HostileLocations, RegressionReferenceThatIsNotAnObjectIsBadInput) {
  TempDir dir;
  const std::string suite = test::source_dir() + "/configs/regression.yaml";
  for (const char* ref : {"[1]\n", "{\"format\": \"trajfuse.regression-reference/1\"}\n"}) {
    test::write_file(dir.file("ref.json"), ref);
    const auto r = run("regress --suite " + suite + " --reference " + dir.file("ref.json") + " --out " +
                       dir.file("out") + " --quiet");
    if (without_sumo(r)) GTEST_SKIP() << "built without SUMO";
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find(dir.file("ref.json")), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  }
}

TEST(HostileLocations, SweepWithAnUnknownParameterKeyFailsBeforeAnyJob) {
  TempDir dir;
  const std::string config = dir.file("s.yaml");
  test::write_file(config, "format: trajfuse.sweep-config/1\nname: s\nscenarios:\n  highway: " + test::source_dir() +
                               "/scenarios/highway.yaml\nparameters:\n  traffic.demnad: [3000]\nseeds: [1]\n");
  const auto r = run("sweep --config " + config + " --out " + dir.file("out"));
  if (without_sumo(r)) GTEST_SKIP() << "built without SUMO";
  expect_refused(r, {config + ":6:", "traffic.demnad"}, dir.file("out/jobs"));
}

TEST(HostileLocations, SweepExcludeNamingAnUnknownScenarioIsRefused) {
  TempDir dir;
  const std::string config = dir.file("s.yaml");
  test::write_file(config, "format: trajfuse.sweep-config/1\nname: s\nscenarios:\n  highway: " + test::source_dir() +
                               "/scenarios/highway.yaml\nseeds: [1, 2]\nexclude:\n  - {scenario: higway, seed: 1}\n");
  const auto r = run("sweep --config " + config + " --out " + dir.file("out") + " --list");
  if (without_sumo(r)) GTEST_SKIP() << "built without SUMO";
  expect_refused(r, {config + ":7:", "exclude", "'higway'"}, dir.file("out"));
}

TEST(HostileLocations, AYamlShapeNoReaderForesawIsBadInputWithItsLine) {
  TempDir dir;
  const std::string config = dir.file("s.yaml");
  // A list as a mapping key: yaml-cpp's own conversion error, not a crash.
  test::write_file(config, "format: trajfuse.sweep-config/1\nname: s\nscenarios:\n  [a, b]: x.yaml\nseeds: [1]\n");
  const auto r = run("sweep --config " + config + " --out " + dir.file("out") + " --list");
  if (without_sumo(r)) GTEST_SKIP() << "built without SUMO";
  expect_refused(r, {"line 4"}, dir.file("out"));
}

TEST(HostileLocations, MergeOfAFolderThatIsNotAShardIsBadInput) {
  TempDir dir;
  fs::create_directory(dir.file("random"));
  test::write_file(dir.file("random/notes.txt"), "hello\n");
  const auto r = run("merge " + dir.file("random") + " --out " + dir.file("merged"));
  if (without_sumo(r)) GTEST_SKIP() << "built without SUMO";
  expect_refused(r, {dir.file("random"), "not a sweep shard"}, dir.file("merged"));
}

TEST(HostileLocations, SimulateSetValueIsBlamedOnTheSetArgument) {
  TempDir dir;
  const auto r = run("simulate --scenario " + test::source_dir() + "/scenarios/highway.yaml --set road.lanes=abc" +
                     " --seed 1 --out " + dir.file("run"));
  if (without_sumo(r)) GTEST_SKIP() << "built without SUMO";
  expect_refused(r, {"--set road.lanes=abc", "'road.lanes'"}, dir.file("run/manifest.json"));
  EXPECT_EQ(r.err.find("highway.yaml:1:"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace trajfuse::hostile
