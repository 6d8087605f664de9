// Bad input and runtime failures of `trajfuse simulate`: one clear line on
// stderr, the documented exit code, and no output that looks complete.
#include <gtest/gtest.h>

#include <filesystem>

#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

using namespace test;

TEST(SimulateErrors, UnknownScenarioKeyIsBadInputNamingTheKeyPath) {
  TempDir dir;
  write_file(dir.file("s.yaml"), "family: highway\nstressors:\n  hard_braking:\n    rate: 3\n    decell: 6\n");
  const auto r = simulate("--scenario " + dir.file("s.yaml") + " --seed 1 --out " + dir.file("out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("s.yaml:5: unknown key 'stressors.hard_braking.decell'"), std::string::npos) << r.err;
  EXPECT_EQ(newline_count(r.err), 1) << r.err;
}

TEST(SimulateErrors, MissingNetworkFileIsBadInputNamingTheFile) {
  TempDir dir;
  write_file(dir.file("s.yaml"), "family: sumo\nsumo:\n  net: gone.net.xml\n");
  const auto r = simulate("--scenario " + dir.file("s.yaml") + " --seed 1 --out " + dir.file("out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("gone.net.xml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sumo.net"), std::string::npos) << r.err;
  const auto cli = simulate("--net " + dir.file("missing.net.xml") + " --seed 1 --out " + dir.file("out"));
  EXPECT_EQ(cli.exit_code, 2);
  EXPECT_NE(cli.err.find("--net: file not found"), std::string::npos) << cli.err;
}

TEST(SimulateErrors, ANetworkSumoCannotReadIsBadInput) {
  TempDir dir;
  write_file(dir.file("broken.net.xml"), "<net version=\"1.9\"><edge id=\"e\"");
  const auto r = simulate("--net " + dir.file("broken.net.xml") + " --seed 1 --out " + dir.file("out"));
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("SUMO could not load it"), std::string::npos) << r.err;
  EXPECT_EQ(newline_count(r.err), 1) << r.err;
}

TEST(SimulateErrors, UsageErrorsAreBadInput) {
  TempDir dir;
  EXPECT_EQ(simulate("--scenario " + scenario_file("highway") + " --out " + dir.file("o")).exit_code, 2);  // no seed
  EXPECT_EQ(simulate("--seed 1 --out " + dir.file("o")).exit_code, 2);  // no scenario
  EXPECT_EQ(simulate("--scenario " + scenario_file("highway") + " --seed 1 --duration -5 --out " + dir.file("o"))
                .exit_code,
            2);
}

TEST(SimulateErrors, ASumoErrorMidRunFailsNamingScenarioVehicleAndTime) {
  TempDir dir;
  const UnroutableTrip broken = write_unroutable_trip(dir, 5);
  const std::string out = dir.file("out");
  std::filesystem::create_directories(out);
  write_file(out + "/manifest.json", "{\"format\": \"trajfuse.simulate/1\"}\n");  // left by an earlier run
  write_file(out + "/tracks.csv", "old\n");
  const auto r = simulate("--net " + broken.net + " --routes " + broken.routes +
                          " --seed 1 --warmup 0 --duration 60 --out " + out);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(newline_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("scenario 'broken'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("vehicle 'lost'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("t=20.000 s"), std::string::npos) << r.err;
  // The earlier run is kept as it was (issue 17), and the failed one adds
  // nothing: it was built in a staging folder beside `out`, now gone.
  EXPECT_EQ(read_file(out + "/manifest.json"), "{\"format\": \"trajfuse.simulate/1\"}\n");
  EXPECT_EQ(read_file(out + "/tracks.csv"), "old\n");
  for (const char* f : {"samples.jsonl", "timing.json"}) {
    EXPECT_FALSE(std::filesystem::exists(out + "/" + f)) << f << " left behind";
  }
  for (const std::string& folder : {out, dir.path().string()}) {
    EXPECT_EQ(staging_left(folder), std::vector<std::string>{});
  }
}

}  // namespace
}  // namespace trajfuse::sim
