// The `transfer:` section of a run config (paper Table 2): strict keys, the
// steps it adds (shared training per predictor source, --seed per fusion
// seed, --all-modes for K-mode rows), mean +- std by hand, and a tiny run for
// real in which a `file` predictor serving context_net's own predictions
// must give exactly context_net's row.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "studies/study_config.hpp"
#include "studies/study_pipeline.hpp"
#include "studies/transfer_report.hpp"
#include "studies/transfer_steps.hpp"
#include "tests/studies/run_test_support.hpp"

namespace trajfuse::sim {
namespace {

namespace fs = std::filesystem;
using namespace trajfuse::sim::test;

std::string transfer_error(const std::string& yaml) {
  try {
    study_config_from_yaml(yaml, "r.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TransferConfig, AbsentIsOffAndLeavesTheConfigHashAlone) {
  const StudyConfig c = study_config_from_yaml("families: [highway]\n", "r.yaml");
  EXPECT_FALSE(c.transfer.enabled);
  EXPECT_EQ(study_config_json(c).find("transfer"), std::string::npos);
  EXPECT_TRUE(transfer_sources(c, "/o").empty());
}

TEST(TransferConfig, TheModePolicyIsPartOfThePlanOnlyWhenNotTheDefault) {
  const std::string head = "transfer:\n  predictors:\n    - {name: k, predictor: context_net, top_k: 5";
  const std::string plain = study_config_json(study_config_from_yaml(head + "}\n", "r.yaml"));
  const std::string all = study_config_json(study_config_from_yaml(head + ", mode_policy: all}\n", "r.yaml"));
  const std::string diverse = study_config_json(study_config_from_yaml(head + ", mode_policy: diverse}\n", "r.yaml"));
  EXPECT_EQ(all, plain);  // the default written out: the same plan as before the key existed
  EXPECT_EQ(plain.find("mode_policy"), std::string::npos);
  EXPECT_NE(diverse, plain);  // another policy is another run: a finished `all` run is not this one
  EXPECT_NE(diverse.find("\"top_k\":5,\"mode_policy\":\"diverse\""), std::string::npos) << diverse;
}

TEST(TransferConfig, ShippedTransferConfigReadsAndEveryBadKeyNamesFileLineAndKey) {
  const StudyConfig c = load_study_config(source_dir() + "/configs/run_transfer.yaml");
  ASSERT_TRUE(c.transfer.enabled);
  EXPECT_EQ(c.transfer.seeds, (std::vector<std::int64_t>{0, 1, 2}));
  ASSERT_EQ(c.transfer.predictors.size(), 3u);
  EXPECT_EQ(c.transfer.predictors[1].top_k, 5);
  EXPECT_NE(study_config_json(c).find("\"transfer\""), std::string::npos);

  const std::string head = "transfer:\n  predictors:\n    - {name: a, predictor: context_net}\n";
  EXPECT_EQ(transfer_error(head + "    - {name: b, predictor: context_net, topk: 5}\n"),
            "r.yaml:4: unknown key 'transfer.predictors[1].topk'");
  EXPECT_EQ(transfer_error(head + "  seedz: [1]\n"), "r.yaml:4: unknown key 'transfer.seedz'");
  EXPECT_EQ(transfer_error(head + "    - {name: f, predictor: file}\n"),
            "r.yaml:4: key 'transfer.predictors[1].path' is required for a file predictor");
  EXPECT_EQ(transfer_error(head + "    - {name: f, predictor: file, path: a.jsonl}\n"),
            "r.yaml:4: key 'transfer.predictors[1].eval_path' is required for a file predictor");
  EXPECT_EQ(transfer_error(head + "    - {name: c, predictor: context_net, eval_path: a.jsonl}\n"),
            "r.yaml:4: key 'transfer.predictors[1].eval_path' applies to a file predictor only");
  EXPECT_EQ(transfer_error(head + "    - {name: x, predictor: knn}\n"),
            "r.yaml:4: key 'transfer.predictors[1].predictor' is 'knn', expected context_net, file or external");
  EXPECT_EQ(transfer_error(head + "    - {name: c, predictor: context_net, top_k: 0}\n"),
            "r.yaml:4: key 'transfer.predictors[1].top_k' must be at least 1");
  EXPECT_NE(transfer_error(head + "    - {name: a, predictor: context_net, top_k: 5}\n").find("names 'a' twice"),
            std::string::npos);
  EXPECT_NE(transfer_error(head + "  seeds: [1, 1]\n").find("names seed 1 twice"), std::string::npos);
  EXPECT_NE(transfer_error(head + "    - {name: 'a b', predictor: context_net}\n").find("may hold only"), std::string::npos);
  EXPECT_NE(transfer_error("transfer: {predictors: []}\n").find("at least one predictor"), std::string::npos);
  EXPECT_FALSE(study_config_from_yaml("transfer: {enabled: false}\n", "r.yaml").transfer.enabled);
}

TEST(TransferConfig, ModePolicyIsStrictAndOneFusePerSourceHasOnePolicy) {
  const std::string head = "transfer:\n  predictors:\n    - {name: a, predictor: context_net}\n";
  EXPECT_EQ(transfer_error(head + "    - {name: k, predictor: context_net, top_k: 5, mode_policy: Diverse}\n"),
            "r.yaml:4: key 'transfer.predictors[1].mode_policy' is 'Diverse', expected all or diverse");
  EXPECT_EQ(transfer_error(head + "    - {name: k, predictor: context_net, mode_policy: diverse}\n"),
            "r.yaml:4: key 'transfer.predictors[1].mode_policy' applies to top_k > 1 only");
  StudyConfig c = study_config_from_yaml(head + "    - {name: k, predictor: context_net, top_k: 5}\n", "r.yaml");
  EXPECT_EQ(c.transfer.predictors[1].mode_policy, "all");  // the default: every mode fused
  std::vector<StudyStep> steps;
  append_transfer_steps(c, "/o", steps);
  EXPECT_EQ(steps[1].args.back(), "--all-modes");  // no --mode-policy: fuse's default
  c = study_config_from_yaml(head + "    - {name: k, predictor: context_net, top_k: 5, mode_policy: diverse}\n" +
                                 "    - {name: k3, predictor: context_net, top_k: 3}\n",
                             "r.yaml");
  try {
    transfer_sources(c, "/o");
    ADD_FAILURE() << "two policies for one fuse output";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'k3' asks for mode_policy 'all'"), std::string::npos) << e.what();
  }
}

TEST(TransferConfig, AKModeRowNeedsItsKAmongTheEvaluationsTopK) {
  const StudyConfig c = load_study_config(source_dir() + "/configs/run_transfer.yaml");
  EXPECT_NO_THROW(check_transfer_top_k(c.transfer, {1, 5}, "eval.yaml"));
  try {
    check_transfer_top_k(c.transfer, {1, 3}, "eval.yaml");
    ADD_FAILURE() << "top_k 5 is not evaluated";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "eval.yaml: key 'metrics.top_k' lacks 5, which transfer entry 'context_net_k5' reports (top_k)");
  }
}

TEST(TransferSteps, SourcesShareTrainingAndEverySeedTrainsFusesAndEvaluates) {
  StudyConfig c = load_study_config(source_dir() + "/configs/run_transfer.yaml");
  c.transfer.predictors.push_back({"outside", "file", "", "outside.jsonl", "", 1, "outside_eval.jsonl"});
  const auto sources = transfer_sources(c, "/o");
  ASSERT_EQ(sources.size(), 3u);  // context_net and context_net_k5 are one source
  EXPECT_EQ(sources[0].entries, (std::vector<std::size_t>{0, 1}));
  EXPECT_TRUE(sources[0].all_modes);
  EXPECT_FALSE(sources[1].all_modes);
  EXPECT_EQ(sources[0].eval, "/o/predictions/baseline_eval.jsonl");  // the run's own predictions

  std::vector<StudyStep> steps;
  append_transfer_steps(c, "/o", steps);
  // context_net: 3 seeds x 3 steps; no_map_neighbors: train-baseline + 2 predicts + 9; outside: 2 + 9.
  EXPECT_EQ(steps.size(), 9u + 12u + 11u);
  auto has = [](const StudyStep& s, const std::vector<std::string>& seq) {
    return std::search(s.args.begin(), s.args.end(), seq.begin(), seq.end()) != s.args.end();
  };
  EXPECT_EQ(steps[0].name, "transfer-context_net-seed-0-train-fusion");
  EXPECT_TRUE(has(steps[0], {"--seed", "0", "--out", "/o/transfer/context_net.fusion-seed-0.json"}));
  EXPECT_TRUE(has(steps[0], {"--baseline", "/o/predictions/baseline_train_heldout.jsonl"}));
  EXPECT_TRUE(has(steps[1], {"--all-modes", "--mode-policy", "diverse"}));  // configs/run_transfer.yaml's K = 5 row
  EXPECT_TRUE(has(steps[2], {"--out", "/o/transfer/context_net.eval-seed-0"}));
  EXPECT_EQ(steps[9].name, "transfer-context_net_no_map_neighbors-train-baseline");
  EXPECT_TRUE(has(steps[9], {"--config", source_dir() + "/configs/context_net_no_map_neighbors.yaml"}));
  EXPECT_TRUE(has(steps[10], {"--checkpoint", "/o/transfer/context_net_no_map_neighbors.context_net.json"}));
  EXPECT_NE(steps[13].args.back(), "--all-modes");  // a top-1 source fuses C_0 only
  EXPECT_TRUE(has(steps[21], {"--predictor", "file", "--predictions", source_dir() + "/configs/outside.jsonl"}));
  EXPECT_TRUE(has(steps[22], {"--predictions", source_dir() + "/configs/outside_eval.jsonl", "--samples", "/o/data/eval.jsonl"}));
  // --quick's epochs reach the section's training too.
  c.baseline_epochs = 2;
  c.fusion_epochs = 3;
  steps.clear();
  append_transfer_steps(c, "/o", steps);
  EXPECT_TRUE(has(steps[0], {"--epochs", "3"}));
  EXPECT_TRUE(has(steps[9], {"--epochs", "2"}));
}

TEST(TransferReport, MeanAndSampleStdByHand) {
  const MeanStd m = mean_std({0.1, 0.2, NAN, 0.4});
  EXPECT_EQ(m.n, 3);
  EXPECT_NEAR(m.mean, 0.7 / 3.0, 1e-15);
  // deviations -0.1333.., -0.0333.., 0.1666..: squares 0.017778 + 0.001111 + 0.027778 = 0.046667, / 2
  EXPECT_NEAR(m.std, std::sqrt(0.14 / 6.0), 1e-15);
  EXPECT_EQ(mean_std({0.3}).std, 0.0);
  EXPECT_TRUE(std::isnan(mean_std({NAN}).mean));
}

TEST(TransferReport, AKModeRowNamesItsModePolicyUnlessItFusesEveryMode) {
  TempDir dir;
  const StudyConfig c = study_config_from_yaml(
      "transfer:\n  predictors:\n    - {name: d5, predictor: context_net, top_k: 5, mode_policy: diverse}\n", "r.yaml");
  const auto rows = read_transfer_rows(c, dir.path().string());  // no evaluation yet: the row, without numbers
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].metric, "minADE_5 / minFDE_5, mode policy diverse");
}

TEST(TransferReport, RowsReadTableOneForTopOneAndTheKModeComparisonForTopK) {
  TempDir dir;
  StudyConfig c = study_config_from_yaml(
      "transfer:\n  seeds: [0, 1]\n  predictors:\n    - {name: a, predictor: context_net}\n"
      "    - {name: a5, predictor: context_net, top_k: 5}\n", "r.yaml");
  const std::string out = dir.path().string();
  fs::create_directories(out + "/transfer/a.eval-seed-0");  // seed 1's evaluation is missing
  write_file(out + "/transfer/a.eval-seed-0/metrics.json", R"({"groups":{"all":{
    "table1":{"baseline":{"ade":1.0,"fde":2.0},"fused":{"ade":0.9,"fde":1.7},
              "relative_improvement":{"ade":{"estimate":0.1},"fde":{"estimate":0.15}}},
    "multimodal":{"baseline":{"top_k":[{"k":1,"min_ade":1.0,"min_fde":2.0},{"k":5,"min_ade":0.5,"min_fde":0.8}]},
                  "fused":{"top_k":[{"k":1,"min_ade":0.9,"min_fde":1.7},{"k":5,"min_ade":0.45,"min_fde":0.76}]},
                  "relative_improvement":[{"k":1,"ade":{"estimate":0.1},"fde":{"estimate":0.15}},
                                          {"k":5,"ade":{"estimate":0.1},"fde":{"estimate":0.05}}]}}}})");
  const auto rows = read_transfer_rows(c, out);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].metric, "ADE / FDE");
  EXPECT_EQ(rows[0].baseline_ade, 1.0);
  EXPECT_EQ(rows[0].fde_reduction[0], 0.15);
  EXPECT_TRUE(std::isnan(rows[0].ade_reduction[1]));
  EXPECT_EQ(rows[1].metric, "minADE_5 / minFDE_5");
  EXPECT_EQ(rows[1].baseline_ade, 0.5);
  EXPECT_EQ(rows[1].fused_fde[0], 0.76);
  EXPECT_EQ(rows[1].fde_reduction[0], 0.05);
  const auto m = transfer_metrics(rows);
  EXPECT_EQ(m.at("transfer.a5.fde_reduction.mean"), 0.05);
  EXPECT_EQ(m.at("transfer.a.ade_reduction.std"), 0.0);  // one seed measured
  const auto j = transfer_json(c, rows);
  EXPECT_EQ(j["predictors"][0]["ade_reduction"][1], nullptr);
  EXPECT_EQ(j["predictors"][0]["ade_reduction_summary"]["n"], 1);
}

