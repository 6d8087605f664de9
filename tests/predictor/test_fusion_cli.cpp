// trajfuse train-fusion and fuse as processes: determinism, output format,
// and exit code 2 with a clear line for bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <sstream>

#include "predictor/json_io.hpp"
#include "tests/predictor/test_fusion_synthetic.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

struct Files {
  test::TempDir dir;
  std::string train = dir.file("train.jsonl"), heldout = dir.file("heldout.jsonl"),
              baseline = dir.file("baseline.jsonl"), config = dir.file("fusion.yaml");
  Files() {
    const auto t = test::make_synthetic_set("train", 200, 5), h = test::make_synthetic_set("held", 60, 6);
    write_samples(train, t.samples);
    write_samples(heldout, h.samples);
    std::vector<Prediction> all = t.baselines;
    all.insert(all.end(), h.baselines.begin(), h.baselines.end());
    write_predictions(baseline, all);
    test::write_file(config, "network:\n  hidden: [16, 8]\ntraining:\n  epochs: 2\n  batch_size: 32\n");
  }
  std::string train_args(const std::string& out) const {
    return "train-fusion --train " + train + " --heldout " + heldout + " --baseline " + baseline +
           " --config " + config + " --out " + out;
  }
};

TEST(TrainFusionCommand, TwoRunsWriteByteIdenticalCheckpointsAndReportEpochs) {
  Files f;
  const auto a = test::run_cli(f.train_args(f.dir.file("a.json")));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.out.find("epoch   2/2"), std::string::npos) << a.out;
  EXPECT_NE(a.out.find("held-out ADE"), std::string::npos);
  const auto b = test::run_cli(f.train_args(f.dir.file("b.json")) + " --timing " + f.dir.file("timing.json"));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(test::read_file(f.dir.file("a.json")), test::read_file(f.dir.file("b.json")));
  EXPECT_EQ(nlohmann::json::parse(test::read_file(f.dir.file("timing.json")))["epoch_seconds"].size(), 2u);
}

