#pragma once
// `trajfuse live` (issue 19 item 3; docs/closed_loop.md "trajfuse live"):
// SUMO headless on any scenario (a scenario YAML, a .sumocfg, or net +
// routes, exactly as `trajfuse simulate` runs it: sim/run.hpp's run, its
// warm-up, stressors and recorder), and at every 0.5 s recording tick every
// vehicle with a full history (or every vehicle within a radius of the
// egos) predicted by the online chain (baseline, EKF candidates, fusion),
// with the egos' collision warnings. The output folder:
//   predictions.jsonl.zst  one line per predicted vehicle per tick (format
//                          trajfuse.live_predictions/1, docs/architecture.md)
//   warnings.csv           t,ego,other,predicted_step,distance
//   summary.json           ticks, vehicles per tick, predictions, warnings
//   timing.json            per-stage totals, per-tick mean and p95, per-tick rows
//   manifest.json          format trajfuse.live/1, written last
//   sumo.log
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "closedloop/closed_loop_config.hpp"
#include "closedloop/live_tick.hpp"
#include "predictor/baseline_registry.hpp"
#include "predictor/online_chain.hpp"
#include "scenario/scenario.hpp"
#include "scenario/sim_config.hpp"
#include "sim/run.hpp"
#include "sim/vehicle_states.hpp"

namespace trajfuse::sim {

inline constexpr const char* kLiveFormat = "trajfuse.live/1";
inline constexpr const char* kLiveSummaryFormat = "trajfuse.live_summary/1";
inline constexpr const char* kLiveTimingFormat = "trajfuse.live_timing/1";

struct LiveRequest {
  Scenario scenario;
  SimConfig sim;
  std::string sim_config_file;
  ClosedLoopConfig config;  // its `warnings:` section
  std::string config_file;
  PredictorConfig predictor;
  std::string predictor_config_file;
  OnlineVariant variant = OnlineVariant::fused;
  std::string baseline = "cv";  // predictor registry name (baseline, fused)
  BaselineOptions baseline_options;
  std::string baseline_config_file;
  std::string fusion_checkpoint;  // fused
  LiveSelection selection;
  StateRead state_read = StateRead::getters;
  // SUMO stepping on one thread, the prediction and output of the tick
  // before on another (closedloop/live_pipeline.hpp); the outputs are the
  // same either way, only timing.json differs. Off by default (`trajfuse
  // live --pipeline`): on this shared 2-core machine it was not faster
  // (bench/README.md, "Real time at 5,000 vehicles").
  bool pipeline = false;
  // Extra SUMO options (--sumo-threads, --action-step-length), after the run's own.
  std::vector<std::string> sumo_args;
  std::uint64_t seed = 0;
  std::string out_dir;
  std::string cache_dir;
  std::function<void(const RunProgress&)> progress;
};

struct LiveSummary {
  std::size_t ticks = 0, predictions = 0, warnings = 0;
  std::size_t max_vehicles = 0;
  double wall_seconds = 0.0;
};

// The chain of a request: InputError for a missing or mismatched checkpoint
// or an unknown baseline, before anything runs.
std::unique_ptr<OnlineChain> make_live_chain(const LiveRequest& request);

// Runs and writes the folder (built beside it, moved in at the end: a failed
// run leaves an earlier complete one intact). InputError for bad input
// (SUMO cannot load the scenario: SUMO's message), RuntimeFailure for SUMO
// errors mid-run or a failing predictor.
LiveSummary run_live(const LiveRequest& request);

}  // namespace trajfuse::sim
