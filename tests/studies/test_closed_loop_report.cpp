// The study's report on hand-built run folders: events.csv lines written out
// by hand, the comparison table's cells, the verdict, the encounter figure's
// choice and content, and a report folder that is self-contained and
// byte-identical when written twice.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "studies/closed_loop_report.hpp"
#include "studies/closed_loop_study_stats.hpp"
#include "tests/studies/test_closed_loop_study_fixture.hpp"

namespace trajfuse::sim {
namespace {

using namespace test;
using trajfuse::test::read_file;
using trajfuse::test::TempDir;

StudyScoring scoring() {
  StudyScoring s;
  s.tick = 0.5;
  s.warnings.warn_ttc = 3.0;
  s.bootstrap_resamples = 500;
  s.bootstrap_seed = 1;
  s.bootstrap_confidence = 0.95;
  return s;
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

TEST(ClosedLoopReport, EventsCsvHasOneLinePerEvent) {
  StudyEvent a{"s", 3, "cv", "conflict", "ego", "v1", 10.5, 11.0, true, 2.25};
  StudyEvent b{"s", 3, "cv", "collision", "ego", "v,2", 12.0, 12.0, false, std::nullopt};
  EXPECT_EQ(events_csv({a, b}),
            "scenario,seed,variant,kind,ego,other,start,end,caught,lead_time\n"
            "s,3,cv,conflict,ego,v1,10.5,11,1,2.25\n"
            "s,3,cv,collision,ego,\"v,2\",12,12,0,\n");
}

// Seeds 1..4: fused never collides, baseline and cv once per seed; 2 km each run.
struct ThreeVariants {
  TempDir dir;
  std::vector<RunRecord> runs;
  StudyAggregate agg;
  explicit ThreeVariants(int fused_collisions_per_seed = 0) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      for (const char* v : {"fused", "baseline", "cv"}) {
        FakeRun r;
        r.seed = seed;
        r.variant = v;
        r.distance_m = 2000.0;
        r.collisions = std::string(v) == "fused" ? fused_collisions_per_seed : 1;
        r.hard_brakes = std::string(v) == "cv" ? 2 : 1;
        runs.push_back(read_run_folder(write_fake_run(dir.path(), r)));
      }
    }
    agg = aggregate_study(runs, {"conflict_test"}, {"fused", "baseline", "cv"}, {1, 2, 3, 4}, scoring());
  }
};

TEST(ClosedLoopReport, TheOutcomeTableCarriesCountsAndRates) {
  ThreeVariants s;
  const auto tables = closed_loop_tables(s.agg);
  ASSERT_EQ(tables.size(), 3u);  // outcomes, warnings, paired comparisons
  const auto& t = tables[0];
  ASSERT_EQ(t.rows.size(), 3u);
  // cv: 4 collisions and 8 hard brakes over 8 km -> 50 and 100 per 100 km.
  EXPECT_EQ(t.rows[2], (std::vector<std::string>{"cv", "4", "8.00", "4", "50.00", "8", "100.00", "1000.0", "n/a",
                                                 "n/a", "n/a"}));
  EXPECT_EQ(t.rows[0][3], "0");
  EXPECT_EQ(t.rows[0][4], "0.00");
  const auto& c = tables[2];
  ASSERT_EQ(c.rows.size(), 2u);
  EXPECT_EQ(c.rows[0][1], "fused vs baseline");
  EXPECT_EQ(c.rows[0][3], "0 vs 4");
  // Every seed has one collision fewer in 2 km: -50 per 100 km in every resample.
  EXPECT_EQ(c.rows[0][4], "-50.00 [-50.00, -50.00]");
  EXPECT_EQ(c.rows[1][6], "-50.00 [-50.00, -50.00]");  // hard brakes 1 vs 2 per 2 km
}

TEST(ClosedLoopReport, TheVerdictSaysWhetherFusedBeatsBothReferences) {
  ThreeVariants better;
  const auto v = closed_loop_verdicts(better.agg);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_NE(v[0].find("conflict_test: fused has fewer collisions than baseline and cv"), std::string::npos) << v[0];
  EXPECT_NE(v[0].find("4 paired seeds"), std::string::npos) << v[0];

  ThreeVariants same(1);  // fused collides as often as the others
  const auto w = closed_loop_verdicts(same.agg);
  EXPECT_NE(w[0].find("not shown"), std::string::npos) << w[0];
  EXPECT_NE(w[0].find("collisions 4 vs 4"), std::string::npos) << w[0];
}

TEST(ClosedLoopReport, AVerdictNeedsFusedBaselineAndCv) {
  TempDir dir;
  FakeRun r;
  const std::vector<RunRecord> runs = {read_run_folder(write_fake_run(dir.path(), r))};
  const auto agg = aggregate_study(runs, {"conflict_test"}, {"cv"}, {1}, scoring());
  EXPECT_EQ(closed_loop_tables(agg).size(), 2u);  // no comparison table
  EXPECT_NE(closed_loop_verdicts(agg)[0].find("no verdict"), std::string::npos);
}

// ego drives along +x at 10 m/s from t = 8 s; v1 stands at x = 50.
std::vector<FakeTrackPoint> approach() {
  std::vector<FakeTrackPoint> pts;
  for (int i = 0; i <= 16; ++i) {
    const double t = 8.0 + 0.5 * i;
    pts.push_back({"ego", t, 10.0 * (t - 8.0), 0.0, 0.0});
    pts.push_back({"v1", t, 50.0, 0.0, 0.0});
  }
  return pts;
}

TEST(ClosedLoopReport, TheEncounterIsTheFirstCollisionInVariantOrderWithItsWarning) {
  TempDir dir;
  std::vector<RunRecord> runs;
  FakeRun warned_only;  // cv seed 1: a warning, no collision
  warned_only.variant = "cv";
  warned_only.tick_rows = {{9.0, "ego", "v1", 6, 0, true}};
  runs.push_back(read_run_folder(write_fake_run(dir.path(), warned_only)));
  FakeRun crash;  // fused seed 2: warned from 11.0, collision at 12.0
  crash.variant = "fused";
  crash.seed = 2;
  crash.collisions = 1;
  crash.tick_rows = {{10.5, "ego", "v1", 0, 4, false}, {11.0, "ego", "v1", 5, 2, true},
                     {11.5, "ego", "v1", 4, 1, true}, {12.0, "ego", "v1", 1, 1, true}};
  crash.collision_rows = {{12.0, "ego", "v1", true}};
  crash.track_points = approach();
  runs.push_back(read_run_folder(write_fake_run(dir.path(), crash)));
  const auto agg = aggregate_study(runs, {"conflict_test"}, {"cv", "fused"}, {1, 2}, scoring());

  const auto enc = pick_encounter(agg, runs, "conflict_test");
  ASSERT_TRUE(enc.has_value());
  EXPECT_TRUE(enc->collision);
  EXPECT_EQ(enc->run.variant, "fused");
  EXPECT_EQ(enc->run.seed, 2u);
  EXPECT_EQ(enc->other, "v1");
  EXPECT_DOUBLE_EQ(enc->time, 12.0);
  ASSERT_TRUE(enc->warning_time.has_value());
  EXPECT_DOUBLE_EQ(*enc->warning_time, 11.0);

  const Figure f = encounter_figure(*enc, 4.0, 2.0);
  EXPECT_EQ(f.file, "figures/encounter_conflict_test.svg");
  // Window 8.0 .. 14.0 s: 13 points per vehicle, the one at 11.0 s drawn as the warning.
  EXPECT_EQ(count(f.svg, "data-name=\"ego, every 0.5 s\""), 12);
  EXPECT_EQ(count(f.svg, "data-name=\"other, every 0.5 s\""), 12);
  EXPECT_EQ(count(f.svg, "data-name=\"first warning, t = 11.0 s\""), 2);
  EXPECT_NE(f.svg.find("collision at t = 12.0 s, warned from t = 11.0 s"), std::string::npos);
}

TEST(ClosedLoopReport, WithoutCollisionsTheFirstWarningIsShown) {
  TempDir dir;
  FakeRun r;
  r.tick_rows = {{9.0, "ego", "v1", 0, 0, false}, {10.0, "ego", "v1", 6, 0, true}};
  r.track_points = approach();
  const std::vector<RunRecord> runs = {read_run_folder(write_fake_run(dir.path(), r))};
  const auto agg = aggregate_study(runs, {"conflict_test"}, {"cv"}, {1}, scoring());
  const auto enc = pick_encounter(agg, runs, "conflict_test");
  ASSERT_TRUE(enc.has_value());
  EXPECT_FALSE(enc->collision);
  EXPECT_DOUBLE_EQ(enc->time, 10.0);
  const Figure f = encounter_figure(*enc, 4.0, 2.0);
  EXPECT_NE(f.svg.find("first warning at t = 10.0 s"), std::string::npos);
}

TEST(ClosedLoopReport, NoWarningAndNoCollisionMeansNoFigure) {
  TempDir quiet;
  FakeRun r;
  const std::vector<RunRecord> runs = {read_run_folder(write_fake_run(quiet.path(), r))};
  const auto agg = aggregate_study(runs, {"conflict_test"}, {"cv"}, {1}, scoring());
  EXPECT_FALSE(pick_encounter(agg, runs, "conflict_test").has_value());
}

TEST(ClosedLoopReport, TheReportFolderIsSelfContainedAndDeterministic) {
  TempDir dir;
  FakeRun r;
  r.variant = "fused";
  r.collisions = 1;
  r.tick_rows = {{11.0, "ego", "v1", 5, 2, true}};
  r.collision_rows = {{12.0, "ego", "v1", true}};
  r.track_points = approach();
  const std::vector<RunRecord> runs = {read_run_folder(write_fake_run(dir.path(), r))};
  const auto agg = aggregate_study(runs, {"conflict_test"}, {"fused"}, {1}, scoring());
  const std::string out1 = dir.file("report1"), out2 = dir.file("report2");
  std::filesystem::create_directories(out1);
  std::filesystem::create_directories(out2);
  const auto files = write_closed_loop_report(out1, agg, runs, "provenance line");
  write_closed_loop_report(out2, agg, runs, "provenance line");
  EXPECT_EQ(files, (std::vector<std::string>{"closed_loop.json", "events.csv", "closed_loop.md", "closed_loop.html",
                                             "figures/encounter_conflict_test.svg"}));
  for (const auto& f : files) EXPECT_EQ(read_file(out1 + "/" + f), read_file(out2 + "/" + f)) << f;
  const std::string html = read_file(out1 + "/closed_loop.html");
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("src="), std::string::npos);
  EXPECT_EQ(count(html, "<svg"), 1);
  const std::string md = read_file(out1 + "/closed_loop.md");
  EXPECT_NE(md.find("![Encounter in conflict_test](figures/encounter_conflict_test.svg)"), std::string::npos);
  EXPECT_NE(md.find("| fused | 1 | 1.00 | 1 | 100.00 |"), std::string::npos) << md;
  const std::string events = read_file(out1 + "/events.csv");
  EXPECT_EQ(std::count(events.begin(), events.end(), '\n'), 3);  // header, the conflict, the collision
}

}  // namespace
}  // namespace trajfuse::sim