TEST(FuseCommand, WritesWeightsFusedAndBaselinePerSample) {
  Files f;
  ASSERT_EQ(test::run_cli(f.train_args(f.dir.file("m.json"))).exit_code, 0);
  const auto r = test::run_cli("fuse --model " + f.dir.file("m.json") + " --samples " + f.heldout +
                               " --baseline " + f.baseline + " --out " + f.dir.file("fused.jsonl"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(test::read_file(f.dir.file("fused.jsonl")));
  std::string line;
  int count = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    EXPECT_EQ(j["id"], "held-" + std::to_string(count));
    ASSERT_EQ(j["weights"].size(), 6u);
    ASSERT_EQ(j["fused"].size(), 6u);
    ASSERT_EQ(j["baseline"].size(), 6u);
    double sum = 0;
    for (const auto& w : j["weights"]) sum += w.get<double>();
    EXPECT_NEAR(sum, 1.0, 1e-12);
    ++count;
  }
  EXPECT_EQ(count, 60);
}

TEST(FuseCommand, CorruptedCheckpointExitsWithCodeTwo) {
  Files f;
  ASSERT_EQ(test::run_cli(f.train_args(f.dir.file("m.json"))).exit_code, 0);
  std::string text = test::read_file(f.dir.file("m.json"));
  const std::size_t at = text.find("\"bias\":[") + 9;
  text[at] = text[at] == '3' ? '4' : '3';
  test::write_file(f.dir.file("bad.json"), text);
  const auto r = test::run_cli("fuse --model " + f.dir.file("bad.json") + " --samples " + f.heldout +
                               " --baseline " + f.baseline + " --out " + f.dir.file("fused.jsonl"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(f.dir.file("fused.jsonl")));
  test::write_file(f.dir.file("cut.json"), text.substr(0, 5000));
  EXPECT_EQ(test::run_cli("fuse --model " + f.dir.file("cut.json") + " --samples " + f.heldout +
                          " --baseline " + f.baseline + " --out " + f.dir.file("fused.jsonl")).exit_code, 2);
}

TEST(TrainFusionCommand, MissingBaselineIdsAreNamedAndExitTwo) {
  Files f;
  // Keep only the first 100 predictions: train-100 .. and every held-out id are missing.
  std::istringstream in(test::read_file(f.baseline));
  std::string line, kept;
  for (int i = 0; i < 100 && std::getline(in, line); ++i) kept += line + "\n";
  test::write_file(f.baseline, kept);
  const auto r = test::run_cli(f.train_args(f.dir.file("m.json")));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no baseline prediction for 100 of 200 samples"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("'train-100'"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(f.dir.file("m.json")));
}

// The three inputs are read side by side; the error reported is still the
// one the serial order meets first (training file, then held-out, then the
// baselines), in one line, whichever reader finishes first.
TEST(TrainFusionCommand, WithEveryInputBadTheTrainingFileIsNamedThenTheHeldOutFile) {
  Files f;
  const auto corrupt = [](const std::string& path, int line) {
    std::istringstream in(test::read_file(path));
    std::string l, text;
    for (int i = 1; std::getline(in, l); ++i) text += (i == line ? std::string("{\"id\": 1,") : l) + "\n";
    test::write_file(path, text);
  };
  corrupt(f.heldout, 2);
  corrupt(f.baseline, 3);
  const auto held = test::run_cli(f.train_args(f.dir.file("m.json")));
  EXPECT_EQ(held.exit_code, 2);
  EXPECT_NE(held.err.find("heldout.jsonl:2"), std::string::npos) << held.err;
  EXPECT_EQ(std::count(held.err.begin(), held.err.end(), '\n'), 1) << held.err;
  corrupt(f.train, 150);
  const auto train = test::run_cli(f.train_args(f.dir.file("m.json")));
  EXPECT_EQ(train.exit_code, 2);
  EXPECT_NE(train.err.find("train.jsonl:150"), std::string::npos) << train.err;
  EXPECT_EQ(std::count(train.err.begin(), train.err.end(), '\n'), 1) << train.err;
  EXPECT_FALSE(std::filesystem::exists(f.dir.file("m.json")));
}

TEST(TrainFusionCommand, OverlappingTrainAndHeldOutSetsAreRejected) {
  Files f;
  const auto r = test::run_cli("train-fusion --train " + f.train + " --heldout " + f.train + " --baseline " +
                               f.baseline + " --config " + f.config + " --out " + f.dir.file("m.json"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("also in"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace trajfuse

namespace trajfuse {
namespace {

// `evaluate --model` fuses in process: its tables equal those of `fuse`
// followed by `evaluate --fused` (an independent path through the files).
TEST(EvaluateWithModel, MatchesFuseThenEvaluate) {
  Files f;
  ASSERT_EQ(test::run_cli(f.train_args(f.dir.file("m.json"))).exit_code, 0);
  // evaluate wants exactly the evaluated samples' predictions.
  const std::string held_baseline = f.dir.file("held_baseline.jsonl");
  write_predictions(held_baseline, test::make_synthetic_set("held", 60, 6).baselines);
  ASSERT_EQ(test::run_cli("fuse --quiet --model " + f.dir.file("m.json") + " --samples " + f.heldout +
                          " --baseline " + held_baseline + " --out " + f.dir.file("fused.jsonl"))
                .exit_code,
            0);
  const auto a = test::run_cli("evaluate --samples " + f.heldout + " --baseline " + held_baseline + " --fused " +
                               f.dir.file("fused.jsonl") + " --out " + f.dir.file("ev_fused"));
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const auto b = test::run_cli("evaluate --samples " + f.heldout + " --baseline " + held_baseline + " --model " +
                               f.dir.file("m.json") + " --out " + f.dir.file("ev_model"));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(test::read_file(f.dir.file("ev_fused") + "/per_sample.csv"),
            test::read_file(f.dir.file("ev_model") + "/per_sample.csv"));
  // report.md differs only where it names the inputs (a fused file vs the model).
  EXPECT_EQ(test::run_cli("evaluate --samples " + f.heldout + " --baseline " + held_baseline + " --model " +
                          f.dir.file("m.json") + " --fused " + f.dir.file("fused.jsonl") + " --out " + f.dir.file("x"))
                .exit_code,
            2);
}

}  // namespace
}  // namespace trajfuse
