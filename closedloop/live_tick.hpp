#pragma once
// The pure part of `trajfuse live` (issue 19 item 3; closedloop/live.hpp
// drives it from SUMO): one 0.5 s tick given the current track piece of
// every vehicle on the road -> the live samples of every vehicle with a full
// history (or of those within a radius of the egos), the online chain's
// predictions (predictor/online_chain.hpp: baseline, EKF candidates, fusion),
// the egos' collision warnings (eval/warnings.hpp, the closed loop's
// geometry), and the per-stage seconds. The predictions file's lines are
// written here too. libsumo-free, so the benchmark runs it on synthetic
// traffic (bench/bench_live_tick.cpp).
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "eval/warnings.hpp"
#include "formats/windows.hpp"
#include "predictor/online_chain.hpp"
#include "predictor/sample.hpp"
#include "predictor/zstd_stream.hpp"

namespace trajfuse::sim {

inline constexpr const char* kLivePredictionsFormat = "trajfuse.live_predictions/1";

// Seconds of one tick per stage (the stages of timing.json but SUMO's and
// the state read, which the SUMO side measures).
struct LiveStageSeconds {
  double context = 0.0;     // live samples: histories, neighbours, lanes
  double baseline = 0.0, candidates = 0.0, fusion = 0.0;
  double warnings = 0.0;
  double output = 0.0;      // the predictions file (measured by the writer's caller)
  double chain() const { return context + baseline + candidates + fusion; }
};

// Which vehicles are predicted: every one with a full history, or, with
// egos, the egos and every vehicle within `radius` m (centre to centre) of one.
struct LiveSelection {
  std::vector<std::string> egos;  // SUMO vehicle ids
  double radius = 0.0;
};

// A predicted conflict of an ego with another vehicle whose time to conflict
// is within warn_ttc (is_warning), the ego's own prediction as its path.
struct LiveWarning {
  std::string ego, other;
  int predicted_step = 0;
  double distance = 0.0;  // m, centre to centre now
};

struct LiveTickOutput {
  std::int64_t t_ms = 0;
  std::size_t present = 0;   // vehicles on the road now (with a point at t)
  std::size_t selected = 0;  // of those, the ones the selection asks for
  std::vector<std::string> vehicles;  // SUMO id of each prediction
  std::vector<Sample> samples;        // the full-history live samples, same order
  std::vector<OnlinePrediction> predictions;
  std::vector<LiveWarning> warnings;
  LiveStageSeconds seconds;
};

class LiveTicker {
 public:
  // `windows.history` must be the chain's history; `context.map` (the lane
  // graph) may be null (no lanes in the samples).
  LiveTicker(std::unique_ptr<OnlineChain> chain, const WindowConfig& windows, const WindowContext& context,
             const WarningConfig& warnings, LiveSelection selection);

  // `tracks[i]` is the current piece of vehicle `vehicles[i]` (a vehicle
  // that teleported or vanished has a new piece, recorder.hpp, so no
  // history spans a gap); only pieces with a point at t_ms count as present.
  const LiveTickOutput& tick(std::int64_t t_ms, const TrackSet& tracks, const std::vector<std::string>& vehicles);

  // The lanes of the samples' map context (null: none).
  void set_map(const MapProvider* map) { context_.map = map; }
  const OnlineChain& chain() const { return *chain_; }

 private:
  void select(std::int64_t t_ms, const TrackSet& tracks, const std::vector<std::string>& vehicles);
  void find_warnings();

  std::unique_ptr<OnlineChain> chain_;
  WindowConfig windows_;
  WindowContext context_;
  WarningConfig warnings_;
  LiveSelection selection_;
  LiveTickOutput out_;
  std::vector<std::string> agents_;  // track agents asked for this tick
  std::vector<std::string> agent_vehicle_;  // their vehicles
  std::vector<std::vector<Point2>> steps_;  // warnings' scratch
};

// One line of the predictions file (no newline): {"t","id","track","future"}
// with the shortest decimal that reads back to the same double.
void append_live_prediction(std::string& line, double t, const std::string& vehicle, const std::string& track,
                            const Trajectory& future);

// The predictions file: one zstd stream of JSON lines, a header line first
// ({"format": kLivePredictionsFormat, ...the run's `header` keys}), then one
// line per predicted vehicle per tick (docs/architecture.md).
class LivePredictionWriter {
 public:
  LivePredictionWriter(std::ostream& out, const nlohmann::ordered_json& header);
  void write(const LiveTickOutput& tick);
  void finish() { zstd_.finish(); }
  std::size_t records() const { return records_; }

 private:
  ZstdWriter zstd_;
  std::string buffer_;
  std::size_t records_ = 0;
};

}  // namespace trajfuse::sim
