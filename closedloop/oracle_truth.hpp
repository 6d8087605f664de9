#pragma once
// The recorded-truth oracle of the closed loop (docs/closed_loop.md, "The
// oracle"). SUMO's saveState/loadState look-ahead does not carry a vehicle's
// lane-change manoeuvre (eclipse-sumo/sumo #2380), so the look-ahead oracle
// disturbs exactly the scripted cut-ins it should foresee. The recorded-truth
// oracle instead reads the others' futures from an earlier run of the same
// scenario and seed (its tracks.csv). Iterated (each run reading the one
// before), it reaches a fixed point where the futures it was given are the
// ones that happened: `oracle_max_error_m` in metrics.json measures how far
// from that point a run is.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/child_runner.hpp"
#include "formats/tracks_csv.hpp"
#include "predictor/types.hpp"

namespace trajfuse::sim {

class RecordedFutures {
 public:
  // Reads RUN_DIR/tracks.csv (a closed-loop run folder). InputError naming
  // the file when it is missing or malformed.
  static RecordedFutures read(const std::string& run_dir);
  // From tracks already in memory (tests).
  explicit RecordedFutures(const TrackSet& tracks);
  RecordedFutures() = default;

  // The vehicle's centre at t_ms + k * tick_ms, k = 1..horizon. Where the
  // recording has no point (the vehicle left, or was not there), the last
  // known future point is held, and `now` before any.
  std::vector<Point2> future(const std::string& vehicle, std::int64_t t_ms, std::int64_t tick_ms, int horizon,
                             const Point2& now) const;
  // The recorded centre at t_ms, or nullptr.
  const Point2* at(const std::string& vehicle, std::int64_t t_ms) const;

 private:
  // SUMO vehicle id -> time (ms) -> centre. Track pieces after a gap
  // ("<id>~2") are the same vehicle.
  std::map<std::string, std::map<std::int64_t, Point2>> points_;
};

// One forecast the ego acted on: the vehicle, when, and the predicted centres.
struct OracleForecast {
  std::string vehicle;
  std::int64_t t_ms = 0;
  std::vector<Point2> steps;
};

// The largest distance between a forecast point and where the vehicle really
// was at that time (the run's own tracks); points the tracks do not have are
// skipped. 0 with nothing to compare.
double max_forecast_error(const std::vector<OracleForecast>& forecasts, const TrackSet& tracks, std::int64_t tick_ms);

}  // namespace trajfuse::sim

namespace trajfuse::sim {

// The fixed-point iteration behind the closed loop's `oracle` (each
// iteration a `trajfuse closed-loop` child, since libsumo holds one
// simulation per process): iteration 0 runs `none`, iteration k the oracle
// on the tracks of iteration k-1, until a run's forecasts were within
// `tolerance_m` of what happened (metrics.json oracle_max_error_m) or
// `max_iterations` oracle runs have been made.
struct OracleIterationRequest {
  std::vector<std::string> base_argv;  // exe closed-loop --scenario F --seeds N [--config ...] ...
  std::string work_dir;                // iteration k goes to work_dir/<k>, its log to work_dir/<k>.log
  int max_iterations = 10;
  double tolerance_m = 1e-3;
  ChildLimits limits;                  // per iteration (closed-loop --run-timeout)
};
struct OracleIterationResult {
  std::string last_dir;   // the last iteration's run folder (the truth of the final run)
  int iterations = 0;     // oracle runs made (iteration 0, the `none` run, not counted)
  double error_m = 0.0;   // oracle_max_error_m of the last one
  bool converged = false;
};
// work_dir starts empty and keeps only the last iteration's folder.
// RuntimeFailure naming the iteration, its log's error line and its rerun
// command when a child fails or times out (common/child_runner.hpp).
OracleIterationResult iterate_oracle(const OracleIterationRequest& request);

}  // namespace trajfuse::sim
