// Bad input and runtime failures of `trajfuse simulate`: one clear line on
// stderr, the documented exit code, and no output that looks complete.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "tests/support/sim_test_support.hpp"

namespace trajfuse::sim {
namespace {

using namespace test;

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

TEST(SimulateErrors, UnknownScenarioKeyIsBadInputNamingTheKeyPath) {
  TempDir dir;
  write_file(dir.file("s.yaml"), "family: highway\nstressors:\n  hard_braking:\n    rate: 3\n    decell: 6\n");
  const auto r = simulate("--scenario " + dir.file("s.yaml") + " --seed 1 --out " + dir.file("out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("s.yaml:5: unknown key 'stressors.hard_braking.decell'"), std::string::npos) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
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
  EXPECT_EQ(lines(r.err), 1) << r.err;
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
  // Two roads that do not meet: the trip departing at 20 s has no route.
  const std::string net = make_network(
      dir, "broken",
      "<node id=\"a\" x=\"0\" y=\"0\"/><node id=\"b\" x=\"500\" y=\"0\"/>"
      "<node id=\"c\" x=\"0\" y=\"100\"/><node id=\"d\" x=\"500\" y=\"100\"/>\n",
      "<edge id=\"south\" from=\"a\" to=\"b\" speed=\"15\"/><edge id=\"north\" from=\"c\" to=\"d\" speed=\"15\"/>\n");
  write_file(dir.file("broken.rou.xml"), R"(<routes>
  <flow id="ok" from="south" to="south" begin="0" end="100" period="5"/>
  <trip id="lost" depart="20" from="south" to="north"/>
</routes>
)");
  const std::string out = dir.file("out");
  std::filesystem::create_directories(out);
  write_file(out + "/manifest.json", "{\"format\": \"trajfuse.simulate/1\"}\n");  // left by an earlier run
  write_file(out + "/tracks.csv", "old\n");
  const auto r = simulate("--net " + net + " --routes " + dir.file("broken.rou.xml") +
                          " --seed 1 --warmup 0 --duration 60 --out " + out);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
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
    for (const auto& e : std::filesystem::directory_iterator(folder)) {
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    }
  }
}

}  // namespace
}  // namespace trajfuse::sim
