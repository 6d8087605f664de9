// Open-loop warning scoring on recorded samples, through `trajfuse evaluate`
// as a real subprocess, on a hand-built scene whose conflict steps are worked
// out in the comments (ego 4.084 x 1.730 m at 10 m/s along +x, margin 0.3).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eval/evaluation_input.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

std::string pts(const std::vector<std::pair<double, double>>& p) {
  std::string s = "[";
  for (std::size_t i = 0; i < p.size(); ++i) {
    s += (i ? "," : "") + std::string("[") + std::to_string(p[i].first) + "," + std::to_string(p[i].second) + "]";
  }
  return s + "]";
}

// k = 1..n (future) or k = -(n-1)..0 (history) of x0 + vx k dt, y.
std::vector<std::pair<double, double>> line(double x0, double step, double y, int from, int to) {
  std::vector<std::pair<double, double>> p;
  for (int k = from; k <= to; ++k) p.emplace_back(x0 + step * k, y);
  return p;
}

std::string sample(const std::string& agent, double t, const std::string& history, const std::string& future,
                   const std::string& ego_future, const std::string& extra = "") {
  return "{\"id\":\"s/" + agent + "/" + std::to_string(static_cast<int>(t * 1000)) +
         "\",\"source\":\"test\",\"scene\":\"s\",\"agent\":\"" + agent + "\",\"t\":" + std::to_string(t) +
         ",\"dt\":0.5,\"history\":" + history + ",\"future\":" + future + ",\"heading\":0,\"size\":[4.5,1.8]," +
         "\"neighbors\":[],\"map\":[],\"ego_future\":" + ego_future + extra + ",\"regime\":\"\"}\n";
}

// The scene at t = 0 (ego at x = 0) and t = 0.5 (ego at x = 5):
//  - "lead" stands at (25, 0). True conflict (inflated half lengths 2.342 +
//    2.55 = 4.892): t = 0: 25 - 5 k <= 4.892 -> step 5; t = 0.5: 20 - 5 k <=
//    4.892 -> step 4. One event starting at t = 0; its first overlap at 2.5 s.
//  - "side" drives alongside at y = 3.5 (half widths 1.165 + 1.2 < 3.5): never.
//  - "ego" is the ego itself (skipped), "far" is 200 m away (skipped), "none"
//    has no ego future.
// Predictions file p: "lead" drives away at 20 m/s (never a conflict: missed
// twice), "side" cuts in to y = 1.75 at step 1 (1.75 < 2.365: a false warning
// at both ticks).
struct Scene {
  std::string samples, predictions;
};

Scene scene() {
  const std::string ego0 = pts(line(0, 5, 0, 1, 6)), ego1 = pts(line(5, 5, 0, 1, 6));
  const std::string still = pts(line(25, 0, 0, -7, 0)), still_future = pts(line(25, 0, 0, 1, 6));
  Scene s;
  s.samples += sample("lead", 0.0, still, still_future, ego0,
                      ",\"ego\":\"ego\",\"ego_now\":[0,0],\"ego_heading\":0,\"ego_size\":[4.084,1.730]");
  s.samples += sample("side", 0.0, pts(line(0, 5, 3.5, -7, 0)), pts(line(0, 5, 3.5, 1, 6)), ego0);
  s.samples += sample("ego", 0.0, pts(line(0, 5, 0, -7, 0)), ego0, ego0, ",\"ego\":\"ego\"");
  s.samples += sample("far", 0.0, pts(line(200, 0, 0, -7, 0)), pts(line(200, 0, 0, 1, 6)), ego0);
  s.samples += sample("none", 0.0, pts(line(0, 5, -3.5, -7, 0)), pts(line(0, 5, -3.5, 1, 6)), "null");
  // t = 0.5: no ego pose given, extrapolated back from the future: 2 (10, 0) - (15, 0) = (5, 0).
  s.samples += sample("lead", 0.5, still, still_future, ego1);
  s.samples += sample("side", 0.5, pts(line(5, 5, 3.5, -7, 0)), pts(line(5, 5, 3.5, 1, 6)), ego1);
  auto pred = [](const std::string& id, const std::string& traj) {
    return "{\"id\":\"" + id + "\",\"modes\":[" + traj + "]}\n";
  };
  std::vector<std::pair<double, double>> cut = {{5, 1.75}, {10, 0}, {15, 0}, {20, 0}, {25, 0}, {30, 0}};
  std::vector<std::pair<double, double>> cut1 = {{10, 1.75}, {15, 0}, {20, 0}, {25, 0}, {30, 0}, {35, 0}};
  s.predictions += pred("s/lead/0", pts(line(25, 10, 0, 1, 6)));
  s.predictions += pred("s/side/0", pts(cut));
  s.predictions += pred("s/ego/0", ego0);
  s.predictions += pred("s/far/0", pts(line(200, 0, 0, 1, 6)));
  s.predictions += pred("s/none/0", pts(line(0, 5, -3.5, 1, 6)));
  s.predictions += pred("s/lead/500", pts(line(25, 10, 0, 1, 6)));
  s.predictions += pred("s/side/500", pts(cut1));
  return s;
}

