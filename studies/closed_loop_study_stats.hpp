#pragma once
// The study's numbers (docs/closed_loop.md, "closed_loop.json"): totals per
// scenario and variant over the finished seeds, rates per 100 km of ego
// driving, SSM extremes, warning and event counts from the runs' ticks, the
// events themselves (events.csv), and paired comparisons of `fused` against
// `baseline` and `cv` over the same seeds with a seeded percentile bootstrap.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "eval/bootstrap.hpp"
#include "eval/warnings.hpp"
#include "studies/closed_loop_study_runs.hpp"

namespace trajfuse::sim {

inline constexpr const char* kClosedLoopStudyFormat = "trajfuse.closed_loop/1";

// Settings the scoring takes from the closed-loop config; no defaults here
// (they live once in ClosedLoopConfig and EvalConfig).
struct StudyScoring {
  double tick = 0.0;        // s between ticks (ClosedLoopConfig), the spacing of "consecutive"
  WarningConfig warnings;   // the runs' (ClosedLoopConfig::warnings): warn_ttc decides what a warning is
  int bootstrap_resamples = 0;
  std::uint64_t bootstrap_seed = 0;
  double bootstrap_confidence = 0.0;
};

// One line of events.csv.
struct StudyEvent {
  std::string scenario;
  std::uint64_t seed = 0;
  std::string variant;
  // conflict: a maximal run of consecutive ticks of one pair with a true conflict;
  // collision: a collision involving an ego; collision_no_ego: any other
  // collision (ego column = collider, other = victim).
  std::string kind;
  std::string ego, other;
  double start = 0.0;  // first tick of the conflict, or the collision time
  double end = 0.0;    // last tick of the conflict (= start for a collision)
  bool caught = false;
  std::optional<double> lead_time;  // s; only when caught
};

// Collisions involving an ego and whether a warning for that pair preceded them.
struct EgoCollisionCounts {
  std::int64_t count = 0, warned = 0;
  std::vector<double> lead_times;  // s, of the warned ones
};

struct VariantSummary {
  std::string scenario, variant;
  std::vector<std::uint64_t> seeds;          // finished runs, ascending
  std::vector<std::uint64_t> missing_seeds;  // asked for, not finished
  int egos = 0;
  double ego_distance_m = 0.0, ego_time_s = 0.0;
  double progress_m = 0.0;  // summed over egos (a run's progress_m is its mean per ego)
  std::int64_t collisions = 0, collisions_all = 0, hard_brakes = 0, ticks = 0;
  std::optional<double> min_ttc, max_drac, min_pet;
  PredictedAgents predicted_agents;
  WarningMetrics warnings;  // eval/warnings.hpp scoring of every run's ticks, merged over seeds
  EgoCollisionCounts ego_collisions;
};

// Events per 100 km of ego driving; nullopt without driving.
std::optional<double> per_100km(double count, double distance_m);

// `fused` (variant) against a reference variant on the seeds both finished.
struct PairedComparison {
  std::string scenario, variant, reference;
  std::vector<std::uint64_t> seeds;
  std::int64_t collisions_variant = 0, collisions_reference = 0;
  std::int64_t hard_brakes_variant = 0, hard_brakes_reference = 0;
  double distance_variant_m = 0.0, distance_reference_m = 0.0;
  // variant minus reference, per 100 km, with the bootstrap interval over seeds.
  std::optional<Interval> collisions_per_100km_difference;
  std::optional<Interval> hard_brakes_per_100km_difference;
};

// Percentile bootstrap over paired units (seeds) of
//   1e5 * (sum count_a / sum dist_a - sum count_b / sum dist_b):
// every resample draws the same seed indices for a and b. nullopt when the
// input is empty or a resample has no distance on either side.
std::optional<Interval> paired_rate_difference(std::span<const double> count_a, std::span<const double> dist_a,
                                               std::span<const double> count_b, std::span<const double> dist_b,
                                               int resamples, std::uint64_t seed, double confidence);

// The ticks of a run as the warning scorer takes them.
std::vector<WarningTick> warning_ticks(const RunRecord& run);

// The events of one run: its true-conflict events (from `scored`, the run's
// score_warnings result) by start time, then its collisions in file order.
// A collision is warned when the pair's latest warning at or before it is at
// most warn_ttc old; its lead time runs from the start of that warning run.
std::vector<StudyEvent> run_events(const RunRecord& run, const WarningMetrics& scored, double tick,
                                   const WarningConfig& warnings);

struct StudyAggregate {
  std::vector<std::string> scenarios, variants;
  std::vector<std::uint64_t> seeds;        // asked for
  std::vector<VariantSummary> summaries;   // scenario-major, in the order asked
  std::vector<PairedComparison> comparisons;
  std::vector<StudyEvent> events;          // scenario, variant, seed order
  std::vector<std::string> failed_runs;    // run labels
  StudyScoring scoring;
};

// `runs`: every finished run (any order); the rest of the grid counts as missing.
StudyAggregate aggregate_study(const std::vector<RunRecord>& runs, const std::vector<std::string>& scenarios,
                               const std::vector<std::string>& variants, const std::vector<std::uint64_t>& seeds,
                               const StudyScoring& scoring);

// closed_loop.json (format trajfuse.closed_loop/1); deterministic: no times, no host.
nlohmann::ordered_json closed_loop_json(const StudyAggregate& a);

}  // namespace trajfuse::sim
