#pragma once
// Runs a sweep (or one shard of it): every job as its own `trajfuse` process
// (libsumo holds one simulation per process) in its own folder, up to `jobs`
// at once, each attempt bounded by the config's timeout, runtime failures
// retried. Output folder:
//   plan.json     trajfuse.sweep-plan/1: which sweep and shard the folder holds
//   jobs/<id>/    the job's own outputs (manifest.json last) and job.log
//   sweep.json    trajfuse.sweep/1, written at the end: one record per job
//                 (status, fields, the command that reruns it); `merge` reads it
//   summary.json, summary.md, summary.csv   (studies/sweep_summary.hpp)
//   timing.json   wall-clock times: the only file that differs between runs
// A job whose folder holds a complete manifest.json is done; a rerun of the
// same command into the same folder skips it and redoes the others.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "studies/sweep_grid.hpp"
#include "studies/sweep_shard.hpp"

namespace trajfuse::sim {

inline constexpr const char* kSweepPlanFormat = "trajfuse.sweep-plan/1";
inline constexpr const char* kSweepRecordFormat = "trajfuse.sweep/1";

struct SweepRunOptions {
  std::string out_dir;
  int jobs = 1;
  Shard shard;
  std::string executable;     // the trajfuse binary each job runs
  bool progress_bar = false;  // one redrawn line (stderr is a terminal) instead of a line per job
  double kill_grace = 3.0;    // s between SIGTERM and SIGKILL of a timed-out job
};

struct SweepRunResult {
  std::size_t jobs = 0;     // in this shard
  std::size_t resumed = 0;  // already complete before this run
  std::size_t ran = 0;
  std::vector<std::string> failures;  // "id: what happened\n  rerun: command"
};

// Identity of a sweep: SHA-256 of the config's bytes and of every scenario
// file it names (their contents, not their paths).
std::string sweep_config_hash(const SweepConfig& config);

// Throws InputError for an output folder that holds another sweep or shard,
// or that another sweep is running in; RuntimeFailure when interrupted
// (SIGINT/SIGTERM: the running jobs are killed, the finished ones kept).
SweepRunResult run_sweep(const SweepConfig& config, const SweepRunOptions& options);

// True when `dir` holds a complete manifest.json (written last by every job).
bool job_complete(const std::string& dir);

}  // namespace trajfuse::sim
