// trajfuse sweep: many runs as separate processes, sharded for a cluster
// (studies/sweep_runner.hpp, docs/sweeps.md).
#include "apps/command.hpp"

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "apps/self_executable.hpp"
#include "predictor/errors.hpp"
#include "studies/sweep_check.hpp"
#include "studies/sweep_grid.hpp"
#include "studies/sweep_runner.hpp"
#include "studies/sweep_shard.hpp"
#include "studies/sweep_slurm.hpp"

namespace trajfuse::cli {

namespace {

struct SweepOptions {
  std::string config;
  std::string out;
  int jobs = 1;
  std::string shard = "0/1";
  std::string emit;
  bool list = false;
};

int run_sweep_command(const SweepOptions& opt) {
  const sim::SweepConfig config = sim::load_sweep_config(opt.config);
  const sim::Shard shard = sim::parse_shard(opt.shard);
  const std::string exe = self_executable();

  if (opt.list) {
    for (const auto& job : sim::select_shard(sim::expand_grid(config), shard)) {
      std::string cmd = sim::shell_quote(exe);
      for (const auto& a : sim::job_arguments(config, job, sim::job_dir(opt.out, job))) cmd += " " + sim::shell_quote(a);
      std::cout << sim::shard_of(job.id, config.slurm.shards) << '\t' << job.id << '\t' << cmd << '\n';
    }
    return 0;
  }
  sim::check_sweep_parameters(config);
  if (!opt.emit.empty()) {
    if (opt.emit != "slurm") throw InputError("--emit " + opt.emit + ": the only target is slurm");
    if (!shard.whole()) throw InputError("--emit slurm writes every shard; leave out --shard");
    const auto scripts = sim::write_slurm_scripts(config, opt.config, opt.out, exe);
    std::cerr << "trajfuse sweep: " << config.slurm.shards << " array tasks of sweep '" << config.name << "':\n  "
              << scripts.shard << "\n  " << scripts.merge << "\nsubmit (and resubmit after a failure) with:\n  bash "
              << scripts.submit << '\n';
    return 0;
  }

  sim::SweepRunOptions run;
  run.out_dir = opt.out;
  run.jobs = opt.jobs;
  run.shard = shard;
  run.executable = exe;
  run.progress_bar = ::isatty(STDERR_FILENO) != 0;
  const sim::SweepRunResult r = sim::run_sweep(config, run);
  for (const auto& f : r.failures) std::cerr << "trajfuse sweep: failed job " << f << '\n';
  std::cerr << "trajfuse sweep: " << r.jobs << " jobs" << (shard.whole() ? "" : " in shard " + shard.text()) << " ("
            << r.resumed << " already done, " << r.ran << " run), " << r.failures.size() << " failed -> "
            << (std::filesystem::path(opt.out) / "summary.md").string() << '\n';
  return r.failures.empty() ? 0 : static_cast<int>(ExitCode::kRuntime);
}

}  // namespace

void add_sweep_command(CLI::App& app, CommandSet& commands) {
  auto opt = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand("sweep", "a grid of runs, each its own trajfuse process; sharded for a cluster");
  sub->add_option("--config", opt->config, "sweep definition (configs/sweeps/*.yaml)")->required();
  sub->add_option("--out", opt->out, "output folder; rerunning into it resumes the sweep")->required();
  sub->add_option("--jobs", opt->jobs, "jobs run at once")->check(CLI::Range(1, 1024));
  sub->add_option("--shard", opt->shard, "run shard I of N only (I from 0, as a Slurm array index)");
  sub->add_option("--emit", opt->emit, "write a job script instead of running: slurm");
  sub->add_flag("--list", opt->list, "print the jobs (Slurm shard, id, command) and exit");
  commands.add(sub, [opt] { return run_sweep_command(*opt); });
}

}  // namespace trajfuse::cli
