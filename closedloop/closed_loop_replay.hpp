#pragma once
// `trajfuse closed-loop --replay RUNDIR`: a finished run's ego driven again
// from its recorded commands (ego.csv commanded_speed), headless, with the
// scenario, harness settings, closed-loop config, seed and variant its
// manifest resolved, and how closely the replayed ego followed the recording.
#include <cstdint>
#include <string>

#include "closedloop/closed_loop_output.hpp"
#include "predictor/online_chain.hpp"

namespace trajfuse::sim {

struct ReplayOutcome {
  std::string scenario;
  std::uint64_t seed = 0;
  OnlineVariant variant = OnlineVariant::none;
  ReplayAgreement agreement;  // recorded against replayed ego positions
};

// Writes the replay's run folder to `out_dir`. InputError when `run_dir` is
// not a finished closed-loop run; otherwise as run_closed_loop.
ReplayOutcome replay_closed_loop(const std::string& run_dir, const std::string& out_dir, const std::string& cache_dir);

}  // namespace trajfuse::sim
