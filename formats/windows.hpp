#pragma once
// Windows: tracks -> samples (docs/architecture.md, "Sample"; method.md section 1).
// Every agent-time with a full history and future becomes one sample with its
// neighbours, its map context and its regime labelled from the truth
// (method.md section 9). Perception noise (position noise, dropped
// observations, latency) changes only what a predictor would see: the
// histories of the agent and its neighbours. Futures and regimes stay clean.
#include <array>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "formats/regime.hpp"
#include "formats/tracks_csv.hpp"
#include "predictor/predictor_config.hpp"
#include "predictor/sample.hpp"

namespace trajfuse {

inline constexpr const char* kSamplesFormat = "trajfuse.samples/1";

struct WindowConfig {
  // The sample geometry of method.md section 1; defaults are the predictor's.
  double dt = PredictorConfig{}.dt;          // s between points
  int history = PredictorConfig{}.history;   // H points, the last one is "now"
  int horizon = PredictorConfig{}.horizon;   // T future points
  double stride = 0.5;                       // s between consecutive windows of one agent
  double neighbor_radius = 50.0;             // m, centre to centre at "now"
  int neighbor_history = 8;                  // points of each neighbour's history, at most
  RegimeConfig regime;                       // method.md section 9 thresholds

  // Throws InputError naming `where` and the key (dotted as in configs/sim.yaml).
  void validate(const std::string& where) const;
};

// What a perception stack would add on top of exact positions. Applied per
// recorded point, once, so overlapping windows see the same observation.
struct PerceptionConfig {
  double position_sigma = 0.0;    // m, Gaussian noise on x and y independently
  double drop_probability = 0.0;  // a dropped observation repeats the last delivered one
  double latency = 0.0;           // s: histories end this long before "now"

  void validate(const std::string& where) const;
};

// Map context for one agent at one time, e.g. the lane graph of a SUMO network.
class MapProvider {
 public:
  virtual ~MapProvider() = default;
  // Centrelines of the lanes reachable ahead of `now` (the agent's truth point).
  virtual std::vector<LaneCenterline> lanes_ahead(const TrackPoint& now) const = 0;
};

struct WindowContext {
  std::uint64_t seed = 0;            // perception noise stream
  PerceptionConfig perception;
  const MapProvider* map = nullptr;  // no map context when null
  std::string ego_agent;             // agent id of the ego ("" = no ego)
};

struct WindowStats {
  std::size_t samples = 0;
  std::array<std::size_t, kNumRegimes> regimes{};
  nlohmann::ordered_json regimes_to_json() const;  // {"cv": n, ...} and shares
};

// Sample id, stable across runs: "<scene>/<agent>/<t in integer ms>".
std::string sample_id(const std::string& scene, const std::string& agent, std::int64_t t_ms);

// Calls `emit` for every sample, ordered by scene, then time, then agent.
// Tracks must be sorted (sort_tracks). Windows of one scene start at the
// scene's first time and follow every `stride`.
using SampleSink = std::function<void(const Sample&)>;
WindowStats build_windows(const TrackSet& tracks, const WindowConfig& config,
                          const WindowContext& context, const SampleSink& emit);

// Convenience: all samples in a vector.
std::vector<Sample> build_samples(const TrackSet& tracks, const WindowConfig& config,
                                  const WindowContext& context = {});

// Online (the closed loop): what a predictor sees of `agents` (track agent
// ids) at `t_ms`, from tracks recorded up to then: the same history,
// perception, neighbours and map as build_windows, but the history holds the
// consecutive points (dt apart) ending at t_ms - latency, from 1 up to
// `config.history` of them, and there is no future, regime or ego future.
// Agents without a point at t_ms - latency are left out; order follows `agents`.
// Tracks must be of one scene and sorted by time.
std::vector<Sample> build_live_samples(const TrackSet& tracks, std::int64_t t_ms,
                                       const std::vector<std::string>& agents, const WindowConfig& config,
                                       const WindowContext& context);
// The same samples, into `out` (resized to them): the Samples already in it,
// a tick before's, are refilled in place, their strings, points and
// neighbours' buffers reused. In a city every vehicle has dozens of
// neighbours; allocating them afresh every tick was most of the context
// build (bench/README.md, "City scale", per-vehicle cost and congestion).
void build_live_samples_into(const TrackSet& tracks, std::int64_t t_ms, const std::vector<std::string>& agents,
                             const WindowConfig& config, const WindowContext& context, std::vector<Sample>& out);

// The positions a perception stack would report for `track` (same length as
// its points): truth + N(0, sigma^2) per axis, with dropped observations
// repeating the previous reported one (the first point is never dropped).
// Deterministic in (seed, scene, agent, point index), independent of order.
std::vector<Point2> observed_positions(const Track& track, const PerceptionConfig& perception,
                                       std::uint64_t seed);

nlohmann::ordered_json window_config_to_json(const WindowConfig& c);
nlohmann::ordered_json perception_config_to_json(const PerceptionConfig& c);

}  // namespace trajfuse
