#pragma once
// One headless scenario run: compile, start libsumo, warm up, record every
// vehicle while stressors act, close. Returns the tracks and the lane graph
// the windows need, plus what happened (for the manifest).
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "formats/tracks_csv.hpp"
#include "scenario/compiler.hpp"
#include "sim/lane_graph.hpp"
#include "sim/recorder.hpp"
#include "sim/vehicle_states.hpp"
#include "scenario/scenario.hpp"
#include "sim/session.hpp"
#include "scenario/sim_config.hpp"

namespace trajfuse::sim {

struct RunProgress {
  double time = 0.0;  // s, simulation time now
  double end = 0.0;   // s, when the run ends
  std::size_t vehicles = 0;
};

// What a run hands `RunOptions::on_tick` at every recording tick (trajfuse
// live): the recorder just updated, the vehicles on the road, and this
// tick's stage seconds: SUMO's steps and the state reads since the tick time
// before (a warm-up tick time too, so the first recorded tick does not carry
// the whole warm-up), wall clock and CPU of this thread.
struct RecordingTick {
  std::int64_t t_ms = 0;
  const Recorder* recorder = nullptr;
  const std::vector<std::string>* ids = nullptr;
  const LaneGraph* lanes = nullptr;
  double sumo_step_seconds = 0.0;
  double record_seconds = 0.0;  // state read, subscriptions included
  double sumo_step_cpu_seconds = 0.0, record_cpu_seconds = 0.0;
};

struct RunOptions {
  std::uint64_t seed = 0;
  std::string cache_dir;  // default_cache_dir() when empty
  std::string log_path;   // SUMO's message log; none when empty
  std::function<void(const RunProgress&)> progress;  // called about once per simulated second
  // trajfuse live: called after recording each tick; the recorder keeps only
  // the last `keep_last` points of each track (0: all, as simulate needs);
  // the states are read by getters or subscriptions (sim/vehicle_states.hpp).
  std::function<void(const RecordingTick&)> on_tick;
  std::size_t keep_last = 0;
  StateRead state_read = StateRead::getters;
  std::vector<std::string> sumo_args;  // extra SUMO options, after the run's own (trajfuse live)
};

struct RunResult {
  TrackSet tracks;
  LaneGraph lanes;
  SumoInputs inputs;
  std::string sumo_version;
  std::vector<std::string> sumo_options;  // as passed, input paths reduced to file names
  std::int64_t begin_ms = 0;         // simulation time at start
  std::int64_t record_start_ms = 0;  // after the warm-up
  std::int64_t end_ms = 0;           // when the run stopped
  bool ended_early = false;          // the scenario ran out of vehicles
  std::size_t steps = 0;
  std::size_t vehicle_steps = 0;
  std::size_t vehicles = 0;          // distinct vehicles recorded
  std::size_t collisions = 0;        // distinct colliding pairs (SUMO's collision list)
  std::size_t teleports = 0;
  bool ego_seen = false;
  nlohmann::ordered_json stressors;  // events started per kind
  double compile_seconds = 0.0;
  double simulate_seconds = 0.0;     // the whole loop, the stages below included
  double sumo_step_seconds = 0.0;    // inside SUMO's own step
  double record_seconds = 0.0;       // reading every vehicle's state at the recording ticks
  double sumo_step_cpu_seconds = 0.0;  // the same two as CPU seconds of this thread
  double record_cpu_seconds = 0.0;
};

// Inserts the scenario's ego (`ego:` with `depart`) once its departure time
// has come, on its route (default: the family's main route).
class EgoInserter {
 public:
  EgoInserter(const Scenario& s, const SumoInputs& in);
  // Call before every step; true on the step it inserts the ego.
  bool update(const SumoSession& session, std::int64_t t_ms);

 private:
  std::string id_, type_;
  std::vector<std::string> route_;
  std::int64_t depart_ms_ = 0;
  bool done_ = false;
};

// The sumo options for a run (without the program name).
std::vector<std::string> sumo_options(const Scenario& s, const SimConfig& config, const SumoInputs& in,
                                      std::uint64_t seed, const std::string& log_path,
                                      const std::vector<std::string>& extra = {});

RunResult run_scenario(const Scenario& s, const SimConfig& config, const RunOptions& options);

}  // namespace trajfuse::sim
