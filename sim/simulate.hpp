#pragma once
// `trajfuse simulate`: one scenario, one seed -> an output folder with
//   tracks.csv     every vehicle at every recording tick (formats/tracks_csv.hpp)
//   samples.jsonl  the windows (formats/windows.hpp), format trajfuse.samples/1,
//                  or samples.jsonl.zst, the same compact (predictor/sample_compact.hpp)
//   timing.json    wall-clock times and host (the only non-deterministic file)
//   manifest.json  format trajfuse.simulate/1: scenario, seed, SUMO version,
//                  provenance, counts per regime; written last, so a folder
//                  with a manifest is complete
//   sumo.log       SUMO's own warnings and errors
#include <cstdint>
#include <functional>
#include <string>

#include "formats/windows.hpp"
#include "sim/run.hpp"
#include "scenario/scenario.hpp"
#include "scenario/sim_config.hpp"

namespace trajfuse::sim {

inline constexpr const char* kSimulateFormat = "trajfuse.simulate/1";
inline constexpr const char* kTimingFormat = "trajfuse.timing/1";

struct SimulateRequest {
  Scenario scenario;
  SimConfig config;
  std::string config_file;  // where config came from ("" = built-in defaults)
  std::uint64_t seed = 0;
  std::string out_dir;
  std::string cache_dir;    // default_cache_dir() when empty
  bool compact_samples = false;  // samples.jsonl.zst instead of samples.jsonl
  std::function<void(const RunProgress&)> progress;
};

struct SimulateSummary {
  std::size_t tracks = 0;
  std::size_t track_points = 0;
  std::size_t vehicles = 0;
  WindowStats windows;
  double wall_seconds = 0.0;
};

SimulateSummary simulate(const SimulateRequest& request);

// Shared with trajfuse live (closedloop/live.hpp): the manifest's
// "sumo.inputs" (file names and SHA-256, or the compiled scenario's key),
// and timing.json's host and finishing time.
nlohmann::ordered_json sumo_inputs_json(const SumoInputs& in);
std::string host_name();
std::string utc_timestamp();

}  // namespace trajfuse::sim