TEST(WarningsOffline, ReaderKeepsTheEgoFields) {
  const std::string line_text = scene().samples.substr(0, scene().samples.find('\n'));
  const EvalSample s = parse_eval_sample(line_text);
  EXPECT_EQ(s.agent, "lead");
  EXPECT_EQ(s.ego, "ego");
  ASSERT_TRUE(s.ego_future.has_value());
  EXPECT_EQ(s.ego_future->size(), 6u);
  ASSERT_TRUE(s.ego_now.has_value());
  ASSERT_TRUE(s.ego_size.has_value());
  EXPECT_DOUBLE_EQ((*s.ego_size)[0], 4.084);
  EXPECT_DOUBLE_EQ(s.length, 4.5);
  const EvalSample none = parse_eval_sample(R"({"id":"x","history":[[0,0]],"future":[[1,0]],"ego_future":null})");
  EXPECT_FALSE(none.ego_future.has_value());
}

TEST(WarningsOffline, EvaluateScoresEveryVariantOnTheHandBuiltScene) {
  test::TempDir dir;
  const Scene sc = scene();
  test::write_file(dir.file("s.jsonl"), sc.samples);
  test::write_file(dir.file("p.jsonl"), sc.predictions);
  const auto r = test::run_cli("evaluate --samples " + dir.file("s.jsonl") + " --predictions p=" + dir.file("p.jsonl") +
                               " --out " + dir.file("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = nlohmann::json::parse(test::read_file(dir.file("out/metrics.json")));
  const auto& w = m.at("warnings");
  EXPECT_EQ(w["samples_with_ego_future"], 6);
  EXPECT_EQ(w["skipped_self"], 1);
  EXPECT_EQ(w["skipped_out_of_radius"], 1);
  EXPECT_EQ(w["scored_ticks"], 4);
  EXPECT_EQ(w["ego_pose_extrapolated"], 3);
  EXPECT_EQ(w["egos"], 1);
  // Two distinct ego ticks of 0.5 s.
  EXPECT_DOUBLE_EQ(w["ego_hours"].get<double>(), 1.0 / 3600.0);
  const auto& v = w["variants"];
  std::vector<std::string> names;
  for (auto it = v.begin(); it != v.end(); ++it) names.push_back(it.key());
  EXPECT_EQ(names.size(), 4u);
  // Constant velocity keeps "lead" standing and "side" in its lane: both lead
  // ticks warned, the event caught at its first tick, lead 0 + 5 x 0.5 - 0 = 2.5 s.
  for (const char* exact : {"cv", "oracle"}) {
    SCOPED_TRACE(exact);
    EXPECT_EQ(v[exact]["tp"], 2);
    EXPECT_EQ(v[exact]["tn"], 2);
    EXPECT_EQ(v[exact]["fp"], 0);
    EXPECT_EQ(v[exact]["fn"], 0);
    EXPECT_EQ(v[exact]["events"], 1);
    EXPECT_EQ(v[exact]["caught"], 1);
    EXPECT_DOUBLE_EQ(v[exact]["lead_time_s"]["median"].get<double>(), 2.5);
    EXPECT_DOUBLE_EQ(v[exact]["recall"].get<double>(), 1.0);
  }
  // C_bar of a standing car drifts at most pi_accel x 4.69 m (< 0.5 m) ahead:
  // still step 5 / 4; of the side car it stays in its lane (left and right cancel).
  EXPECT_EQ(v["ekf_mean"]["tp"], 2);
  EXPECT_EQ(v["ekf_mean"]["fp"], 0);
  // p misses both lead ticks and warns falsely at both side ticks: 2 / (1/3600 h).
  EXPECT_EQ(v["p"]["tp"], 0);
  EXPECT_EQ(v["p"]["fn"], 2);
  EXPECT_EQ(v["p"]["fp"], 2);
  EXPECT_EQ(v["p"]["caught"], 0);
  EXPECT_DOUBLE_EQ(v["p"]["false_warnings_per_hour"].get<double>(), 7200.0);
  EXPECT_TRUE(v["p"]["lead_time_s"]["median"].is_null());

  const std::string md = test::read_file(dir.file("out/report.md"));
  EXPECT_NE(md.find("## Collision warnings"), std::string::npos);
  EXPECT_NE(md.find("| p |"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir.file("out/figures/warning_lead_times.svg")));
  const std::string html = test::read_file(dir.file("out/report.html"));
  EXPECT_NE(html.find("Lead time of caught events"), std::string::npos);
}

TEST(WarningsOffline, FusionEvaluationScoresBaselineAndFused) {
  // Baseline = p's single mode; the fused output copies it (w_0 = 1), so both
  // score exactly as p does above: 0 TP, 2 FN, 2 FP.
  test::TempDir dir;
  const Scene sc = scene();
  std::string fused;
  std::size_t start = 0;
  while (start < sc.predictions.size()) {
    const std::size_t end = sc.predictions.find('\n', start);
    const auto j = nlohmann::json::parse(sc.predictions.substr(start, end - start));
    fused += nlohmann::json{{"id", j["id"]}, {"weights", {1, 0, 0, 0, 0, 0}}, {"fused", j["modes"][0]},
                            {"baseline", j["modes"][0]}}.dump() + "\n";
    start = end + 1;
  }
  test::write_file(dir.file("s.jsonl"), sc.samples);
  test::write_file(dir.file("b.jsonl"), sc.predictions);
  test::write_file(dir.file("f.jsonl"), fused);
  const auto r = test::run_cli("evaluate --samples " + dir.file("s.jsonl") + " --baseline " + dir.file("b.jsonl") +
                               " --fused " + dir.file("f.jsonl") + " --out " + dir.file("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // ordered_json: the variants' order in the file is the report order.
  const auto m = nlohmann::ordered_json::parse(test::read_file(dir.file("out/metrics.json")));
  const auto& v = m.at("warnings").at("variants");
  std::vector<std::string> names;
  for (auto it = v.begin(); it != v.end(); ++it) names.push_back(it.key());
  EXPECT_EQ(names, (std::vector<std::string>{"cv", "ekf_mean", "baseline", "fused", "oracle"}));
  for (const char* name : {"baseline", "fused"}) {
    SCOPED_TRACE(name);
    EXPECT_EQ(v[name]["tp"], 0);
    EXPECT_EQ(v[name]["fn"], 2);
    EXPECT_EQ(v[name]["fp"], 2);
  }
  EXPECT_EQ(v["oracle"]["caught"], 1);
}

TEST(WarningsOffline, WithoutEgoFuturesTheReportSaysSoInOneLine) {
  test::TempDir dir;
  std::string samples, preds;
  for (const char* id : {"a", "b"}) {
    samples += "{\"id\":\"" + std::string(id) + "\",\"history\":[[0,0],[1,0]],\"future\":[[2,0],[3,0]],\"ego_future\":null}\n";
    preds += "{\"id\":\"" + std::string(id) + "\",\"modes\":[[[2,0],[3,0]]]}\n";
  }
  test::write_file(dir.file("s.jsonl"), samples);
  test::write_file(dir.file("p.jsonl"), preds);
  const auto r = test::run_cli("evaluate --samples " + dir.file("s.jsonl") + " --predictions p=" + dir.file("p.jsonl") +
                               " --out " + dir.file("out"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto m = nlohmann::json::parse(test::read_file(dir.file("out/metrics.json")));
  EXPECT_TRUE(m.at("warnings").is_null());
  const std::string md = test::read_file(dir.file("out/report.md"));
  EXPECT_NE(md.find("No sample carries an ego future: collision warnings were not scored."), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir.file("out/figures/warning_lead_times.svg")));
}

TEST(WarningsOffline, BadEgoFieldIsExit2NamingFileAndLine) {
  test::TempDir dir;
  std::string s = scene().samples;
  s += sample("bad", 1.0, pts(line(0, 1, 0, -7, 0)), pts(line(0, 1, 0, 1, 6)), pts(line(0, 1, 0, 1, 6)),
              ",\"ego_size\":[4]");
  test::write_file(dir.file("s.jsonl"), s);
  test::write_file(dir.file("p.jsonl"), scene().predictions);
  const auto r = test::run_cli("evaluate --samples " + dir.file("s.jsonl") + " --predictions p=" + dir.file("p.jsonl") +
                               " --out " + dir.file("out"));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("s.jsonl:8"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ego_size"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir.file("out/metrics.json")));
}

}  // namespace
}  // namespace trajfuse
