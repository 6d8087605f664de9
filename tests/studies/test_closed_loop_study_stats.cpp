// Aggregation of hand-built closed-loop run folders: totals, per-100-km
// rates, SSM extremes, missing runs, events and the paired seed bootstrap,
// every expected number worked out by hand from the fixture.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "predictor/errors.hpp"
#include "studies/closed_loop_study_runs.hpp"
#include "studies/closed_loop_study_stats.hpp"
#include "tests/studies/test_closed_loop_study_fixture.hpp"

namespace trajfuse::sim {
namespace {

using namespace test;
using trajfuse::test::TempDir;

StudyScoring study_scoring() {
  StudyScoring s;
  s.tick = 0.5;
  s.warnings.warn_ttc = 3.0;
  s.bootstrap_resamples = 2000;
  s.bootstrap_seed = 7;
  s.bootstrap_confidence = 0.95;
  return s;
}

std::vector<RunRecord> read_all(const std::vector<std::string>& dirs) {
  std::vector<RunRecord> runs;
  for (const auto& d : dirs) runs.push_back(read_run_folder(d));
  return runs;
}

const nlohmann::ordered_json& result(const nlohmann::ordered_json& j, const std::string& variant) {
  for (const auto& r : j["results"]) {
    if (r["variant"] == variant) return r;
  }
  throw std::runtime_error("no result for " + variant);
}

TEST(ClosedLoopStudyStats, RatesPerHundredKmAreSummedCountsOverSummedDistance) {
  TempDir dir;
  FakeRun a;
  a.seed = 1, a.distance_m = 10000.0, a.collisions = 2, a.collisions_all = 3, a.hard_brakes = 4, a.progress_m = 9000;
  FakeRun b = a;
  b.seed = 2, b.distance_m = 5000.0, b.collisions = 1, b.collisions_all = 1, b.hard_brakes = 2, b.progress_m = 4000;
  b.egos = 2;
  const auto runs = read_all({write_fake_run(dir.path(), a), write_fake_run(dir.path(), b)});
  const auto agg = aggregate_study(runs, {"conflict_test"}, {"cv"}, {1, 2}, study_scoring());
  const auto j = closed_loop_json(agg);
  const auto& r = result(j, "cv");
  // 3 collisions over 15 km = 20 per 100 km; 6 hard brakes = 40; 4 of all pairs = 26.67.
  EXPECT_EQ(r["collisions"], 3);
  EXPECT_DOUBLE_EQ(r["collisions_per_100km"].get<double>(), 20.0);
  EXPECT_DOUBLE_EQ(r["hard_brakes_per_100km"].get<double>(), 40.0);
  EXPECT_NEAR(r["collisions_all_per_100km"].get<double>(), 4.0 / 15.0 * 100.0, 1e-12);
  EXPECT_DOUBLE_EQ(r["ego_distance_m"].get<double>(), 15000.0);
  EXPECT_EQ(r["egos"], 3);
  // Each run's progress is a mean per ego: 9000 x 1 + 4000 x 2 over 3 egos.
  EXPECT_DOUBLE_EQ(r["progress_m_per_ego"].get<double>(), 17000.0 / 3.0);
  EXPECT_EQ(r["predicted_agents"]["full"], 200);
  EXPECT_EQ(r["runs"], 2);
  EXPECT_TRUE(j["failed_runs"].empty());
  EXPECT_EQ(j["format"], "trajfuse.closed_loop/1");
}

TEST(ClosedLoopStudyStats, SsmExtremesIgnoreRunsWithoutMeasurements) {
  TempDir dir;
  FakeRun a, b, c;
  a.seed = 1, a.min_ttc = 2.5, a.max_drac = 3.0, a.min_pet = nullptr;
  b.seed = 2, b.min_ttc = 1.25, b.max_drac = 1.0, b.min_pet = nullptr;
  c.seed = 3;  // nothing measured
  const auto runs = read_all({write_fake_run(dir.path(), a), write_fake_run(dir.path(), b), write_fake_run(dir.path(), c)});
  const auto j = closed_loop_json(aggregate_study(runs, {"conflict_test"}, {"cv"}, {1, 2, 3}, study_scoring()));
  const auto& r = result(j, "cv");
  EXPECT_DOUBLE_EQ(r["min_ttc"].get<double>(), 1.25);
  EXPECT_DOUBLE_EQ(r["max_drac"].get<double>(), 3.0);
  EXPECT_TRUE(r["min_pet"].is_null());
}

TEST(ClosedLoopStudyStats, AMissingRunIsNamedAndLeftOutOfTheTotals) {
  TempDir dir;
  FakeRun a;
  a.collisions = 1;
  const auto runs = read_all({write_fake_run(dir.path(), a)});
  const auto j = closed_loop_json(aggregate_study(runs, {"conflict_test"}, {"cv"}, {1, 2}, study_scoring()));
  const auto& r = result(j, "cv");
  EXPECT_EQ(r["runs"], 1);
  EXPECT_EQ(r["missing_seeds"], nlohmann::json::array({2}));
  EXPECT_EQ(j["failed_runs"], nlohmann::json::array({"conflict_test/cv/seed-2"}));
  EXPECT_DOUBLE_EQ(r["collisions_per_100km"].get<double>(), 100.0);  // 1 in 1 km
}

TEST(ClosedLoopStudyStats, NoDrivingGivesNoRate) {
  EXPECT_FALSE(per_100km(3, 0.0).has_value());
  EXPECT_DOUBLE_EQ(*per_100km(1, 50000.0), 2.0);
}

// fused has one collision fewer than the reference on every seed, same distance.
TEST(ClosedLoopStudyStats, APairedDifferenceThatIsAlwaysNegativeHasAnIntervalBelowZero) {
  const std::vector<double> fused = {0, 1, 0, 2, 1, 0, 0, 3}, ref = {1, 2, 1, 3, 2, 1, 1, 4};
  const std::vector<double> dist = {2000, 3000, 2500, 4000, 2000, 1000, 3000, 2500};
  const auto iv = paired_rate_difference(fused, dist, ref, dist, 2000, 3, 0.95);
  ASSERT_TRUE(iv.has_value());
  // 7 vs 15 collisions over 20 km: (7 - 15) / 20 km * 100 km = -40.
  EXPECT_NEAR(iv->estimate, -40.0, 1e-12);
  EXPECT_LT(iv->high, 0.0);
  EXPECT_LE(iv->low, iv->estimate);
  EXPECT_GE(iv->high, iv->estimate);
}

TEST(ClosedLoopStudyStats, IdenticalVariantsGiveAZeroInterval) {
  const std::vector<double> c = {0, 2, 1, 5}, d = {1000, 2000, 1500, 3000};
  const auto iv = paired_rate_difference(c, d, c, d, 500, 1, 0.95);
  ASSERT_TRUE(iv.has_value());
  EXPECT_DOUBLE_EQ(iv->estimate, 0.0);
  EXPECT_DOUBLE_EQ(iv->low, 0.0);
  EXPECT_DOUBLE_EQ(iv->high, 0.0);
}

TEST(ClosedLoopStudyStats, TheSeededBootstrapIsReproducibleAndDependsOnItsSeed) {
  const std::vector<double> a = {0, 3, 1, 0, 2, 4, 0, 1, 1, 0}, b = {1, 1, 2, 0, 3, 2, 1, 0, 2, 1};
  const std::vector<double> d = {900, 1200, 1000, 800, 1500, 1100, 1000, 950, 1300, 1000};
  const auto x = paired_rate_difference(a, d, b, d, 1000, 11, 0.95);
  const auto y = paired_rate_difference(a, d, b, d, 1000, 11, 0.95);
  const auto z = paired_rate_difference(a, d, b, d, 1000, 12, 0.95);
  ASSERT_TRUE(x && y && z);
  EXPECT_EQ(x->low, y->low);
  EXPECT_EQ(x->high, y->high);
  EXPECT_TRUE(x->low != z->low || x->high != z->high);
  EXPECT_EQ(x->estimate, z->estimate);  // the estimate does not resample
}

TEST(ClosedLoopStudyStats, EmptyInputOrNoDistanceHasNoInterval) {
  const std::vector<double> none;
  EXPECT_FALSE(paired_rate_difference(none, none, none, none, 100, 1, 0.95).has_value());
  const std::vector<double> c = {1}, zero = {0.0}, d = {1000};
  EXPECT_FALSE(paired_rate_difference(c, zero, c, d, 100, 1, 0.95).has_value());
}

TEST(ClosedLoopStudyStats, ComparisonsPairFusedWithBaselineAndCvOnCommonSeedsOnly) {
  TempDir dir;
  std::vector<std::string> dirs;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    for (const char* v : {"fused", "baseline", "cv"}) {
      FakeRun r;
      r.seed = seed;
      r.variant = v;
      r.distance_m = 1000.0 * static_cast<double>(seed);
      r.collisions = std::string(v) == "fused" ? 0 : 1;
      r.hard_brakes = 1;
      if (std::string(v) == "cv" && seed == 4) continue;  // cv seed 4 failed
      dirs.push_back(write_fake_run(dir.path(), r));
    }
  }
  const auto agg = aggregate_study(read_all(dirs), {"conflict_test"}, {"fused", "baseline", "cv"}, {1, 2, 3, 4}, study_scoring());
  ASSERT_EQ(agg.comparisons.size(), 2u);
  const auto& vb = agg.comparisons[0];
  const auto& vc = agg.comparisons[1];
  EXPECT_EQ(vb.reference, "baseline");
  EXPECT_EQ(vb.seeds, (std::vector<std::uint64_t>{1, 2, 3, 4}));
  EXPECT_EQ(vc.reference, "cv");
  EXPECT_EQ(vc.seeds, (std::vector<std::uint64_t>{1, 2, 3}));
  // vs baseline: 0 vs 4 collisions over 10 km -> -40 per 100 km; vs cv: 0 vs 3 over 6 km -> -50.
  EXPECT_NEAR(vb.collisions_per_100km_difference->estimate, -40.0, 1e-12);
  EXPECT_NEAR(vc.collisions_per_100km_difference->estimate, -50.0, 1e-12);
  EXPECT_LT(vc.collisions_per_100km_difference->high, 0.0);
  EXPECT_DOUBLE_EQ(vb.hard_brakes_per_100km_difference->estimate, 0.0);
  EXPECT_EQ(vc.collisions_reference, 3);
}

// One pair: ticks 10.0 .. 12.0, true conflict at 11.0 and 11.5, warnings from 10.5 on.
RunRecord events_run(const TempDir& dir) {
  FakeRun r;
  r.ego_ids = {"ego"};
  r.tick_rows = {
      {10.0, "ego", "a", 0, 0, false}, {10.5, "ego", "a", 6, 0, true}, {11.0, "ego", "a", 5, 3, true},
      {11.5, "ego", "a", 4, 2, true},  {12.0, "ego", "a", 0, 0, false},
      // b: a true conflict warned only one tick late -> not caught.
      {20.0, "ego", "b", 0, 4, false}, {20.5, "ego", "b", 3, 3, true},
      // c: ticks 30.0 and 31.0 are not consecutive (31.0 - 30.0 = 2 ticks): two events.
      {30.0, "ego", "c", 2, 2, true},  {31.0, "ego", "c", 0, 1, false},
  };
  r.collision_rows = {{12.2, "ego", "a", true}, {40.0, "x", "y", false}, {41.0, "b", "ego", true}};
  return read_run_folder(write_fake_run(dir.path(), r));
}

std::vector<StudyEvent> events_of(const RunRecord& r) {
  const auto ticks = warning_ticks(r);
  const auto sc = study_scoring();
  return run_events(r, score_warnings(ticks, sc.warnings, sc.tick, r.metrics.ego_time_s / 3600.0), sc.tick,
                    sc.warnings);
}

TEST(ClosedLoopStudyStats, EventsAreMaximalRunsOfConsecutiveTrueConflictTicks) {
  TempDir dir;
  const auto ev = events_of(events_run(dir));
  ASSERT_EQ(ev.size(), 7u);
  // Conflicts ordered by start time.
  EXPECT_EQ(ev[0].kind, "conflict");
  EXPECT_EQ(ev[0].other, "a");
  EXPECT_DOUBLE_EQ(ev[0].start, 11.0);
  EXPECT_DOUBLE_EQ(ev[0].end, 11.5);
  EXPECT_TRUE(ev[0].caught);
  // First truly overlapping step 11.0 + 3 x 0.5 = 12.5, warned since 10.5: 2.0 s.
  EXPECT_DOUBLE_EQ(*ev[0].lead_time, 2.0);
  EXPECT_EQ(ev[1].other, "b");
  EXPECT_DOUBLE_EQ(ev[1].start, 20.0);
  EXPECT_DOUBLE_EQ(ev[1].end, 20.5);
  EXPECT_FALSE(ev[1].caught);
  EXPECT_FALSE(ev[1].lead_time.has_value());
  EXPECT_EQ(ev[2].other, "c");
  EXPECT_DOUBLE_EQ(ev[2].start, 30.0);
  EXPECT_DOUBLE_EQ(*ev[2].lead_time, 1.0);  // 30.0 + 2 x 0.5 - 30.0
  EXPECT_DOUBLE_EQ(ev[3].start, 31.0);
  EXPECT_FALSE(ev[3].caught);
}

TEST(ClosedLoopStudyStats, ACollisionIsWarnedWhenTheLastWarningIsAtMostWarnTtcOld) {
  TempDir dir;
  const auto ev = events_of(events_run(dir));
  ASSERT_EQ(ev.size(), 7u);
  // ego hits a at 12.2: last warning 11.5 (0.7 s before), its run started at 10.5.
  EXPECT_EQ(ev[4].kind, "collision");
  EXPECT_EQ(ev[4].ego, "ego");
  EXPECT_EQ(ev[4].other, "a");
  EXPECT_TRUE(ev[4].caught);
  EXPECT_NEAR(*ev[4].lead_time, 12.2 - 10.5, 1e-9);
  // x hits y: no ego involved.
  EXPECT_EQ(ev[5].kind, "collision_no_ego");
  EXPECT_EQ(ev[5].ego, "x");
  EXPECT_EQ(ev[5].other, "y");
  // b rear-ends the ego at 41.0: the ego is the victim; b's last warning 20.5 is 20.5 s old.
  EXPECT_EQ(ev[6].kind, "collision");
  EXPECT_EQ(ev[6].ego, "ego");
  EXPECT_EQ(ev[6].other, "b");
  EXPECT_FALSE(ev[6].caught);
}

TEST(ClosedLoopStudyStats, TickCountsFollowWarningAndTrueConflict) {
  TempDir dir;
  const std::vector<RunRecord> runs = {events_run(dir)};
  const auto agg = aggregate_study(runs, {"conflict_test"}, {"cv"}, {1}, study_scoring());
  const auto& w = agg.summaries.at(0).warnings;
  // TP: 11.0, 11.5, 20.5, 30.0; FP: 10.5; FN: 20.0, 31.0; TN: 10.0, 12.0.
  EXPECT_EQ(w.tp, 4u);
  EXPECT_EQ(w.fp, 1u);
  EXPECT_EQ(w.fn, 2u);
  EXPECT_EQ(w.tn, 2u);
  EXPECT_EQ(w.events, 4u);
  EXPECT_EQ(w.caught, 2u);
  EXPECT_DOUBLE_EQ(w.precision, 0.8);
  EXPECT_NEAR(w.recall, 4.0 / 6.0, 1e-15);
  // 1 false warning in 60 s of ego driving = 60 per hour.
  EXPECT_DOUBLE_EQ(w.false_warnings_per_hour, 60.0);
  EXPECT_DOUBLE_EQ(w.lead.median, 1.5);  // lead times 2.0 and 1.0
  const auto& c = agg.summaries.at(0).ego_collisions;
  EXPECT_EQ(c.count, 2);
  EXPECT_EQ(c.warned, 1);
  const auto j = closed_loop_json(agg);
  EXPECT_EQ(j["results"][0]["warnings"]["tp"], 4);
  EXPECT_EQ(j["results"][0]["ego_collisions_warned"]["warned"], 1);
  EXPECT_EQ(j["events"], 7);
}

TEST(ClosedLoopStudyRuns, CompletenessNeedsAMatchingManifest) {
  TempDir dir;
  FakeRun r;
  r.seed = 5;
  const std::string d = write_fake_run(dir.path(), r);
  EXPECT_TRUE(run_is_complete(d, {"conflict_test", "cv", 5}));
  EXPECT_FALSE(run_is_complete(d, {"conflict_test", "cv", 6}));
  EXPECT_FALSE(run_is_complete(d, {"conflict_test", "fused", 5}));
  trajfuse::test::write_file(d + "/manifest.json", "{\"format\": \"trajfuse.closed_loop_run/1\", \"scen");
  EXPECT_FALSE(run_is_complete(d, {"conflict_test", "cv", 5}));
  FakeRun unfinished;
  unfinished.manifest = false;
  EXPECT_FALSE(run_is_complete(write_fake_run(dir.path(), unfinished), {"conflict_test", "cv", 1}));
}

TEST(ClosedLoopStudyRuns, AMalformedTickNamesFileLineAndColumn) {
  TempDir dir;
  FakeRun r;
  r.tick_rows = {{1.0, "ego", "a", 0, 0, false}};
  const std::string d = write_fake_run(dir.path(), r);
  trajfuse::test::write_file(d + "/ticks.csv",
                             "t,ego,other,distance,predicted_step,true_step,warning\n1,ego,a,3,0,0,0\n1.5,ego,a,x3,0,0,0\n");
  try {
    read_run_folder(d);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ticks.csv:3: column 'distance': 'x3' is not a number"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace trajfuse::sim
