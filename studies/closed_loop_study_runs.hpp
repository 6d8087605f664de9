#pragma once
// Reading the run folders of a closed-loop study back (docs/closed_loop.md,
// "Run folder"): metrics.json, ticks.csv, collisions.csv, ego.csv and the
// manifest that marks a folder complete. libsumo-free: the aggregation and
// the report work on files only, so they can be tested on hand-built folders.
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "closedloop/closed_loop_output.hpp"

namespace trajfuse::sim {

// What one run is: the study's unit of work and of resuming.
struct RunKey {
  std::string scenario;
  std::string variant;
  std::uint64_t seed = 0;
};
std::string run_label(const RunKey& k);  // "<scenario>/<variant>/seed-<n>"

// Agents predicted per fallback source (contract: OnlinePrediction::Source).
struct PredictedAgents {
  std::int64_t full = 0, ekf_short = 0, cv_short = 0, standstill = 0;
};

// metrics.json of one run (format trajfuse.closed_loop_metrics/1).
struct RunMetrics {
  RunKey key;
  int egos = 0;
  double ego_distance_m = 0.0;
  double ego_time_s = 0.0;
  std::int64_t collisions = 0;      // distinct pairs involving an ego
  std::int64_t collisions_all = 0;  // distinct pairs
  std::int64_t hard_brakes = 0;
  double progress_m = 0.0;          // mean over the run's egos
  std::optional<double> min_ttc, max_drac, min_pet;  // SSM device; none measured = nullopt
  std::int64_t ticks = 0;
  PredictedAgents predicted_agents;
};

// One row of ticks.csv: a (ego, other) pair within the radius at a tick.
struct RunTick {
  double t = 0.0;
  std::string ego, other;
  double distance = 0.0;
  int predicted_step = 0;  // first conflict step with the predicted future, 0 = none
  int true_step = 0;       // with the recorded (true) future
  bool warning = false;
};

struct RunRecord {
  std::string dir;
  RunMetrics metrics;
  std::vector<RunTick> ticks;            // in file order
  std::vector<CollisionRow> collisions;  // collisions.csv, in file order
  std::set<std::string> egos;            // ego ids seen in ego.csv
};

// True when `dir/manifest.json` exists, parses, has the run format and names
// the same scenario, variant and seed: the run finished and need not be redone.
bool run_is_complete(const std::string& dir, const RunKey& expected);

// Reads a complete run folder. Throws InputError naming the file (and line and
// column for CSV) at fault; a missing manifest is an error too.
RunRecord read_run_folder(const std::string& dir);

}  // namespace trajfuse::sim
