// The `ablation:` section of a run config (issue 16 item 6): strict keys with
// file:line messages written out by hand, the steps it adds (the run's own
// fusion config reused, noisy families predicted once), the table read back
// from hand-written metrics.json files, and a bad variant file refused before
// anything runs. The numbers of a real tiny run against numpy:
// tests/python/test_run_ablation.py.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "predictor/errors.hpp"
#include "studies/ablation_report.hpp"
#include "studies/ablation_steps.hpp"
#include "studies/study_config.hpp"
#include "studies/study_pipeline.hpp"
#include "tests/studies/run_test_support.hpp"

namespace trajfuse::sim {
namespace {

namespace fs = std::filesystem;
using namespace trajfuse::sim::test;

std::string ablation_error(const std::string& yaml) {
  try {
    study_config_from_yaml(yaml, "r.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(AblationConfig, AbsentIsOffAndLeavesTheConfigHashAlone) {
  const StudyConfig c = study_config_from_yaml("families: [highway]\n", "r.yaml");
  EXPECT_FALSE(c.ablation.enabled);
  EXPECT_EQ(study_config_json(c).find("ablation"), std::string::npos);
  std::vector<StudyStep> steps;
  append_ablation_steps(c, "/o", steps);
  EXPECT_TRUE(steps.empty());
}

TEST(AblationConfig, ShippedConfigReadsAndEveryBadKeyNamesFileLineAndKey) {
  const StudyConfig c = load_study_config(source_dir() + "/configs/run_ablation.yaml");
  ASSERT_TRUE(c.ablation.enabled);
  ASSERT_EQ(c.ablation.variants.size(), 6u);
  EXPECT_EQ(c.ablation.variants[0].name, "paper");
  EXPECT_EQ(c.ablation.variants[5].name, "extended");
  EXPECT_EQ(c.ablation.noisy_families, (std::vector<std::string>{"highway_noisy", "urban_grid_noisy"}));
  EXPECT_NO_THROW(check_ablation_variants(c));  // every shipped variant file reads

  const std::string head = "ablation:\n  variants:\n    - {name: a, config: fusion.yaml}\n";
  EXPECT_EQ(ablation_error(head + "    - {name: b, confg: x.yaml}\n"), "r.yaml:4: unknown key 'ablation.variants[1].confg'");
  EXPECT_EQ(ablation_error(head + "  noisy: [highway_noisy]\n"), "r.yaml:4: unknown key 'ablation.noisy'");
  EXPECT_EQ(ablation_error(head + "    - {name: b}\n"), "r.yaml:4: key 'ablation.variants[1].config' must not be empty");
  EXPECT_EQ(ablation_error("ablation:\n  variants:\n    - config: x.yaml\n"),
            "r.yaml:3: key 'ablation.variants[0].name' must not be empty");
  EXPECT_EQ(ablation_error("ablation:\n  variants: {a: 1}\n"),
            "r.yaml:2: key 'ablation.variants' must be a list of {name, config} entries");
  EXPECT_EQ(ablation_error(head + "    - {name: a, config: y.yaml}\n"), "r.yaml: key 'ablation.variants' names 'a' twice");
  EXPECT_EQ(ablation_error(head + "    - {name: 'a/b', config: y.yaml}\n"),
            "r.yaml: key 'ablation.variants' name 'a/b' may hold only letters, digits, '_' and '-'");
  EXPECT_EQ(ablation_error(head + "  noisy_families: [n, n]\n"), "r.yaml: key 'ablation.noisy_families' names 'n' twice");
  EXPECT_EQ(ablation_error("ablation: {variants: []}\n"), "r.yaml: key 'ablation.variants' must list at least one variant");
  EXPECT_FALSE(study_config_from_yaml("ablation: {enabled: false}\n", "r.yaml").ablation.enabled);
}

TEST(AblationConfig, ABadVariantFileNamesItsFileLineKeyAndTheVariant) {
  TempDir dir;
  write_file(dir.file("bad.yaml"), "variant: extended\nextended:\n  leader:\n    rnage: 50\n");
  write_file(dir.file("r.yaml"), "ablation:\n  variants:\n    - {name: bad, config: bad.yaml}\n");
  const StudyConfig c = load_study_config(dir.file("r.yaml"));
  try {
    check_ablation_variants(c);
    ADD_FAILURE() << "a misspelt key in a variant file";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), dir.file("bad.yaml") + ":4: unknown key 'extended.leader.rnage' (ablation variant 'bad' of " +
                                         dir.file("r.yaml") + ")");
  }
}

TEST(AblationSteps, TheRunsOwnFusionConfigIsReusedAndNoisyFamiliesArePredictedOnce) {
  const StudyConfig c = load_study_config(source_dir() + "/configs/run_ablation.yaml");
  const auto files = ablation_files(c, "/o");
  ASSERT_EQ(files.size(), 6u);
  EXPECT_FALSE(files[0].reuses_run);
  EXPECT_EQ(files[0].model, "/o/ablation/paper.fusion.json");
  for (int i = 1; i < 5; ++i) EXPECT_FALSE(files[i].reuses_run) << i;
  EXPECT_TRUE(files[5].reuses_run);  // fusion.yaml is the run's fusion.config
  EXPECT_EQ(files[5].model, "/o/models/fusion.json");
  EXPECT_EQ(files[5].evaluation, "/o/evaluation/fused");
  EXPECT_EQ(files[5].evaluation_noisy, "/o/ablation/extended.eval_noisy");
  std::vector<StudyStep> steps;
  append_ablation_steps(c, "/o", steps);
  // predict-noisy; 5 trained variants x 5 steps; the reused one: fuse-noisy + evaluate-noisy.
  ASSERT_EQ(steps.size(), 1u + 25u + 2u);
  auto has = [](const StudyStep& s, const std::vector<std::string>& seq) {
    return std::search(s.args.begin(), s.args.end(), seq.begin(), seq.end()) != s.args.end();
  };
  EXPECT_EQ(steps[0].name, "ablation-predict-noisy");
  EXPECT_TRUE(has(steps[0], {"--checkpoint", "/o/models/context_net.json", "--samples", "/o/ablation/eval_noisy.jsonl"}));
  EXPECT_EQ(steps[1].name, "ablation-paper-train-fusion");
  EXPECT_TRUE(has(steps[1], {"--baseline", "/o/predictions/baseline_train_heldout.jsonl", "--config",
                             source_dir() + "/configs/fusion_paper.yaml"}));
  EXPECT_TRUE(has(steps[3], {"--out", "/o/ablation/paper.eval"}));
  EXPECT_EQ(steps[3].outputs, (std::vector<std::string>{"/o/ablation/paper.eval/timing.json"}));
  EXPECT_TRUE(has(steps[4], {"--baseline", "/o/ablation/baseline_eval_noisy.jsonl"}));
  EXPECT_EQ(steps[26].name, "ablation-extended-fuse-noisy");
  EXPECT_TRUE(has(steps[26], {"--model", "/o/models/fusion.json"}));
  // --quick's (and fusion.epochs') epochs reach every variant.
  StudyConfig q = c.quick_variant();
  steps.clear();
  append_ablation_steps(q, "/o", steps);
  EXPECT_TRUE(has(steps[1], {"--epochs", "5"}));
  // No noisy families: 3 steps per trained variant, none for the reused one.
  q.ablation.noisy_families.clear();
  steps.clear();
  append_ablation_steps(q, "/o", steps);
  EXPECT_EQ(steps.size(), 15u);
}

TEST(AblationReport, CellsAreTableOneOfEachEvaluationAndMissingOnesAreNA) {
  TempDir dir;
  const std::string out = dir.path().string();
  write_file(dir.file("r.yaml"), "ablation:\n  variants:\n    - {name: a, config: a.yaml}\n"
                                 "    - {name: b, config: b.yaml}\n  noisy_families: [n]\n");
  const StudyConfig c = load_study_config(dir.file("r.yaml"));
  fs::create_directories(out + "/ablation/a.eval");  // b's evaluations and a's noisy one are missing
  write_file(out + "/ablation/a.eval/metrics.json", R"({"groups":{
    "all":{"count":10,"table1":{"baseline":{"ade":1.0},"fused":{"ade":0.9},
           "relative_improvement":{"ade":{"estimate":0.1,"ci_low":0.05,"ci_high":0.125}}}},
    "decel":{"count":4,"table1":{"baseline":{"ade":2.0},"fused":{"ade":2.2},
             "relative_improvement":{"ade":{"estimate":-0.1,"ci_low":-0.2,"ci_high":0.0}}}},
    "left":{"count":0,"table1":{"relative_improvement":{"ade":null}}}}})");
  const auto tables = read_ablation_tables(c, out);
  ASSERT_EQ(tables.size(), 2u);
  EXPECT_EQ(tables[0].data, "clean");
  EXPECT_EQ(tables[0].groups, (std::vector<std::string>{"all", "cv", "accel", "decel", "left", "right", "stationary"}));
  const AblationCell& all = tables[0].cells[0][0];
  EXPECT_EQ(all.count, 10);
  EXPECT_EQ(all.estimate, 0.1);
  EXPECT_EQ(all.high, 0.125);
  EXPECT_EQ(all.fused_ade, 0.9);
  EXPECT_EQ(ablation_cell_text(all), "10.00 [5.00, 12.50]");
  EXPECT_EQ(ablation_cell_text(tables[0].cells[0][3]), "-10.00 [-20.00, 0.00]");
  EXPECT_EQ(ablation_cell_text(tables[0].cells[0][4]), "n/a");  // no left samples
  EXPECT_TRUE(std::isnan(tables[0].cells[1][0].estimate));       // b not evaluated
  EXPECT_TRUE(std::isnan(tables[1].cells[0][0].estimate));
  const auto m = ablation_metrics(tables);
  EXPECT_EQ(m.at("ablation.clean.a.decel.ci_low"), -0.2);
  EXPECT_EQ(m.count("ablation.clean.b.all.ade_improvement"), 0u);
  EXPECT_EQ(m.size(), 6u);  // a: all and decel, three numbers each
  const auto j = ablation_json(c, tables);
  EXPECT_EQ(j["format"], kAblationFormat);
  EXPECT_EQ(j["tables"][0]["rows"][0]["groups"]["decel"]["baseline_ade"], 2.0);
  EXPECT_EQ(j["tables"][1]["rows"][1]["groups"]["all"]["estimate"], nullptr);
}

}  // namespace
}  // namespace trajfuse::sim
