// Tick- and event-level warning scoring (method.md 10) on a hand-written tick
// list whose every count, event and lead time is worked out in the comments.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "eval/warnings.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"

namespace trajfuse {
namespace {

constexpr double kScoringDt = 0.5;

// warn_ttc 2.0 s: predicted steps 1..4 warn, 5 and 6 do not.
WarningConfig config() {
  WarningConfig c;
  c.warn_ttc = 2.0;
  return c;
}

// Pair (E, A), ten consecutive ticks:
//   t     0   .5  1   1.5  2   2.5  3   3.5  4   4.5
//   pred  0   5   4   3    2   0    0   3    0   0
//   true  0   0   0   6    4   2    0   0    0   5
//   warn  -   -   W   W    W   -    -   W    -   -
//   class TN  TN  FP  TP   TP  FN   TN  FP   TN  FN
// Event 1 = ticks 1.5..2.5: warned at 1.5 by the run that began at 1.0, so
// caught; first truly overlapping step at 1.5 + 6 x 0.5 = 4.5; lead 3.5 s.
// Event 2 = tick 4.5: no warning, missed. The warning at 3.5 is a false
// episode (its run holds no true conflict).
// Pair (E, B), ticks 0, .5, 1.5, 2, 3 (gaps after .5 and after 2):
//   pred 2 2 1 0 0; true 0 0 1 1 2 -> FP FP TP FN FN.
// Event at 1.5..2: the gap broke the earlier warning run, so its first warning
// is 1.5 itself: lead 1.5 + 0.5 - 1.5 = 0.5 s. The run {0, .5} is a false
// episode. Tick 3 starts a new event (gap), missed.
// Pair (F, A), ticks 1, 1.5: pred 0 3, true 3 3 -> FN TP; the event starts at
// 1 without a warning: missed (a warning during the event is late).
// Totals: TP 4, FP 4, FN 5, TN 4; 5 events, 2 caught, lead times {3.5, 0.5};
// 2 false episodes.
std::vector<WarningTick> hand_ticks() {
  std::vector<WarningTick> t;
  const int pa[] = {0, 5, 4, 3, 2, 0, 0, 3, 0, 0}, ta[] = {0, 0, 0, 6, 4, 2, 0, 0, 0, 5};
  for (int i = 0; i < 10; ++i) t.push_back({"E", "A", 0.5 * i, pa[i], ta[i]});
  const double tb[] = {0, 0.5, 1.5, 2.0, 3.0};
  const int pb[] = {2, 2, 1, 0, 0}, qb[] = {0, 0, 1, 1, 2};
  for (int i = 0; i < 5; ++i) t.push_back({"E", "B", tb[i], pb[i], qb[i]});
  t.push_back({"F", "A", 1.0, 0, 3});
  t.push_back({"F", "A", 1.5, 3, 3});
  // Scoring must not depend on the input order.
  std::mt19937_64 rng(3);
  std::shuffle(t.begin(), t.end(), rng);
  return t;
}

TEST(WarningScoring, TickCountsOfTheHandWrittenList) {
  const WarningMetrics m = score_warnings(hand_ticks(), config(), kScoringDt, 0.25);
  EXPECT_EQ(m.ticks, 17u);
  EXPECT_EQ(m.tp, 4u);
  EXPECT_EQ(m.fp, 4u);
  EXPECT_EQ(m.fn, 5u);
  EXPECT_EQ(m.tn, 4u);
  EXPECT_DOUBLE_EQ(m.precision, 0.5);
  EXPECT_DOUBLE_EQ(m.recall, 4.0 / 9.0);
  // 2PR/(P+R) with P = 1/2, R = 4/9: (4/9) / (17/18) = 8/17.
  EXPECT_NEAR(m.f1, 8.0 / 17.0, 1e-15);
}

TEST(WarningScoring, EventsCaughtAndLeadTimes) {
  const WarningMetrics m = score_warnings(hand_ticks(), config(), kScoringDt, 0.25);
  ASSERT_EQ(m.events, 5u);
  EXPECT_EQ(m.caught, 2u);
  EXPECT_DOUBLE_EQ(m.event_recall, 0.4);
  // Events ordered by ego, other, start.
  const auto& e = m.event_list;
  ASSERT_EQ(e.size(), 5u);
  EXPECT_EQ(e[0].other, "A");
  EXPECT_DOUBLE_EQ(e[0].start, 1.5);
  EXPECT_DOUBLE_EQ(e[0].end, 2.5);
  EXPECT_EQ(e[0].ticks, 3);
  EXPECT_TRUE(e[0].caught);
  EXPECT_DOUBLE_EQ(e[0].first_warning, 1.0);
  EXPECT_DOUBLE_EQ(e[0].conflict_time, 4.5);
  EXPECT_DOUBLE_EQ(e[0].lead_time, 3.5);
  EXPECT_DOUBLE_EQ(e[1].start, 4.5);
  EXPECT_FALSE(e[1].caught);
  EXPECT_EQ(e[2].other, "B");
  EXPECT_DOUBLE_EQ(e[2].start, 1.5);
  EXPECT_EQ(e[2].ticks, 2);
  EXPECT_TRUE(e[2].caught);
  EXPECT_DOUBLE_EQ(e[2].first_warning, 1.5);
  EXPECT_DOUBLE_EQ(e[2].lead_time, 0.5);
  EXPECT_DOUBLE_EQ(e[3].start, 3.0);
  EXPECT_FALSE(e[3].caught);
  EXPECT_EQ(e[4].ego, "F");
  EXPECT_FALSE(e[4].caught);
  ASSERT_EQ(m.lead_times.size(), 2u);
  EXPECT_DOUBLE_EQ(m.lead_times[0], 3.5);
  EXPECT_DOUBLE_EQ(m.lead_times[1], 0.5);
  // {0.5, 3.5}: mean = median = 2; numpy-linear p10 = 0.5 + 0.1 x 3, p90 = 0.5 + 0.9 x 3.
  EXPECT_DOUBLE_EQ(m.lead.mean, 2.0);
  EXPECT_DOUBLE_EQ(m.lead.median, 2.0);
  EXPECT_NEAR(m.lead.p10, 0.8, 1e-12);
  EXPECT_NEAR(m.lead.p90, 3.2, 1e-12);
  // Bins of dt: 0.5 s in bin 1, 3.5 s in bin 7.
  EXPECT_EQ(m.lead.histogram, (std::vector<std::size_t>{0, 1, 0, 0, 0, 0, 0, 1}));
}

TEST(WarningScoring, FalseWarningsPerHourArithmetic) {
  // 4 FP ticks over 0.25 ego hours = 16 an hour; 2 false episodes = 8 an hour.
  const WarningMetrics m = score_warnings(hand_ticks(), config(), kScoringDt, 0.25);
  EXPECT_EQ(m.false_warning_episodes, 2u);
  EXPECT_DOUBLE_EQ(m.false_warnings_per_hour, 16.0);
  EXPECT_DOUBLE_EQ(m.false_warning_episodes_per_hour, 8.0);
  // 36 false ticks (one pair, all consecutive) over 2 hours: 18 an hour, one episode.
  std::vector<WarningTick> t;
  for (int i = 0; i < 36; ++i) t.push_back({"E", "X", 0.5 * i, 1, 0});
  const WarningMetrics f = score_warnings(t, WarningConfig{}, kScoringDt, 2.0);
  EXPECT_EQ(f.fp, 36u);
  EXPECT_DOUBLE_EQ(f.false_warnings_per_hour, 18.0);
  EXPECT_EQ(f.false_warning_episodes, 1u);
  EXPECT_TRUE(std::isnan(f.recall));  // no true conflict at all
  EXPECT_DOUBLE_EQ(f.precision, 0.0);
}

TEST(WarningScoring, WarnTtcIsInclusive) {
  // Step 6 at dt 0.5 is exactly 3.0 s: a warning under the default warn_ttc.
  const std::vector<WarningTick> t = {{"E", "X", 0.0, 6, 6}};
  const WarningMetrics m = score_warnings(t, WarningConfig{}, kScoringDt, 1.0);
  EXPECT_EQ(m.tp, 1u);
  EXPECT_EQ(m.caught, 1u);
  EXPECT_DOUBLE_EQ(m.lead_times.at(0), 3.0);
}

TEST(WarningScoring, EmptyInputHasUndefinedRatesAsJsonNull) {
  const WarningMetrics m = score_warnings({}, WarningConfig{}, kScoringDt, 0.0);
  EXPECT_EQ(m.ticks, 0u);
  EXPECT_TRUE(std::isnan(m.precision));
  EXPECT_TRUE(std::isnan(m.false_warnings_per_hour));
  const auto j = warning_metrics_to_json(m);
  EXPECT_TRUE(j["precision"].is_null());
  EXPECT_TRUE(j["lead_time_s"]["median"].is_null());
  EXPECT_NO_THROW(dump_json(j));
}

TEST(WarningScoring, JsonCarriesTheCounts) {
  const auto j = warning_metrics_to_json(score_warnings(hand_ticks(), config(), kScoringDt, 0.25));
  EXPECT_EQ(j["tp"], 4);
  EXPECT_EQ(j["events"], 5);
  EXPECT_EQ(j["caught"], 2);
  EXPECT_DOUBLE_EQ(j["false_warnings_per_hour"].get<double>(), 16.0);
  EXPECT_DOUBLE_EQ(j["lead_time_s"]["median"].get<double>(), 2.0);
}

TEST(WarningScoring, DuplicateTickAndBadSpacingAreErrors) {
  const std::vector<WarningTick> dup = {{"E", "X", 1.0, 0, 0}, {"E", "X", 1.0, 1, 0}};
  EXPECT_THROW(score_warnings(dup, WarningConfig{}, kScoringDt, 1.0), InputError);
  EXPECT_THROW(score_warnings({}, WarningConfig{}, 0.0, 1.0), InputError);
  EXPECT_THROW(score_warnings({}, WarningConfig{}, kScoringDt, -1.0), InputError);
}

TEST(WarningScoring, MergingPartsEqualsScoringTheirUnion) {
  const auto all = hand_ticks();
  std::vector<WarningTick> e, f;
  for (const auto& t : all) (t.ego == "E" ? e : f).push_back(t);
  const WarningMetrics parts[] = {score_warnings(e, config(), kScoringDt, 0.2), score_warnings(f, config(), kScoringDt, 0.05)};
  const WarningMetrics merged = merge_warning_metrics(parts, config());
  const WarningMetrics whole = score_warnings(all, config(), kScoringDt, 0.25);
  EXPECT_EQ(merged.tp, whole.tp);
  EXPECT_EQ(merged.fn, whole.fn);
  EXPECT_EQ(merged.events, whole.events);
  EXPECT_EQ(merged.caught, whole.caught);
  EXPECT_EQ(merged.false_warning_episodes, whole.false_warning_episodes);
  EXPECT_DOUBLE_EQ(merged.ego_hours, 0.25);
  EXPECT_DOUBLE_EQ(merged.f1, whole.f1);
  EXPECT_DOUBLE_EQ(merged.lead.median, whole.lead.median);
}

TEST(WarningConfigTest, BadValuesNameTheKey) {
  WarningConfig c;
  c.warn_ttc = 0;
  try {
    c.validate("x.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("warnings.warn_ttc"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace trajfuse
