// trajfuse run: the whole study on built-in scenarios -> one report
// (studies/study_pipeline.hpp, docs/run.md).
#include "apps/command.hpp"

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "apps/self_executable.hpp"
#include "predictor/errors.hpp"
#include "studies/study_config.hpp"
#include "studies/study_pipeline.hpp"

namespace trajfuse::cli {

namespace {

struct RunOptions {
  std::string config = "configs/run.yaml";
  std::string out = "results/runs/default";
  bool quick = false;
  bool quiet = false;
};

int run_run_command(const RunOptions& opt) {
  if (!std::filesystem::exists(opt.config)) {
    throw InputError(opt.config + ": no such run config (run from the repository root, or pass --config)");
  }
  const sim::StudyConfig config = sim::load_study_config(opt.config);
  sim::StudyOptions so;
  so.out_dir = opt.out;
  so.executable = self_executable();
  so.quick = opt.quick;
  so.progress_bar = !opt.quiet && ::isatty(STDERR_FILENO) != 0;
  so.log = opt.quiet ? nullptr : &std::cerr;
  sim::run_study(config, so);
  std::cout << (std::filesystem::path(opt.out) / "report.md").string() << '\n';
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app, CommandSet& commands) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* sub = app.add_subcommand("run", "the whole study on built-in scenarios -> report.html");
  sub->add_option("--config", opt->config, "run config (default configs/run.yaml)");
  sub->add_option("--out", opt->out, "output folder; rerunning into it resumes (default results/runs/default)");
  sub->add_flag("--quick", opt->quick, "the config's quick sizes: a first look in about a minute");
  sub->add_flag("--quiet", opt->quiet, "no progress lines");
  commands.add(sub, [opt] { return run_run_command(*opt); });
}

}  // namespace trajfuse::cli
