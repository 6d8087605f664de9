// The trajfuse command line: parses, dispatches to one subcommand, and turns
// errors into one line on stderr and the documented exit code
// (0 ok, 1 a gate failed, 2 bad input or usage, 3 a runtime failure).
#include <yaml-cpp/yaml.h>

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "apps/command.hpp"
#include "apps/self_executable.hpp"
#include "common/child_runner.hpp"
#include "common/process.hpp"
#include "common/shell_quote.hpp"
#include "predictor/errors.hpp"
#include "predictor/version.hpp"

namespace {

int run_cli(int argc, char** argv) {
  using namespace trajfuse;
  CLI::App app{"trajfuse: EKF multi-mode candidates fused with any trajectory predictor"};
  app.set_version_flag("--version", std::string("trajfuse ") + kVersion + " (" + kGitCommit + ")");
  app.require_subcommand(1);

  cli::CommandSet commands;
  cli::add_run_command(app, commands);
  cli::add_candidates_command(app, commands);
  cli::add_evaluate_command(app, commands);
  cli::add_predict_command(app, commands);
  cli::add_train_baseline_command(app, commands);
  cli::add_train_fusion_command(app, commands);
  cli::add_fuse_command(app, commands);
  cli::add_simulate_command(app, commands);
  cli::add_import_command(app, commands);
  cli::add_regress_command(app, commands);
  cli::add_sweep_command(app, commands);
  cli::add_merge_command(app, commands);
  cli::add_stress_command(app, commands);
  cli::add_closed_loop_command(app, commands);
  cli::add_export_command(app, commands);
  cli::add_live_command(app, commands);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : static_cast<int>(ExitCode::kBadInput);
  }

  for (auto& [sub, action] : commands.entries) {
    if (!sub->parsed()) continue;
    const std::string name = "trajfuse " + sub->get_name();
    try {
      return action();
    } catch (const InputError& e) {
      std::cerr << name << ": error: " << e.what() << '\n';
      return static_cast<int>(ExitCode::kBadInput);
    } catch (const sim::Interrupted& e) {
      // Killed mid-run (SIGINT/SIGTERM): the same command runs it again.
      std::cerr << name << ": runtime failure: " << e.what()
                << "; rerun: " << sim::shell_command(std::vector<std::string>(argv, argv + argc)) << '\n';
      return static_cast<int>(ExitCode::kRuntime);
    } catch (const RuntimeFailure& e) {
      std::cerr << name << ": runtime failure: " << e.what() << '\n';
      return static_cast<int>(ExitCode::kRuntime);
    } catch (const YAML::Exception& e) {
      // YAML is only ever read from the user's files: a conversion the strict
      // readers did not foresee is still bad input, and yaml-cpp knows the line.
      std::cerr << name << ": error: YAML input, line " << e.mark.line + 1 << ": " << e.msg << '\n';
      return static_cast<int>(ExitCode::kBadInput);
    } catch (const std::exception& e) {
      std::cerr << name << ": internal error: " << e.what() << '\n';
      return static_cast<int>(ExitCode::kRuntime);
    }
  }
  return static_cast<int>(ExitCode::kBadInput);
}

}  // namespace

int main(int argc, char** argv) {
  // Child runs of this same binary (sweep jobs, study runs, oracle
  // iterations) are forks that call run_cli, not new processes that load
  // libsumo's 223 libraries again (common/process.hpp).
  try {
    trajfuse::sim::set_in_process_entry(trajfuse::cli::self_executable(), &run_cli);
  } catch (const std::exception&) {
    // Without /proc/self/exe every child is exec'd, as it always was.
  }
  return run_cli(argc, argv);
}
