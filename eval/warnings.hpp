#pragma once
// Collision warnings (method.md section 10, docs/evaluation.md "Collision
// warnings"): footprint geometry, the per-tick warning decision, and tick- and
// event-level scoring. libsumo-free: the closed loop (sim/) and the offline
// scorer (eval/warnings_offline.hpp) both produce WarningTick records and
// score them here.
#include <cstddef>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "predictor/types.hpp"

namespace trajfuse {

class YamlMap;

struct WarningConfig {            // configs/eval.yaml and configs/closed_loop.yaml, section `warnings:`
  double footprint_margin = 0.3;  // m, on every side
  double warn_ttc = 3.0;          // s; warning if dt x predicted_step <= warn_ttc
  double radius = 50.0;           // m, pairs considered (centre to centre at the tick)
  double ego_length = 4.084;      // m, ego footprint when the data does not give one
  double ego_width = 1.730;
  // m; a step displacement shorter than this is "standing still" and keeps
  // the previous heading (method.md 2's min_heading_step).
  double min_heading_step = 0.10;
  // m, footprint of an other vehicle whose size the data does not give (<= 0 length or width).
  double other_length = 4.5;
  double other_width = 1.8;
  // s, width of the lead-time histogram bins; 0 = the tick spacing dt.
  double lead_time_bin = 0.0;
  void validate(const std::string& where) const;
};

// Reads the keys of a `warnings:` mapping into `c` (unknown keys are errors
// naming file:line and key path), then validates.
void read_warning_config(YamlMap& m, WarningConfig& c);
nlohmann::ordered_json warning_config_to_json(const WarningConfig& c);

// A vehicle's future for footprints: its position and heading now, then steps 1..T.
struct FootprintPath {
  Point2 now = Point2::Zero();
  double heading_now = 0.0;            // radians CCW from +x
  std::span<const Point2> steps;       // Y_1..Y_T (T >= 1)
  double length = 0.0, width = 0.0;
};

// An oriented rectangle: centre, unit axis along the heading, half extents.
struct OrientedBox {
  Point2 centre = Point2::Zero();
  double heading = 0.0;
  double half_length = 0.0;
  double half_width = 0.0;
};

// Separating-axis test on the four box axes. Touching boxes (a gap of exactly
// 0 on every axis) count as overlapping.
bool boxes_overlap(const OrientedBox& a, const OrientedBox& b);

// Heading of step k (1-based) along Y_k - Y_{k-1} with Y_0 = now; a step
// shorter than min_heading_step keeps the heading of step k-1 (heading_now
// for k = 1). Writes T headings into `out` (resized).
void footprint_headings(const FootprintPath& p, double min_heading_step, std::vector<double>& out);

// First step k in 1..T at which the inflated oriented rectangles overlap (method.md 10:
// heading along that step's displacement, the previous heading while standing still,
// the current heading for the first step), or 0 when they never do. Both paths must
// have the same T (InputError otherwise). Allocation-free.
int first_conflict_step(const FootprintPath& ego, const FootprintPath& other, double margin,
                        double min_heading_step = WarningConfig{}.min_heading_step);
int first_conflict_step(const FootprintPath& ego, const FootprintPath& other, const WarningConfig& c);

// One (ego, other, tick) record, as the closed loop and the offline scorer produce them.
struct WarningTick {
  std::string ego, other;   // ids; an event is a maximal run of consecutive ticks of one (ego, other) pair
  double t = 0.0;           // s, tick time
  int predicted_step = 0;   // first_conflict_step with the predicted future (0 = none)
  int true_step = 0;        // with the true future (0 = none)
};

// A warning: a predicted conflict whose time-to-conflict dt x predicted_step is
// <= warn_ttc (a 1e-9 s tolerance absorbs rounding of dt x step).
bool is_warning(int predicted_step, double dt, const WarningConfig& c);
inline bool is_warning(const WarningTick& t, double dt, const WarningConfig& c) {
  return is_warning(t.predicted_step, dt, c);
}

// One true-conflict event: a maximal run of consecutive ticks (spacing dt) of
// one pair with true_step > 0.
struct WarningEvent {
  std::string ego, other;
  double start = 0.0;          // s, first tick of the event
  double end = 0.0;            // s, last tick
  int ticks = 0;
  int true_step = 0;           // true_step at the first tick
  double conflict_time = 0.0;  // s, start + dt x true_step: the first truly overlapping step
  bool caught = false;         // a warning at the first tick (its warning run may start earlier)
  double first_warning = 0.0;  // s, first tick of the run of warnings reaching the start (caught only)
  double lead_time = 0.0;      // s, conflict_time - first_warning (caught only)
};

struct LeadTimeStats {
  std::size_t count = 0;
  double mean = 0.0, median = 0.0, p10 = 0.0, p90 = 0.0, min = 0.0, max = 0.0;  // NaN when count == 0
  double bin_width = 0.0;            // s
  std::vector<std::size_t> histogram;  // bin j counts lead times in [j w, (j + 1) w)
};

struct WarningMetrics {
  // Tick level over all (ego, other, tick) records.
  std::size_t ticks = 0, tp = 0, fp = 0, fn = 0, tn = 0;
  double precision = 0.0, recall = 0.0, f1 = 0.0;  // NaN when the denominator is 0
  double ego_hours = 0.0;
  double false_warnings_per_hour = 0.0;  // FP ticks / ego_hours; NaN when ego_hours == 0
  // Maximal runs of consecutive warning ticks of one pair none of which has a
  // true conflict: false alarms as a driver would hear them.
  std::size_t false_warning_episodes = 0;
  double false_warning_episodes_per_hour = 0.0;
  // Event level.
  std::size_t events = 0, caught = 0;
  double event_recall = 0.0;  // caught / events; NaN when no event
  std::vector<double> lead_times;  // caught events, in event order
  LeadTimeStats lead;
  std::vector<WarningEvent> event_list;  // ordered by ego, other, start
  double dt = 0.0;
};

// dt = tick spacing (0.5 s); ego_hours = driven time of all egos in hours.
// Ticks may come in any order; a duplicate (ego, other, t) is an InputError.
// Two ticks of a pair are consecutive when their times differ by dt (within
// 1e-3 dt); a larger gap (the pair left the radius) ends runs and events.
WarningMetrics score_warnings(std::span<const WarningTick> ticks, const WarningConfig& c, double dt, double ego_hours);

// Sums several scored sets (e.g. the seeds of one scenario and variant): counts
// and ego hours add, lead times and events concatenate, rates are recomputed.
WarningMetrics merge_warning_metrics(std::span<const WarningMetrics> parts, const WarningConfig& c);

LeadTimeStats lead_time_stats(std::span<const double> lead_times, double bin_width);

nlohmann::ordered_json warning_metrics_to_json(const WarningMetrics& m);

}  // namespace trajfuse
