#pragma once
// `trajfuse run`: the whole study as a fixed sequence of steps, each an
// ordinary `trajfuse` command run as a child process (the same commands the
// README lists, so any step can be rerun by hand from its logged command):
//
//   simulate     every family x seed, in parallel (the sweep runner)  -> sim/
//   split        train / held-out / evaluation samples by seed        -> data/
//   baseline     train-baseline on train, epoch chosen on held-out    -> models/context_net.json
//   predict      the frozen baseline on train+held-out and eval, cv   -> predictions/
//   fusion       train-fusion, checkpoint chosen on held-out          -> models/fusion.json
//   fuse         the fusion model on the evaluation samples           -> predictions/fused_eval.jsonl
//   evaluate     fused vs baseline, and the baselines side by side    -> evaluation/
//   closed-loop  every variant on the conflict scenarios, paired seeds -> closed_loop/
//   transfer     paper Table 2, when the config has it                 -> transfer/
//   ablation     variants x regimes, clean and noisy, when the config has it -> ablation/
//   report       report.md + report.html linking every figure, study_metrics.json
//
// A step whose outputs are complete is not run again, so a killed run resumes
// where it stopped; the folder's plan.json ties it to one resolved config (a
// different config into the same folder is an error). manifest.json is
// written last.
#include <ostream>
#include <string>
#include <vector>

#include "studies/study_config.hpp"

namespace trajfuse::sim {

inline constexpr const char* kStudyPlanFormat = "trajfuse.run-plan/1";
inline constexpr const char* kStudyManifestFormat = "trajfuse.run/1";

struct StudyOptions {
  std::string out_dir;
  std::string executable;      // the trajfuse binary every step runs
  bool quick = false;          // the config's quick sizes
  bool progress_bar = false;   // sweep progress redrawn on a terminal
  std::ostream* log = nullptr; // one line a step; none when null
};

// One step: its name, the arguments after the executable, the files that
// exist once it is complete.
struct StudyStep {
  std::string name;
  std::vector<std::string> args;
  std::vector<std::string> outputs;
  double timeout = kDefaultStepTimeout;  // s (the run config's step_timeout)
};

// Runs one step as a child process (common/child_runner.hpp) and waits; its
// output goes to <logs>/<name>.log. Exit 2 of the child is InputError, any
// other failure, a timeout (the step's process group killed) or a missing
// output RuntimeFailure, each one line naming the step, log and rerun command.
// Returns the wall seconds. Shared with `trajfuse stress` (its training).
double run_step(const StudyStep& step, const std::string& exe, const std::string& logs);

// The child-process steps after the simulations, in order (for tests and the
// report's list of commands).
std::vector<StudyStep> study_steps(const StudyConfig& config, const std::string& out_dir);

// Runs (or resumes) the study. Throws InputError for a bad config or a folder
// holding another run, RuntimeFailure naming the step and its rerun command
// when a step fails.
void run_study(const StudyConfig& config, const StudyOptions& options);

}  // namespace trajfuse::sim
