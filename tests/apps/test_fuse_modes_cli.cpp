// `trajfuse fuse --all-modes` and `evaluate` on its output: K-mode fusion as
// processes. The top-1 fields are the same bytes as without the flag, every
// record carries K fused modes with the baseline's probabilities, and the
// fused minADE_k / minFDE_k / miss rate in metrics.json equal a direct
// computation from the written modes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "tests/predictor/test_fusion_synthetic.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

std::vector<nlohmann::json> read_jsonl_records(const std::string& path) {
  std::istringstream in(test::read_file(path));
  std::vector<nlohmann::json> out;
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

struct Files {
  test::TempDir dir;
  std::string train = dir.file("train.jsonl"), heldout = dir.file("heldout.jsonl"),
              eval = dir.file("eval.jsonl"), baseline = dir.file("baseline.jsonl"),
              eval_baseline = dir.file("eval_baseline.jsonl"), config = dir.file("fusion.yaml"),
              model = dir.file("m.json");
  test::SyntheticSet evalset = test::make_synthetic_set("ev", 50, 9);
  Files() {
    const auto t = test::make_synthetic_set("train", 200, 5), h = test::make_synthetic_set("held", 60, 6);
    // Three modes in the evaluation set, the most probable one in the middle.
    for (std::size_t i = 0; i < evalset.samples.size(); ++i) {
      evalset.baselines[i].modes.push_back(test::constant_velocity(evalset.samples[i].history, 6, 1.2));
      evalset.baselines[i].probs = {0.25, 0.45, 0.30};
    }
    write_samples(train, t.samples);
    write_samples(heldout, h.samples);
    write_samples(eval, evalset.samples);
    std::vector<Prediction> all = t.baselines;
    all.insert(all.end(), h.baselines.begin(), h.baselines.end());
    all.insert(all.end(), evalset.baselines.begin(), evalset.baselines.end());
    write_predictions(baseline, all);
    write_predictions(eval_baseline, evalset.baselines);  // evaluate wants exactly the samples' ids
    test::write_file(config, "network:\n  hidden: [16, 8]\ntraining:\n  epochs: 2\n  batch_size: 32\n");
    const auto r = test::run_cli("train-fusion --train " + train + " --heldout " + heldout + " --baseline " +
                                 baseline + " --config " + config + " --out " + model + " --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  test::CommandResult fuse(const std::string& out, const std::string& extra = "") const {
    return test::run_cli("fuse --model " + model + " --samples " + eval + " --baseline " + baseline + " --out " +
                         out + " --quiet " + extra);
  }
};

double dist(const nlohmann::json& p, const Point2& q) {
  return std::hypot(p[0].get<double>() - q.x(), p[1].get<double>() - q.y());
}

TEST(FuseAllModes, TopOneFieldsAreUnchangedAndEveryModeIsWrittenWithTheBaselineProbabilities) {
  Files f;
  ASSERT_EQ(f.fuse(f.dir.file("top1.jsonl")).exit_code, 0);
  const auto r = f.fuse(f.dir.file("all.jsonl"), "--all-modes");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto top1 = read_jsonl_records(f.dir.file("top1.jsonl")), all = read_jsonl_records(f.dir.file("all.jsonl"));
  ASSERT_EQ(top1.size(), 50u);
  ASSERT_EQ(all.size(), 50u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_FALSE(top1[i].contains("modes"));
    for (const char* key : {"id", "weights", "fused", "baseline"}) {
      EXPECT_EQ(all[i][key].dump(), top1[i][key].dump()) << "record " << i << " key " << key;
    }
    ASSERT_EQ(all[i]["modes"].size(), 3u);
    EXPECT_EQ(all[i]["probs"], nlohmann::json({0.25, 0.45, 0.30}));
    EXPECT_EQ(all[i]["modes"][1].dump(), all[i]["fused"].dump());  // the most probable mode
    EXPECT_NE(all[i]["modes"][0].dump(), all[i]["modes"][2].dump());
  }
}

TEST(FuseAllModes, EvaluateReportsTheFusedModesMinAdeMinFdeAndMissRate) {
  Files f;
  ASSERT_EQ(f.fuse(f.dir.file("all.jsonl"), "--all-modes").exit_code, 0);
  const auto r = test::run_cli("evaluate --samples " + f.eval + " --baseline " + f.eval_baseline + " --fused " +
                               f.dir.file("all.jsonl") + " --out " + f.dir.file("ev") + " --config " +
                               test::source_dir() + "/configs/eval.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = nlohmann::json::parse(test::read_file(f.dir.file("ev/metrics.json")));
  const auto& mm = m["groups"]["all"]["multimodal"];
  EXPECT_EQ(mm["fused"]["modes"], 3);
  // By hand from the file: modes by probability 1, 2, 0; k = 1 is the top
  // mode alone, k = 5 all three; a miss: every one of those modes has a
  // point more than 2 m from the truth.
  const auto recs = read_jsonl_records(f.dir.file("all.jsonl"));
  const std::vector<std::vector<int>> order = {{1}, {1, 2, 0}};
  for (std::size_t j = 0; j < 2; ++j) {
    double ade_sum = 0, fde_sum = 0, misses = 0;
    for (std::size_t i = 0; i < recs.size(); ++i) {
      const auto& truth = f.evalset.samples[i].future;
      double best_ade = INFINITY, best_fde = INFINITY;
      bool miss = true;
      for (int k : order[j]) {
        const auto& mode = recs[i]["modes"][k];
        double sum = 0, worst = 0;
        for (int t = 0; t < 6; ++t) {
          sum += dist(mode[t], truth[t]);
          worst = std::max(worst, dist(mode[t], truth[t]));
        }
        best_ade = std::min(best_ade, sum / 6);
        best_fde = std::min(best_fde, dist(mode[5], truth[5]));
        miss = miss && worst > 2.0;
      }
      ade_sum += best_ade;
      fde_sum += best_fde;
      misses += miss ? 1 : 0;
    }
    const auto& topk = mm["fused"]["top_k"][j];
    EXPECT_EQ(topk["k"], j == 0 ? 1 : 5);
    EXPECT_NEAR(topk["min_ade"].get<double>(), ade_sum / 50, 1e-12);
    EXPECT_NEAR(topk["min_fde"].get<double>(), fde_sum / 50, 1e-12);
    EXPECT_NEAR(topk["miss_rate"].get<double>(), misses / 50, 1e-12);
    // The bootstrap comparison against the baseline's own minADE_k.
    const auto& rel = mm["relative_improvement"][j];
    EXPECT_EQ(rel["k"], topk["k"]);
    const double base = mm["baseline"]["top_k"][j]["min_ade"].get<double>();
    EXPECT_NEAR(rel["ade"]["estimate"].get<double>(), 1.0 - (ade_sum / 50) / base, 1e-12);
  }
  // k = 1 of the fused modes is the fused output of Table 1.
  EXPECT_NEAR(mm["fused"]["top_k"][0]["min_ade"].get<double>(),
              m["groups"]["all"]["table1"]["fused"]["ade"].get<double>(), 1e-12);
}

TEST(FuseAllModes, FusedModesFromAnotherBaselineOrHalfTheFileAreExitTwoNamingTheLine) {
  Files f;
  ASSERT_EQ(f.fuse(f.dir.file("all.jsonl"), "--all-modes").exit_code, 0);
  const auto recs = read_jsonl_records(f.dir.file("all.jsonl"));
  auto evaluate = [&](const std::vector<nlohmann::json>& records) {
    std::string text;
    for (const auto& j : records) text += j.dump() + "\n";
    test::write_file(f.dir.file("bad.jsonl"), text);
    return test::run_cli("evaluate --samples " + f.eval + " --baseline " + f.eval_baseline + " --fused " +
                         f.dir.file("bad.jsonl") + " --out " + f.dir.file("bad"));
  };
  auto changed = recs;
  changed[3]["probs"] = {0.45, 0.25, 0.30};
  auto r = evaluate(changed);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.jsonl:4: field 'probs' differs"), std::string::npos) << r.err;
  changed = recs;
  changed[5].erase("modes");
  changed[5].erase("probs");
  r = evaluate(changed);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.jsonl:6: no field 'modes'"), std::string::npos) << r.err;
  changed = recs;
  changed[7]["modes"].erase(2);
  changed[7]["probs"] = {0.5, 0.5};
  r = evaluate(changed);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.jsonl:8: field 'modes' has 2 modes"), std::string::npos) << r.err;
  changed = recs;
  changed[9]["fused"] = changed[9]["modes"][0];
  changed[9]["modes"][0] = recs[9]["fused"];
  r = evaluate(changed);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.jsonl:10: field 'fused' is not the fused most probable mode"), std::string::npos)
      << r.err;
}

TEST(FuseAllModes, EvaluateModelAllModesEqualsTheFileRoute) {
  Files f;
  ASSERT_EQ(f.fuse(f.dir.file("all.jsonl"), "--all-modes").exit_code, 0);
  const std::string common = "evaluate --samples " + f.eval + " --baseline " + f.eval_baseline + " --config " +
                             test::source_dir() + "/configs/eval.yaml";
  ASSERT_EQ(test::run_cli(common + " --fused " + f.dir.file("all.jsonl") + " --out " + f.dir.file("a")).exit_code, 0);
  const auto r = test::run_cli(common + " --model " + f.model + " --all-modes --out " + f.dir.file("b"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto a = nlohmann::json::parse(test::read_file(f.dir.file("a/metrics.json")));
  const auto b = nlohmann::json::parse(test::read_file(f.dir.file("b/metrics.json")));
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_NEAR(a["groups"]["all"]["multimodal"]["fused"]["top_k"][j]["min_ade"].get<double>(),
                b["groups"]["all"]["multimodal"]["fused"]["top_k"][j]["min_ade"].get<double>(), 1e-9);
  }
  EXPECT_EQ(test::run_cli(common + " --fused " + f.dir.file("all.jsonl") + " --all-modes --out " +
                          f.dir.file("c")).exit_code, 2);
}

}  // namespace
}  // namespace trajfuse

namespace trajfuse {
namespace {

// train-fusion --seed (the transfer study's fusion training seeds): the same
// seed gives the same checkpoint bytes, another seed another model.
TEST(TrainFusionSeed, SameSeedSameCheckpointOtherSeedOtherModel) {
  Files f;
  auto train = [&](const std::string& out, const std::string& seed) {
    return test::run_cli("train-fusion --train " + f.train + " --heldout " + f.heldout + " --baseline " + f.baseline +
                         " --config " + f.config + " --seed " + seed + " --out " + out + " --quiet");
  };
  ASSERT_EQ(train(f.dir.file("a.json"), "7").exit_code, 0);
  ASSERT_EQ(train(f.dir.file("b.json"), "7").exit_code, 0);
  ASSERT_EQ(train(f.dir.file("c.json"), "8").exit_code, 0);
  EXPECT_EQ(test::read_file(f.dir.file("a.json")), test::read_file(f.dir.file("b.json")));
  EXPECT_NE(test::read_file(f.dir.file("a.json")), test::read_file(f.dir.file("c.json")));
  EXPECT_EQ(train(f.dir.file("d.json"), "-1").exit_code, 2);  // not a seed
}

}  // namespace
}  // namespace trajfuse
