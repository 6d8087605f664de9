// `trajfuse evaluate` end to end on the hand-built fixture: metrics.json
// values, per_sample.csv rows against the metrics.json aggregates,
// determinism, self-contained HTML, and bad input exiting 2.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tests/eval/test_evaluate_fixture.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

struct EvalRun {
  test::TempDir dir;
  test::CommandResult result;
  explicit EvalRun(const std::string& extra = "", const std::string& fused = test::fixture_fused()) {
    test::write_file(dir.file("s.jsonl"), test::fixture_samples());
    test::write_file(dir.file("b.jsonl"), test::fixture_baseline());
    test::write_file(dir.file("f.jsonl"), fused);
    result = test::run_cli("evaluate --samples " + dir.file("s.jsonl") + " --baseline " + dir.file("b.jsonl") +
                           " --fused " + dir.file("f.jsonl") + " --out " + dir.file("out") + " --config " +
                           test::source_dir() + "/configs/eval.yaml " + extra);
  }
  nlohmann::json metrics() const { return nlohmann::json::parse(test::read_file(dir.file("out/metrics.json"))); }
};

// per_sample.csv as rows of column -> text (ids here have no commas or quotes).
std::vector<std::map<std::string, std::string>> read_csv(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream hs(line);
  for (std::string h; std::getline(hs, h, ',');) header.push_back(h);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::map<std::string, std::string> row;
    std::size_t c = 0;
    for (std::string v; std::getline(ls, v, ',');) row[header.at(c++)] = v;
    EXPECT_EQ(c, header.size());
    rows.push_back(row);
  }
  return rows;
}