TEST(TransferRun, TinyRunReportsEveryRowAndAFilePredictorOfTheSamePredictionsGivesTheSameRow) {
  TempDir dir;
  const std::string cfg = source_dir() + "/configs/";
  // First the plain study: its context_net predictions become the `file` predictor's file.
  write_file(dir.file("plain.yaml"), tiny_study_yaml("highway", 0, cfg + "context_net.yaml"));
  ASSERT_EQ(run_with_cache("run --quiet --config " + dir.file("plain.yaml") + " --out " + dir.file("p")).exit_code, 0);
  fs::copy_file(dir.file("p/predictions/baseline_train_heldout.jsonl"), dir.file("served.jsonl"));
  fs::copy_file(dir.file("p/predictions/baseline_eval.jsonl"), dir.file("served_eval.jsonl"));
  write_file(dir.file("transfer.yaml"),
             tiny_study_yaml("highway", 0, cfg + "context_net.yaml") +
                 "transfer:\n  seeds: [0, 1]\n  predictors:\n"
                 "    - {name: net, predictor: context_net}\n"
                 "    - {name: net_k5, predictor: context_net, top_k: 5}\n"
                 "    - {name: served, predictor: file, path: served.jsonl, eval_path: served_eval.jsonl}\n");
  const std::string out = dir.file("t");
  const auto r = run_with_cache("run --quiet --config " + dir.file("transfer.yaml") + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = read_json_file(out + "/study_metrics.json")["metrics"];
  for (const char* name : {"net", "net_k5", "served"}) {
    for (const char* key : {"ade_reduction.mean", "ade_reduction.std", "fde_reduction.mean", "baseline_ade"}) {
      EXPECT_TRUE(m.contains(std::string("transfer.") + name + "." + key)) << name << " " << key;
    }
  }
  // Same predictions, same seeds, same data: the same fusion models, the same numbers.
  EXPECT_EQ(m["transfer.served.ade_reduction.mean"], m["transfer.net.ade_reduction.mean"]);
  EXPECT_EQ(m["transfer.served.fde_reduction.std"], m["transfer.net.fde_reduction.std"]);
  // The top-1 row is Table 1 of each seed's evaluation.
  const auto e0 = read_json_file(out + "/transfer/net.eval-seed-0/metrics.json")["groups"]["all"];
  const auto e1 = read_json_file(out + "/transfer/net.eval-seed-1/metrics.json")["groups"]["all"];
  const double a0 = e0["table1"]["relative_improvement"]["ade"]["estimate"].get<double>();
  const double a1 = e1["table1"]["relative_improvement"]["ade"]["estimate"].get<double>();
  EXPECT_NEAR(m["transfer.net.ade_reduction.mean"].get<double>(), (a0 + a1) / 2, 1e-15);
  EXPECT_NEAR(m["transfer.net.ade_reduction.std"].get<double>(), std::abs(a0 - a1) / std::sqrt(2.0), 1e-15);
  // The K = 5 row: the fused modes' minADE_5 against context_net's own.
  EXPECT_EQ(e0["multimodal"]["fused"]["modes"], 5);
  EXPECT_NEAR(m["transfer.net_k5.baseline_ade"].get<double>(),
              e0["multimodal"]["baseline"]["top_k"][1]["min_ade"].get<double>(), 1e-15);
  const std::string md = read_file(out + "/report.md");
  EXPECT_NE(md.find("## Applicability across predictors (paper Table 2)"), std::string::npos);
  EXPECT_NE(md.find("| net_k5 | context_net | minADE_5 / minFDE_5 |"), std::string::npos) << md;
  EXPECT_EQ(read_json_file(out + "/transfer/transfer.json")["format"], kTransferFormat);
  EXPECT_NE(read_file(out + "/manifest.json").find("transfer/"), std::string::npos);
}

TEST(TransferConfig, HostileEntriesNameFileLineAndTheEntrysKeyPath) {
  // Block style, so each key has its own line (counted in the literals).
  EXPECT_EQ(transfer_error("transfer:\n  predictors:\n    - name: a\n      predictor: context_net\n      top_k: 0\n"),
            "r.yaml:5: key 'transfer.predictors[0].top_k' must be at least 1");
  EXPECT_EQ(transfer_error("transfer:\n  predictors:\n    - predictor: context_net\n"),
            "r.yaml:3: key 'transfer.predictors[0].name' is required");
  EXPECT_EQ(transfer_error("transfer:\n  predictors: {a: 1}\n"),
            "r.yaml:2: key 'transfer.predictors' must be a list of {name, predictor, ...} entries");
  EXPECT_EQ(transfer_error("transfer:\n  predictors:\n    - name: a\n    - 3\n"),
            "r.yaml:4: 'transfer.predictors[1]' must be a mapping of keys to values");
}

}  // namespace
}  // namespace trajfuse::sim
