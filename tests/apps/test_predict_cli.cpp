// `trajfuse predict` as a real subprocess: cv, file and external predictors.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

const char* kSamples =
    R"({"id": "s/0/a/1000", "scene": "s", "t": 1.0, "history": [[0,0],[1,0],[2,0],[3,0],[4,0],[5,0],[6,0],[7,0]], "future": [[8,0],[9,0],[10,0],[11,0],[12,0],[13,0]]})"
    "\n"
    R"({"id": "s/0/b/1000", "scene": "s", "t": 1.0, "history": [[0,0],[0,2],[0,4],[0,6],[0,8],[0,10],[0,12],[0,14]], "future": [[0,16],[0,18],[0,20],[0,22],[0,24],[0,26]]})"
    "\n";

TEST(PredictCli, ConstantVelocityWritesOneModePerSample) {
  test::TempDir dir;
  test::write_file(dir.file("s.jsonl"), kSamples);
  const auto r = test::run_cli("predict --predictor cv --samples " + dir.file("s.jsonl") + " --out " + dir.file("p.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(test::read_file(dir.file("p.jsonl")));
  std::string line;
  std::getline(in, line);
  const auto a = nlohmann::json::parse(line);
  EXPECT_EQ(a["id"], "s/0/a/1000");
  EXPECT_EQ(a["modes"][0][5][0].get<double>(), 13.0);
  std::getline(in, line);
  EXPECT_EQ(nlohmann::json::parse(line)["modes"][0][0][1].get<double>(), 16.0);
}

TEST(PredictCli, ExternalExampleRunsInTheLoop) {
  test::TempDir dir;
  test::write_file(dir.file("s.jsonl"), kSamples);
  const std::string cmd = "'/usr/bin/python3 " + test::source_dir() + "/examples/external_predictor.py'";
  const auto r = test::run_cli("predict --predictor external --command " + cmd + " --samples " + dir.file("s.jsonl") +
                               " --out " + dir.file("p.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream in(test::read_file(dir.file("p.jsonl")));
  std::string line;
  std::getline(in, line);
  const auto a = nlohmann::json::parse(line);
  EXPECT_EQ(a["probs"], nlohmann::json({0.8, 0.2}));
  EXPECT_EQ(a["modes"][0][5][0].get<double>(), 13.0);
}

TEST(PredictCli, CrashingExternalPredictorIsExitThreeAndLeavesNoOutput) {
  test::TempDir dir;
  test::write_file(dir.file("s.jsonl"), kSamples);
  const auto r = test::run_cli("predict --predictor external --command 'read l; exit 4' --samples " +
                               dir.file("s.jsonl") + " --out " + dir.file("p.jsonl"));
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("external predictor 'read l; exit 4'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("p.jsonl")));
}

TEST(PredictCli, FileWithMissingIdsIsExitTwo) {
  test::TempDir dir;
  test::write_file(dir.file("s.jsonl"), kSamples);
  test::write_file(dir.file("given.jsonl"), R"({"id": "s/0/a/1000", "modes": [[[1,1],[1,1],[1,1],[1,1],[1,1],[1,1]]]})" "\n");
  const auto r = test::run_cli("predict --predictor file --predictions " + dir.file("given.jsonl") + " --samples " +
                               dir.file("s.jsonl") + " --out " + dir.file("p.jsonl"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'s/0/b/1000'"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace trajfuse
