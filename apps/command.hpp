#pragma once
// How subcommands plug into the trajfuse executable: each cmd_*.cpp defines
// one add_*_command that declares its options on a CLI11 subcommand and
// registers the action to run when that subcommand is chosen.
#include <CLI/CLI.hpp>
#include <functional>
#include <utility>
#include <vector>

namespace trajfuse::cli {

// An action returns the process exit code; errors are thrown (predictor/errors.hpp).
using Action = std::function<int()>;

struct CommandSet {
  std::vector<std::pair<CLI::App*, Action>> entries;
  void add(CLI::App* sub, Action action) { entries.emplace_back(sub, std::move(action)); }
};

void add_candidates_command(CLI::App& app, CommandSet& commands);
void add_evaluate_command(CLI::App& app, CommandSet& commands);
void add_predict_command(CLI::App& app, CommandSet& commands);
void add_train_baseline_command(CLI::App& app, CommandSet& commands);
void add_train_fusion_command(CLI::App& app, CommandSet& commands);
void add_fuse_command(CLI::App& app, CommandSet& commands);
void add_simulate_command(CLI::App& app, CommandSet& commands);
void add_import_command(CLI::App& app, CommandSet& commands);
void add_run_command(CLI::App& app, CommandSet& commands);
void add_regress_command(CLI::App& app, CommandSet& commands);
void add_sweep_command(CLI::App& app, CommandSet& commands);
void add_merge_command(CLI::App& app, CommandSet& commands);
void add_stress_command(CLI::App& app, CommandSet& commands);
void add_closed_loop_command(CLI::App& app, CommandSet& commands);
void add_export_command(CLI::App& app, CommandSet& commands);
void add_live_command(CLI::App& app, CommandSet& commands);

}  // namespace trajfuse::cli
