#pragma once
// One closed-loop run (issue #7; docs/scenarios.md "Closed loop"): one
// scenario, one seed, one predictor variant, in this process (libsumo runs
// one simulation per process). The ego leaves SUMO's safety logic (speed mode
// 32), and trajfuse sets its speed every control step from the ego
// controller (closedloop/ego_controller.hpp), which plans every tick against the
// others' predicted futures from the online chain (predictor/online_chain.hpp).
//
// The run folder (all CSV with a header, numbers with 17 significant digits):
//   ego.csv, ticks.csv, tracks.csv, collisions.csv, metrics.json,
//   inputs/ (the SUMO inputs, a replay.sumocfg), ssm.xml (when on),
//   timing.json, sumo.log, and manifest.json written last.
//
// `oracle` has two sources of "truth" (docs/closed_loop.md, "The oracle"):
// with `oracle_truth` the others' futures are read from an earlier run of the
// same scenario and seed (closedloop/oracle_truth.hpp; iterated, a fixed point is a
// true oracle); without, every tick the simulation state is saved, run on for
// the horizon with the ego on its nominal plan (stressors and scripted events
// replayed on copies), the others' positions are taken as their futures, and
// the state is loaded back. SUMO 1.15 does not restore a state bit for bit: a
// lane-change manoeuvre is not in the state (eclipse-sumo/sumo #2380), so the
// look-ahead stalls the scripted cut-ins it should foresee. Either way
// metrics.json `oracle_max_error_m` is the largest distance between what the
// oracle forecast and what happened. The SSM device is off for the oracle
// (the look-ahead's conflicts would be counted).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "predictor/online_chain.hpp"
#include "predictor/predictor.hpp"
#include "closedloop/closed_loop_config.hpp"
#include "scenario/scenario.hpp"
#include "scenario/sim_config.hpp"

namespace trajfuse::sim {

inline constexpr const char* kClosedLoopRunFormat = "trajfuse.closed_loop_run/1";
inline constexpr const char* kClosedLoopMetricsFormat = "trajfuse.closed_loop_metrics/1";
inline constexpr const char* kEgoCsvHeader =
    "t,ego,x,y,heading,speed,accel,commanded_speed,nominal_accel,chosen_accel,warning,signal_stop";
inline constexpr const char* kTicksCsvHeader = "t,ego,other,distance,predicted_step,true_step,warning";
inline constexpr const char* kCollisionsCsvHeader = "t,collider,victim,type,lane,pos,involves_ego";

struct ClosedLoopRunOptions {
  std::uint64_t seed = 0;
  OnlineVariant variant = OnlineVariant::cv;
  std::string baseline_checkpoint, fusion_checkpoint, external_command;  // as the variant needs
  std::string cache_dir;  // default_cache_dir() when empty
  std::string out_dir;
  std::string replay_commands;  // ego.csv of an earlier run: replay its commanded speeds instead of planning
  std::string oracle_truth;     // oracle only: a run folder whose tracks.csv gives the others' futures
  int oracle_iterations = 0;    // fixed-point iterations this oracle run closes (metrics; 0: not iterated)
  // Additions beyond the contract:
  std::string config_file;           // where the ClosedLoopConfig came from (manifest)
  std::string sim_config_file;       // where the SimConfig came from ("" = built-in, = configs/sim.yaml)
  PredictorConfig predictor;         // the online chain's settings (configs/predictor.yaml)
  std::optional<double> duration;    // s; overrides the scenario's duration when set
  // Builds the baseline Predictor for baseline/fused/external (tests inject
  // one); unset: context_net from baseline_checkpoint, or external_command.
  std::function<std::unique_ptr<Predictor>()> make_baseline;
};

// One closed-loop run as an object a runner drives (after nuPlan's
// Simulation): the constructor sets up (checks, run folder, online chain,
// compiled scenario, libsumo session, recorder, stressors, ego inserter);
// propagate() advances one SUMO step and, on the ego's control steps, plans
// (every tick: live samples -> predictions -> nominal plan -> planner ->
// warnings and pair records) and commands it; finish() closes SUMO and
// writes the run folder, manifest.json last. The decisions themselves are
// pure (closedloop/closed_loop_tick.hpp); this is the libsumo adapter.
// Throws RuntimeFailure (SUMO error, predictor failure) naming scenario,
// seed, variant and time; InputError for bad options (a missing checkpoint,
// an unreadable replay file).
class ClosedLoopSimulation {
 public:
  ClosedLoopSimulation(const Scenario& scenario, const SimConfig& sim, const ClosedLoopConfig& config,
                       const ClosedLoopRunOptions& options);
  ~ClosedLoopSimulation();
  ClosedLoopSimulation(const ClosedLoopSimulation&) = delete;
  ClosedLoopSimulation& operator=(const ClosedLoopSimulation&) = delete;

  bool is_running() const;
  void propagate();
  void finish();
  std::int64_t time_ms() const;  // simulation time now
  // Saves the simulation state, takes one step (unrecorded, unscripted) and
  // loads the state back, as the look-ahead oracle does around every
  // look-ahead, then re-issues what the state does not carry (the ego's and
  // the scripted events' modes): what a restore keeps, testable on any run.
  void reload_state();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Runs and writes the run folder; manifest.json last (the runner of
// ClosedLoopSimulation: propagate while running, then finish).
void run_closed_loop(const Scenario& scenario, const SimConfig& sim, const ClosedLoopConfig& config,
                     const ClosedLoopRunOptions& options);

}  // namespace trajfuse::sim
