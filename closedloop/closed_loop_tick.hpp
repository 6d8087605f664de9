#pragma once
// The parts of a closed-loop run that need no libsumo (closedloop/closed_loop.hpp
// drives them): the per-tick decision given what the world looks like now,
// the speed command of one control step, and the bookkeeping of ticks, ego
// rows, hard brakes and collisions that metrics.json is written from. The
// SUMO adapter (closed_loop.cpp) only gathers the world and applies commands,
// so everything here is unit-tested on hand-built situations.
#include <array>
#include <cstdint>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "closedloop/closed_loop_output.hpp"
#include "closedloop/ego_controller.hpp"
#include "formats/windows.hpp"
#include "predictor/online_chain.hpp"
#include "predictor/sample.hpp"

namespace trajfuse::sim {

// What one tick plans against, as the world adapter gathered it.
struct TickWorld {
  std::int64_t t_ms = 0;
  EgoSituation ego;
  EgoPath path;                        // the ego's route lanes ahead
  std::vector<Sample> samples;         // the others within warnings.radius (live samples)
  std::vector<std::string> agent_ids;  // the vehicle id of each sample, same order
};

// A vehicle near the ego: its SUMO id and the agent id of its current track
// (they differ once a vehicle was re-inserted after a teleport).
struct NearAgent {
  std::string vehicle;
  std::string agent;
};

// Fills world.samples with the live samples of `near` at world.t_ms, from
// `tracks`, and world.agent_ids with the vehicle id of each. A vehicle
// without a point at t - latency (it appeared less than the perception
// latency ago) gets no sample, so the ids are taken from the samples that
// were built, never paired with `near` by position.
void gather_live_samples(TickWorld& world, const TrackSet& tracks, const std::vector<NearAgent>& near,
                         const WindowConfig& config, const WindowContext& context);

// The branch the online chain takes for an agent with `points` of `history`
// points (online_chain.hpp): the same for every variant on the same traffic.
OnlinePrediction::Source history_source(int points, int history);

// The oracle's prediction of `sample` from the positions it will have after
// each tick (`steps`, possibly short or empty: a vehicle that vanishes is
// held where it was last seen, one never seen ahead where it is now), padded
// to `horizon` points. `steps` comes back padded, as it was forecast.
OnlinePrediction oracle_prediction(const Sample& sample, std::vector<Point2>& steps, int history, int horizon);

// One tick decided: the controller's decision against the predicted
// footprints and the pair records (predicted conflicts against the nominal
// plan; the true steps are filled in after the run, fill_true_steps).
struct TickOutcome {
  EgoDecision decision;
  TickRecord record;
};
TickOutcome decide_tick(const EgoController& controller, const WarningConfig& warnings, const TickWorld& world,
                        std::span<const OnlinePrediction> predicted);

// One control step's speed command: the nominal law now under the tick's
// acceleration cap, unless a replayed command replaces it.
struct ControlCommand {
  double nominal_accel = 0.0, chosen_accel = 0.0, commanded_speed = 0.0;
  bool signal_stop = false;
};
ControlCommand control_command(const EgoController& controller, const EgoSituation& ego, double cap,
                               std::optional<double> replayed = std::nullopt);

// Everything a run accumulates for metrics.json and the CSV files.
class RunBook {
 public:
  RunBook(std::string ego, double hard_brake_threshold);

  // A collision SUMO reports; kept once per unordered pair of vehicles.
  void on_collision(CollisionRow row);
  // The ego entered the network at t_ms (again, after a removal).
  void on_ego_departed(std::int64_t t_ms);
  void on_tick(TickRecord record, std::span<const OnlinePrediction> predicted);
  // One control step of the ego: its row, and its odometer (m) for the distance driven.
  void on_control_step(EgoRow row, double odometer);
  void on_replay_missing() { ++log_.replay_missing; }

  std::int64_t ego_depart_ms() const { return ego_depart_ms_; }
  const RunLog& log() const { return log_; }
  RunLog& log() { return log_; }

 private:
  RunLog log_;
  double hard_brake_threshold_;
  std::int64_t ego_depart_ms_ = -1;
  double first_odometer_ = 0.0;
  bool in_hard_brake_ = false;
  std::set<std::pair<std::string, std::string>> pairs_;
};

}  // namespace trajfuse::sim
