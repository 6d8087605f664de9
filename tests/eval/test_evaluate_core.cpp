// The evaluation core and its fast readers on the hand-built fixture
// (tests/eval/test_evaluate_fixture.hpp derives every expected number).
#include <gtest/gtest.h>

#include "eval/evaluation.hpp"
#include "eval/evaluation_input.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/mode_candidates.hpp"
#include "tests/eval/test_evaluate_fixture.hpp"
#include "tests/support/test_support.hpp"

namespace trajfuse {
namespace {

struct Loaded {
  test::TempDir dir;
  SampleSet samples;
  PredictionSet baseline;
  FusedSet fused;
  Loaded(const std::string& s = test::fixture_samples(), const std::string& b = test::fixture_baseline(),
         const std::string& f = test::fixture_fused()) {
    test::write_file(dir.file("s.jsonl"), s);
    test::write_file(dir.file("b.jsonl"), b);
    test::write_file(dir.file("f.jsonl"), f);
    samples = read_eval_samples(dir.file("s.jsonl"));
    baseline = read_prediction_set("baseline", dir.file("b.jsonl"));
    fused = read_fused_set(dir.file("f.jsonl"));
  }
  Evaluation run(const EvalConfig& c = {}) const {
    return evaluate_fusion(samples, baseline, fused, PredictorConfig{}, c);
  }
};

std::size_t row_of(const Evaluation& ev, const std::string& id) {
  for (std::size_t i = 0; i < ev.table.rows(); ++i) {
    if (ev.table.ids[i] == id) return i;
  }
  throw std::runtime_error("no row " + id);
}

double cell(const Evaluation& ev, const std::string& id, const std::string& col) {
  return ev.table.column(col)[row_of(ev, id)];
}

const GroupSummary& group(const Evaluation& ev, const std::string& name) {
  for (const auto& g : ev.groups) {
    if (g.name == name) return g;
  }
  throw std::runtime_error("no group " + name);
}

TEST(EvaluateFusion, RegimesComeFromTheLabelOrTheTruth) {
  const Evaluation ev = Loaded().run();
  EXPECT_EQ(ev.table.regimes[row_of(ev, "a")], Regime::kAccel);  // labelled from the truth
  EXPECT_EQ(ev.table.regimes[row_of(ev, "b")], Regime::kStationary);  // given
  EXPECT_EQ(group(ev, "accel").count, 1u);
  EXPECT_EQ(group(ev, "stationary").count, 1u);
  EXPECT_EQ(group(ev, "cv").count, 0u);
  EXPECT_TRUE(std::isnan(group(ev, "cv").mean(ev.table, "fused_ade")));
}

TEST(EvaluateFusion, PerCandidateErrorsMatchTheHandDerivation) {
  const Evaluation ev = Loaded().run();
  EXPECT_NEAR(cell(ev, "a", "baseline_ade"), 2.5, 1e-12);
  EXPECT_NEAR(cell(ev, "a", "accel_ade"), 0.0, 1e-12);
  EXPECT_NEAR(cell(ev, "a", "accel_fde"), 0.0, 1e-12);
  for (const char* m : {"cv", "decel", "left", "right"}) {
    EXPECT_NEAR(cell(ev, "a", std::string(m) + "_ade"), test::kMeanT2, 1e-12) << m;
    EXPECT_NEAR(cell(ev, "a", std::string(m) + "_fde"), 6.75, 1e-12) << m;
    EXPECT_NEAR(cell(ev, "b", std::string(m) + "_ade"), 1.0, 1e-12) << m;
  }
  EXPECT_NEAR(cell(ev, "b", "accel_ade"), test::kAccelAdeB, 1e-12);
  EXPECT_NEAR(cell(ev, "b", "accel_fde"), 5.75, 1e-12);
  EXPECT_NEAR(cell(ev, "a", "fused_ade"), 0.5, 1e-12);
  EXPECT_NEAR(cell(ev, "b", "fused_fde"), 0.5, 1e-12);
}

TEST(EvaluateFusion, WeightedMeanCandidateUsesTheModeProbabilities) {
  const Evaluation ev = Loaded().run();
  const double pi_accel = test::fixture_pi(1);
  // A: C_bar = pi_accel * truth, error (1 - pi_accel) 0.75 t^2.
  EXPECT_NEAR(cell(ev, "a", "cbar_ade"), (1 - pi_accel) * test::kMeanT2, 1e-12);
  EXPECT_NEAR(cell(ev, "a", "cbar_fde"), (1 - pi_accel) * 6.75, 1e-12);
  // B: error 1 - pi_accel 0.75 t^2 (always positive: pi_accel 6.75 < 1).
  EXPECT_NEAR(cell(ev, "b", "cbar_ade"), 1 - pi_accel * test::kMeanT2, 1e-12);
  for (int m = 0; m < 5; ++m) {
    EXPECT_NEAR(cell(ev, "a", "pi_" + std::string(kModeNames[m])), test::fixture_pi(m), 1e-12);
  }
}

TEST(EvaluateFusion, OraclesBreakTiesTowardsTheLowestCandidate) {
  const Evaluation ev = Loaded().run();
  // A: Accel is exact. B: baseline, CV, Decel, Left, Right all have ADE 1.
  EXPECT_EQ(cell(ev, "a", "kstar_accel"), 1.0);
  EXPECT_EQ(cell(ev, "b", "kstar_baseline"), 1.0);
  EXPECT_EQ(cell(ev, "b", "kstar_cv"), 0.0);
  EXPECT_NEAR(cell(ev, "b", "oracle_ekf_ade"), 1.0, 1e-12);   // CV (first of the tied EKF modes)
  EXPECT_NEAR(cell(ev, "b", "oracle_all_fde"), 1.0, 1e-12);
  EXPECT_EQ(cell(ev, "b", "ekf_beats_baseline"), 0.0);  // a tie is not a win
  EXPECT_EQ(cell(ev, "a", "ekf_beats_baseline"), 1.0);
  EXPECT_EQ(cell(ev, "b", "fused_beats_baseline"), 1.0);
}

TEST(EvaluateFusion, AggregatesAreHandDerivedMeans) {
  const Evaluation ev = Loaded().run();
  const GroupSummary& all = group(ev, "all");
  const ScoreTable& t = ev.table;
  EXPECT_EQ(all.count, 2u);
  EXPECT_NEAR(all.mean(t, "baseline_ade"), 1.75, 1e-12);
  EXPECT_NEAR(all.mean(t, "fused_ade"), 0.5, 1e-12);
  EXPECT_NEAR(all.mean(t, "oracle_ekf_ade"), 0.5, 1e-12);
  EXPECT_NEAR(all.mean(t, "oracle_all_ade"), 0.5, 1e-12);
  EXPECT_NEAR(all.mean(t, "kstar_baseline"), 0.5, 1e-12);
  EXPECT_NEAR(all.mean(t, "kstar_accel"), 0.5, 1e-12);
  EXPECT_NEAR(all.mean(t, "kstar_cv"), 0.0, 1e-12);
  EXPECT_NEAR(all.mean(t, "w_baseline"), 0.75, 1e-12);
  EXPECT_NEAR(all.mean(t, "w_cv"), 0.05, 1e-12);
  EXPECT_NEAR(all.mean(t, "ekf_beats_baseline"), 0.5, 1e-12);
  EXPECT_NEAR(all.mean(t, "fused_beats_baseline"), 1.0, 1e-12);
  // Multimodal: A misses at k = 1 (2.5 m everywhere) but not at k = 5 (0.2 m).
  EXPECT_NEAR(all.mean(t, "baseline_minade_1"), 1.75, 1e-12);
  EXPECT_NEAR(all.mean(t, "baseline_minade_5"), 0.6, 1e-12);
  EXPECT_NEAR(all.mean(t, "baseline_minfde_5"), 0.6, 1e-12);
  EXPECT_NEAR(all.mean(t, "baseline_miss_1"), 0.5, 1e-12);
  EXPECT_NEAR(all.mean(t, "baseline_miss_5"), 0.0, 1e-12);
  EXPECT_NEAR(all.mean(t, "fused_miss"), 0.0, 1e-12);
}

TEST(EvaluateFusion, RelativeImprovementAndItsBootstrapInterval) {
  const Evaluation ev = Loaded().run();
  // Resamples {A,A}: 1 - 0.5/2.5 = 0.8; {A,B}: 1 - 1/3.5; {B,B}: 1 - 0.5/1 = 0.5.
  // Each extreme has probability 1/4, so the 95 % interval is [0.5, 0.8].
  const auto& ade = group(ev, "all").comparisons.at(0).ade;
  ASSERT_TRUE(ade.has_value());
  EXPECT_NEAR(ade->estimate, 1 - 1.0 / 3.5, 1e-12);
  EXPECT_NEAR(ade->low, 0.5, 1e-12);
  EXPECT_NEAR(ade->high, 0.8, 1e-12);
  // One sample: every resample is that sample.
  const auto& accel = group(ev, "accel").comparisons.at(0).ade;
  ASSERT_TRUE(accel.has_value());
  EXPECT_NEAR(accel->low, 0.8, 1e-12);
  EXPECT_NEAR(accel->high, 0.8, 1e-12);
  EXPECT_FALSE(group(ev, "left").comparisons.at(0).ade.has_value());
}

TEST(EvaluateFusion, MissingAndUnknownIdsNameFileAndLine) {
  Loaded ok;
  FusedSet fused = ok.fused;
  fused.records.pop_back();
  fused.file.lines.pop_back();
  try {
    evaluate_fusion(ok.samples, ok.baseline, fused, PredictorConfig{}, EvalConfig{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no record for sample 'b'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("s.jsonl:3"), std::string::npos) << e.what();
  }
  PredictionSet extra = ok.baseline;
  extra.records.push_back(extra.records.front());
  extra.records.back().id = "zzz";
  extra.file.lines.push_back(9);
  try {
    evaluate_fusion(ok.samples, extra, ok.fused, PredictorConfig{}, EvalConfig{});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.jsonl:9: id 'zzz' is not in the samples"), std::string::npos) << e.what();
  }
}

TEST(EvaluateFusion, FusedBaselineMustMatchTheBaselineFile) {
  std::string f = test::fixture_fused();
  const std::string wrong = test::accel_points(2.5 + 1e-3);
  f.replace(f.find(test::accel_points(2.5)), test::accel_points(2.5).size(), wrong);
  Loaded bad(test::fixture_samples(), test::fixture_baseline(), f);
  try {
    bad.run();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("f.jsonl:1: field 'baseline' differs"), std::string::npos) << e.what();
  }
}

TEST(EvaluateFusion, WeightsMustSumToOne) {
  std::string f = test::fixture_fused();
  f.replace(f.find("[1,0,0,0,0,0]"), 13, "[0.9,0,0,0,0,0]");
  Loaded bad(test::fixture_samples(), test::fixture_baseline(), f);
  EXPECT_THROW(bad.run(), InputError);
}

TEST(EvaluatePredictions, ScoresEachFileSideBySide) {
  Loaded in;
  // Second predictor: the truth itself for A, (1, 0.3) for B.
  test::write_file(in.dir.file("p.jsonl"),
                   "{\"id\":\"a\",\"modes\":[" + test::accel_points(0.0) + "]}\n{\"id\":\"b\",\"modes\":[" +
                       test::repeat_point(1, 0.3) + "]}\n");
  std::vector<PredictionSet> sets = {in.baseline, read_prediction_set("good", in.dir.file("p.jsonl"))};
  const Evaluation ev = evaluate_predictions(in.samples, sets, EvalConfig{});
  const GroupSummary& all = group(ev, "all");
  EXPECT_NEAR(all.mean(ev.table, "baseline_ade"), 1.75, 1e-12);
  EXPECT_NEAR(all.mean(ev.table, "baseline_minade_5"), 0.6, 1e-12);
  EXPECT_NEAR(all.mean(ev.table, "good_ade"), 0.15, 1e-12);
  EXPECT_NEAR(all.mean(ev.table, "good_miss_1"), 0.0, 1e-12);
  ASSERT_EQ(all.comparisons.size(), 1u);
  EXPECT_EQ(all.comparisons[0].reference, "baseline");
  EXPECT_NEAR(all.comparisons[0].ade->estimate, 1 - 0.15 / 1.75, 1e-12);
}

TEST(FastReader, AgreesWithTheFullSampleParser) {
  // Fields evaluation skips (neighbours, map, strings with brackets and
  // escaped quotes) must not disturb the fields it reads.
  const std::string line = test::fixture_samples().substr(0, test::fixture_samples().find('\n'));
  const EvalSample fast = parse_eval_sample(line);
  const Sample full = sample_from_json(nlohmann::json::parse(line));
  EXPECT_EQ(fast.id, full.id);
  EXPECT_EQ(fast.dt, full.dt);
  ASSERT_EQ(fast.history.size(), full.history.size());
  ASSERT_EQ(fast.future.size(), full.future.size());
  for (std::size_t i = 0; i < fast.future.size(); ++i) EXPECT_EQ(fast.future[i], full.future[i]);
  EXPECT_EQ(fast.regime, full.regime);
}

TEST(FastReader, DecodesEscapesInIds) {
  EXPECT_EQ(parse_eval_sample("{\"id\":\"a\\\"b\\u00e9\\n\",\"history\":[],\"future\":[]}").id, "a\"b\xc3\xa9\n");
  EXPECT_EQ(parse_eval_sample("{\"id\":17,\"history\":[],\"future\":[]}").id, "17");
}

TEST(FastReader, RejectsMalformedAndIncompleteRecords) {
  for (const char* bad : {"{\"id\":\"x\",\"history\":[[0,0]],\"future\":[[1,1]]",          // unclosed
                          "{\"id\":\"x\",\"history\":[[0,0]],\"future\":[[1]]}",            // 1-number point
                          "{\"id\":\"x\",\"history\":[[0,0]],\"future\":[[1,1]],\"m\":[1,}", // bad skipped value
                          "{\"id\":\"x\",\"history\":[[0,0]],\"future\":[[1,\"y\"]]}",      // string as number
                          "{\"id\":\"x\",\"history\":[[0,0]]}",                              // no future
                          "{\"id\":\"x\",\"history\":[[0,0]],\"future\":[[1,1e999]]}",      // not finite
                          "{\"id\":\"x\",\"history\":[[0,0]],\"future\":[[1,1]]} x"}) {     // trailing text
    EXPECT_THROW(parse_eval_sample(bad), InputError) << bad;
  }
  EXPECT_THROW(parse_prediction("{\"id\":\"x\",\"modes\":[[[0,0]],[[1,1]]]}"), InputError);  // K=2, no probs
  EXPECT_THROW(parse_prediction("{\"id\":\"x\",\"modes\":[[[0,0]],[[1,1],[2,2]]],\"probs\":[0.5,0.5]}"), InputError);
  EXPECT_THROW(parse_fused_record("{\"id\":\"x\",\"weights\":[1,0],\"fused\":[[0,0]],\"baseline\":[[0,0]]}"), InputError);
}

TEST(FastReader, ErrorsNameFileAndLine) {
  test::TempDir dir;
  test::write_file(dir.file("s.jsonl"), test::fixture_samples() + "{\"id\":\"c\",\"history\":[[0,0]],\"future\":[[0,x]]}\n");
  try {
    read_eval_samples(dir.file("s.jsonl"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.jsonl:4:"), std::string::npos) << e.what();
  }
}

// Sources and scenes are counted from the samples' own fields: two nuScenes
// samples of one scene, one of another, one SUMO sample, one with neither.
TEST(EvaluateCore, CountsSamplesAndScenesPerSource) {
  SampleSet set;
  for (const char* line :
       {R"({"id":"n1","source":"nuscenes","scene":"scene-0001","history":[[0,0]],"future":[[0,0]]})",
        R"({"id":"n2","source":"nuscenes","scene":"scene-0001","history":[[0,0]],"future":[[0,0]]})",
        R"({"id":"n3","source":"nuscenes","scene":"scene-0002","history":[[0,0]],"future":[[0,0]]})",
        R"({"id":"s1","source":"sumo","scene":"highway/1","history":[[0,0]],"future":[[0,0]]})",
        R"({"id":"x","history":[[0,0]],"future":[[0,0]]})"}) {
    set.records.push_back(parse_eval_sample(line));
  }
  const auto sources = count_sources(set);
  ASSERT_EQ(sources.size(), 3u);
  EXPECT_EQ(sources[0].name, "nuscenes");
  EXPECT_EQ(sources[0].samples, 3u);
  EXPECT_EQ(sources[0].scenes, 2u);
  EXPECT_EQ(sources[1].name, "sumo");
  EXPECT_EQ(sources[1].samples, 1u);
  EXPECT_EQ(sources[1].scenes, 1u);
  EXPECT_EQ(sources[2].name, "unknown");
  EXPECT_EQ(sources[2].scenes, 0u);
}

}  // namespace
}  // namespace trajfuse