TEST(EvaluateCli, WritesEveryOutputAndASummary) {
  EvalRun run;
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  for (const char* f : {"metrics.json", "per_sample.csv", "report.md", "report.html", "timing.json",
                        "figures/mode_probabilities.svg", "figures/regime_ade.svg", "figures/ade_cdf.svg",
                        "figures/example_accel_1.svg", "figures/example_stationary_1.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(run.dir.file(std::string("out/") + f))) << f;
  }
  // One example a sample here: regimes with one sample get one plot.
  EXPECT_FALSE(std::filesystem::exists(run.dir.file("out/figures/example_accel_2.svg")));
  EXPECT_NE(run.result.out.find("Table 1"), std::string::npos);
  EXPECT_NE(run.result.out.find("report.html"), std::string::npos);
}

TEST(EvaluateCli, MetricsJsonHoldsTheHandDerivedTables) {
  EvalRun run;
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  const auto m = run.metrics();
  EXPECT_EQ(m["format"], "trajfuse.metrics/1");
  EXPECT_EQ(m["samples"], 2);
  EXPECT_EQ(m["inputs"].size(), 3u);
  EXPECT_EQ(m["inputs"][0]["sha256"].get<std::string>().size(), 64u);
  EXPECT_EQ(m["seeds"]["bootstrap"], 0);
  const auto& all = m["groups"]["all"];
  EXPECT_NEAR(all["table1"]["baseline"]["ade"].get<double>(), 1.75, 1e-12);
  EXPECT_NEAR(all["table1"]["fused"]["fde"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(all["table1"]["relative_improvement"]["ade"]["ci_low"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(all["table3"]["oracle_all"]["ade"].get<double>(), 0.5, 1e-12);
  EXPECT_EQ(all["table4"][0]["candidate"], "baseline");
  EXPECT_NEAR(all["table4"][0]["oracle_share"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(all["table4"][0]["mean_weight"].get<double>(), 0.75, 1e-12);
  EXPECT_NEAR(all["beats_baseline"]["some_ekf_candidate"].get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(all["mode_probability_groups"]["turning"].get<double>(),
              test::fixture_pi(3) + test::fixture_pi(4), 1e-12);
  EXPECT_NEAR(all["multimodal"]["baseline"]["top_k"][1]["min_ade"].get<double>(), 0.6, 1e-12);
  EXPECT_EQ(all["multimodal"]["baseline"]["modes"], 2);
  EXPECT_EQ(m["groups"]["left"]["count"], 0);
  EXPECT_TRUE(m["groups"]["left"]["table1"]["fused"]["ade"].is_null());
}

TEST(EvaluateCli, EveryPerSampleRowAgreesWithTheAggregates) {
  EvalRun run;
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  const auto rows = read_csv(test::read_file(run.dir.file("out/per_sample.csv")));
  ASSERT_EQ(rows.size(), 2u);
  const auto m = run.metrics();
  for (const auto& [group, gj] : m["groups"].items()) {
    std::map<std::string, double> sums;
    int n = 0;
    for (const auto& row : rows) {
      if (group != "all" && row.at("regime") != group) continue;
      ++n;
      for (const auto& [col, text] : row) {
        if (col != "id" && col != "regime") sums[col] += std::stod(text);
      }
    }
    ASSERT_EQ(gj["count"].get<int>(), n) << group;
    for (const auto& [col, value] : gj["column_means"].items()) {
      if (n == 0) {
        EXPECT_TRUE(value.is_null()) << group << " " << col;
      } else {
        EXPECT_NEAR(value.get<double>(), sums.at(col) / n, 1e-12) << group << " " << col;
      }
    }
    if (n > 0) {  // the tables are the same numbers as the column means
      EXPECT_EQ(gj["table1"]["fused"]["ade"].get<double>(), gj["column_means"]["fused_ade"].get<double>());
      EXPECT_EQ(gj["table4"][2]["ade"].get<double>(), gj["column_means"]["accel_ade"].get<double>());
    }
  }
}

// The report names where its samples came from (issue #9: SUMO and recorded
// data side by side). Fixture: "a" has source "test" and no scene, "b" no source.
TEST(EvaluateCli, ReportNamesTheDataSources) {
  EvalRun run;
  ASSERT_EQ(run.result.exit_code, 0) << run.result.err;
  const auto sources = run.metrics()["sources"];
  ASSERT_EQ(sources.size(), 2u);
  EXPECT_EQ(sources[0]["source"], "test");
  EXPECT_EQ(sources[0]["samples"], 1);
  EXPECT_EQ(sources[0]["scenes"], 0);
  EXPECT_EQ(sources[1]["source"], "unknown");
  const std::string md = test::read_file(run.dir.file("out/report.md"));
  EXPECT_NE(md.find("- data: 1 samples from test, 1 from unknown\n"), std::string::npos) << md.substr(0, 600);
}

TEST(EvaluateCli, SameInputsGiveByteIdenticalOutputs) {
  EvalRun a;
  ASSERT_EQ(a.result.exit_code, 0);
  const std::string d = a.dir.file("");
  const auto again = test::run_cli("evaluate --samples " + d + "s.jsonl --baseline " + d + "b.jsonl --fused " + d +
                                   "f.jsonl --out " + d + "out2 --config " + test::source_dir() + "/configs/eval.yaml");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(d + "out")) {
    if (!entry.is_regular_file()) continue;
    const auto rel = std::filesystem::relative(entry.path(), d + "out").string();
    if (rel == "timing.json") continue;  // timings are the one file allowed to differ
    EXPECT_EQ(test::read_file(entry.path().string()), test::read_file(d + "out2/" + rel)) << rel;
  }
}

TEST(EvaluateCli, HtmlIsSelfContained) {
  EvalRun run;
  ASSERT_EQ(run.result.exit_code, 0);
  const std::string html = test::read_file(run.dir.file("out/report.html"));
  for (const char* banned : {"<script", "<link", "<img", "src=", "href=", "url(", "@import", "@font-face"}) {
    EXPECT_EQ(html.find(banned), std::string::npos) << banned;
  }
  EXPECT_NE(html.find("<svg"), std::string::npos);
  // The only URL is the SVG namespace name, which browsers never fetch.
  std::size_t pos = 0;
  while ((pos = html.find("http", pos)) != std::string::npos) {
    EXPECT_EQ(html.compare(pos, 26, "http://www.w3.org/2000/svg"), 0) << html.substr(pos, 40);
    ++pos;
  }
}

TEST(EvaluateCli, PredictionsVariantScoresFilesSideBySide) {
  EvalRun fixture;
  const std::string d = fixture.dir.file("");
  const auto r = test::run_cli("evaluate --samples " + d + "s.jsonl --predictions base=" + d +
                               "b.jsonl --predictions same=" + d + "b.jsonl --out " + d + "p");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = nlohmann::json::parse(test::read_file(d + "p/metrics.json"));
  EXPECT_EQ(m["kind"], "predictions");
  const auto& preds = m["groups"]["all"]["predictors"];
  ASSERT_EQ(preds.size(), 2u);
  EXPECT_NEAR(preds[1]["ade"].get<double>(), 1.75, 1e-12);
  EXPECT_NEAR(preds[1]["top_k"][0]["miss_rate"].get<double>(), 0.5, 1e-12);
  // Identical files: zero improvement with a zero-width interval.
  EXPECT_NEAR(m["groups"]["all"]["comparisons"][0]["ade"]["ci_high"].get<double>(), 0.0, 1e-12);
}

TEST(EvaluateCli, BadInputExitsTwoWithOneLineNamingTheRecord) {
  EvalRun run("", test::fixture_fused() + "{\"id\":\"c\",\"weights\":[1,0,0,0,0,0],\"fused\":[[0,0]]\n");
  EXPECT_EQ(run.result.exit_code, 2);
  EXPECT_NE(run.result.err.find("f.jsonl:3:"), std::string::npos) << run.result.err;
  EXPECT_EQ(std::count(run.result.err.begin(), run.result.err.end(), '\n'), 1) << run.result.err;
  EXPECT_FALSE(std::filesystem::exists(run.dir.file("out/metrics.json")));
}

TEST(EvaluateCli, UsageErrorsExitTwo) {
  test::TempDir dir;
  test::write_file(dir.file("s.jsonl"), test::fixture_samples());
  EXPECT_EQ(test::run_cli("evaluate --samples " + dir.file("s.jsonl") + " --out " + dir.file("o")).exit_code, 2);
  EXPECT_EQ(test::run_cli("evaluate --samples " + dir.file("s.jsonl") + " --fused x --out " + dir.file("o")).exit_code, 2);
  EXPECT_EQ(test::run_cli("evaluate --samples " + dir.file("s.jsonl") + " --predictions nofile --out " + dir.file("o")).exit_code, 2);
}

}  // namespace
}  // namespace trajfuse
