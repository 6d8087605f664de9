#pragma once
// `trajfuse closed-loop` over many runs (docs/closed_loop.md): every
// (scenario, seed, variant) is its own child process (libsumo holds one
// simulation per process) writing DIR/runs/<scenario>/<variant>/seed-<n>,
// N at a time; finished runs (a complete manifest) are kept on a rerun; the
// finished runs are aggregated into closed_loop.json, events.csv, the report
// and the encounter figures, and DIR/manifest.json is written last.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "closedloop/closed_loop_config.hpp"
#include "common/child_runner.hpp"
#include "scenario/sim_config.hpp"
#include "studies/closed_loop_study_runs.hpp"

namespace trajfuse::sim {

inline constexpr const char* kClosedLoopStudyManifestFormat = "trajfuse.closed_loop_study/1";

struct StudyRequest {
  std::vector<std::string> scenario_files;
  std::string seeds;                   // "A..B" or "A"
  std::vector<std::string> variants;   // online chain names (predictor/online_chain.hpp)
  std::string out_dir;
  int jobs = 1;
  std::string config_file;             // configs/closed_loop.yaml layout; "" = built-in defaults
  std::string sim_config_file;         // configs/sim.yaml layout; "" = built-in defaults (passed on)
  std::string baseline_checkpoint;     // baseline, fused: context_net checkpoint
  std::string fusion_checkpoint;       // fused
  std::string external_command;        // external
  std::string cache_dir;               // passed on to every run ("" = the runs' default)
  std::optional<double> duration;      // s recorded, overriding every scenario's (passed on)
  std::vector<std::string> sets;       // --set key.path=value on every scenario (passed on)
  std::optional<int> oracle_iterations;  // --oracle-iterations, passed on to the oracle's runs when given
  std::string executable;              // the trajfuse started per run (apps/self_executable.hpp)
  double run_timeout = kDefaultChildTimeout;  // s per run (--run-timeout); then its process group is killed
  int bootstrap_resamples = 0;         // from EvalConfig when 0 (set by plan_study)
  std::uint64_t bootstrap_seed = 0;
  double bootstrap_confidence = 0.0;
  std::function<void(const std::string&)> progress;  // one line per finished run; may be empty
};

// "7" or "1..20" (inclusive, A <= B, at most kMaxSeedsInRange seeds:
// studies/seed_range.hpp). InputError naming --seeds and the token otherwise.
std::vector<std::uint64_t> parse_seed_range(const std::string& text);

// One run of the grid and the command line that (re)runs it.
struct PlannedRun {
  RunKey key;
  std::string scenario_file;  // absolute
  std::string dir;            // DIR/runs/<scenario>/<variant>/seed-<n>
  std::string log;            // <dir>.log: the child's stdout and stderr
  std::vector<std::string> argv;
};

struct StudyPlan {
  std::vector<std::string> scenario_names;  // in the order given
  std::vector<std::string> scenario_files;  // absolute, same order
  std::vector<std::uint64_t> seeds;
  std::vector<std::string> variants;
  ClosedLoopConfig config;
  SimConfig sim;                            // the harness settings of every run
  std::string config_hash;                  // sha256 of the resolved closed-loop config
  std::vector<PlannedRun> runs;             // scenario, variant, seed order
  int bootstrap_resamples = 0;
  std::uint64_t bootstrap_seed = 0;
  double bootstrap_confidence = 0.0;
};

// Validates everything before anything runs (exit 2 naming the flag): the
// scenario files (strictly read, names unique), seeds, variant names (no
// repeats), the inputs each variant needs (baseline/fused: a loadable
// --baseline-checkpoint; fused: a loadable --fusion-checkpoint; external:
// --external) and no such input that no variant uses, the config, --jobs.
StudyPlan plan_study(const StudyRequest& request);

// One scenario, one seed, one variant: the CLI runs it in this process into --out.
bool is_single_run(const StudyPlan& plan);

struct StudyOutcome {
  int planned = 0, reused = 0, ran = 0, failed = 0;
  std::vector<std::string> failures;  // one line each: the run, why, and the command that reruns it
  std::vector<std::string> written;   // files of the study folder, relative
};

// Runs what is not finished yet, N at a time, aggregates the finished runs,
// writes the report and then manifest.json. Failed runs are named (with their
// rerun command) and left out of every number; the caller exits 3 if any failed.
StudyOutcome run_study(const StudyRequest& request, const StudyPlan& plan);

}  // namespace trajfuse::sim
