#pragma once
// What a closed-loop run records while it runs, and how the run folder is
// written from it (closedloop/closed_loop.hpp lists the files). Split from the loop
// so that the loop reads as the control cycle.
#include <array>
#include <chrono>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "formats/tracks_csv.hpp"
#include "predictor/types.hpp"
#include "scenario/compiler.hpp"

namespace trajfuse::sim {

struct ClosedLoopConfig;
struct ClosedLoopRunOptions;
struct Scenario;
struct SimConfig;

struct PairRecord {
  std::string other;  // vehicle id
  std::string track;  // its track piece (recorder agent id) for the true future
  Point2 now = Point2::Zero();
  double heading = 0.0, length = 0.0, width = 0.0, distance = 0.0;
  int predicted_step = 0;
  int true_step = 0;
};

struct TickRecord {
  std::int64_t t_ms = 0;
  Point2 ego_now = Point2::Zero();
  double ego_heading = 0.0, ego_length = 0.0, ego_width = 0.0;
  std::vector<Point2> plan;  // the nominal plan, ticks 1..horizon
  std::vector<PairRecord> pairs;
};

struct EgoRow {
  std::int64_t t_ms = 0;
  std::string ego;
  Point2 position = Point2::Zero();
  double heading = 0.0, speed = 0.0, accel = 0.0, commanded_speed = 0.0, nominal_accel = 0.0, chosen_accel = 0.0;
  bool warning = false, signal_stop = false;
};

struct CollisionRow {
  double t = 0.0;
  std::string collider, victim, type, lane;
  double pos = 0.0;
  bool involves_ego = false;
};

struct RunLog {
  std::string ego;
  std::size_t egos = 0;
  double ego_distance = 0.0;  // m driven (SUMO odometer)
  double ego_time = 0.0;      // s on the road
  std::size_t hard_brakes = 0;
  std::size_t replay_missing = 0;
  std::array<std::size_t, 4> sources{};  // full, ekf_short, cv_short, standstill
  std::vector<TickRecord> ticks;
  std::vector<EgoRow> ego_rows;
  std::vector<CollisionRow> collisions;  // one per distinct pair
  std::optional<double> oracle_max_error_m;  // oracle runs: forecast against what happened
};

// Commanded speeds of an earlier run's ego.csv, by (ego, t in ms).
class ReplayCommands {
 public:
  void add(const std::string& ego, std::int64_t t_ms, double speed) { speeds_[{ego, t_ms}] = speed; }
  std::optional<double> find(const std::string& ego, std::int64_t t_ms) const;
  std::size_t size() const { return speeds_.size(); }

 private:
  std::map<std::pair<std::string, std::int64_t>, double> speeds_;
};
// InputError naming file, line and column for a malformed file (read by
// header name: columns t, ego, commanded_speed).
ReplayCommands read_replay_commands(const std::string& path);

// How closely a replay followed its recording: the ego positions of two
// ego.csv files matched by (ego, time as written).
struct EgoPosition {
  std::string ego, t;
  Point2 position = Point2::Zero();
};
std::vector<EgoPosition> read_ego_positions(const std::string& path);  // columns t, ego, x, y
struct ReplayAgreement {
  std::size_t recorded = 0;  // distinct (ego, t) of the recording
  std::size_t matched = 0;   // of those, present in the replay
  double largest_difference_m = 0.0;
};
ReplayAgreement compare_ego_positions(const std::vector<EgoPosition>& recorded,
                                      const std::vector<EgoPosition>& replayed);

// The true step of every pair: the other's recorded future (held at its last
// point when it vanished) against the ego's nominal plan.
void fill_true_steps(RunLog& log, const TrackSet& tracks, const ClosedLoopConfig& config, int horizon,
                     std::int64_t tick_ms);

// SSM device output: extremes over all conflicts; nullopt when none measured.
struct SsmExtremes {
  std::optional<double> min_ttc, max_drac, min_pet;
};
SsmExtremes read_ssm_extremes(const std::string& path);

struct FinishedRun {
  const Scenario* scenario = nullptr;
  const SimConfig* sim = nullptr;
  const ClosedLoopConfig* config = nullptr;
  const ClosedLoopRunOptions* options = nullptr;
  std::string sumo_version;
  std::vector<std::string> inputs;  // file names kept in inputs/
  bool ssm = false;
  nlohmann::ordered_json event_counts, stressor_counts, timing;
  std::vector<double> tick_costs_us;
  double begin_s = 0.0, end_s = 0.0;
  std::chrono::steady_clock::time_point total_seconds_start;
};

class RunFolder {
 public:
  // Creates the folder and removes what an earlier run left (manifest first).
  explicit RunFolder(std::string dir);
  std::string path(const std::string& name) const;
  // Copies the SUMO inputs into inputs/ and writes inputs/replay.sumocfg; returns the file names.
  std::vector<std::string> keep_inputs(const SumoInputs& in, std::uint64_t seed, double step_length) const;
  // Every file, manifest.json last.
  void write(const FinishedRun& run, const RunLog& log, const TrackSet& tracks) const;

 private:
  std::string dir_;
};

}  // namespace trajfuse::sim
