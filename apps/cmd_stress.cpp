// trajfuse stress: difficulty-graded conflict families x levels x seeds x
// predictor variants in closed loop -> safety curves and critical
// difficulties (studies/stress_runner.hpp, docs/stress.md).
#include "apps/command.hpp"

#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "apps/self_executable.hpp"
#include "predictor/errors.hpp"
#include "studies/stress_config.hpp"
#include "studies/stress_runner.hpp"
#include "studies/sweep_shard.hpp"
#include "studies/sweep_slurm.hpp"

namespace trajfuse::cli {

namespace {

struct StressCommandOptions {
  std::string config;
  std::string out;
  bool quick = false;
  int jobs = 1;
  std::string shard = "0/1";
  std::string emit;
  std::vector<std::string> merge;
};

int run_stress_command(const StressCommandOptions& opt) {
  const sim::StressConfig full = sim::load_stress_config(opt.config);  // every check before anything runs
  const sim::StressConfig config = opt.quick ? sim::quick_view(full) : full;
  const sim::Shard shard = sim::parse_shard(opt.shard);
  const std::string exe = self_executable();
  if (!opt.emit.empty()) {
    if (opt.emit != "slurm") throw InputError("--emit " + opt.emit + ": the only target is slurm");
    if (!shard.whole()) throw InputError("--emit slurm writes every shard; leave out --shard");
    const std::string base = "stress --config " + sim::shell_quote(std::filesystem::absolute(opt.config).string()) +
                             (opt.quick ? " --quick" : "");
    const auto sweep = sim::stress_sweep(config, "", "", "");
    const auto scripts = sim::write_slurm_scripts(sweep, sim::SlurmCommands{base, base + " --merge"}, opt.out, exe);
    std::cerr << "trajfuse stress: " << config.slurm.shards << " array tasks of stress '" << config.name << "':\n  "
              << scripts.shard << "\n  " << scripts.merge << "\nsubmit (and resubmit after a failure) with:\n  bash "
              << scripts.submit << '\n';
    return 0;
  }
  if (!opt.merge.empty() && !shard.whole()) throw InputError("--merge joins every shard; leave out --shard");
  sim::StressOptions o;
  o.out_dir = opt.out;
  o.executable = exe;
  o.jobs = opt.jobs;
  o.shard = shard;
  o.progress_bar = ::isatty(STDERR_FILENO) != 0;
  o.log = &std::cerr;
  o.merge_from = opt.merge;
  std::cout << sim::run_stress(config, o);
  return 0;
}

}  // namespace

void add_stress_command(CLI::App& app, CommandSet& commands) {
  auto opt = std::make_shared<StressCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "stress", "difficulty-graded conflicts x levels x seeds x variants in closed loop -> safety curves");
  sub->add_option("--config", opt->config, "stress definition (configs/stress.yaml)")->required();
  sub->add_option("--out", opt->out, "output folder; rerunning into it resumes")->required();
  sub->add_flag("--quick", opt->quick, "the config's quick subset (seeds, variants, families, levels)");
  sub->add_option("--jobs", opt->jobs, "runs at once")->check(CLI::Range(1, 1024));
  sub->add_option("--shard", opt->shard, "run shard I of N only (I from 0, as a Slurm array index)");
  sub->add_option("--emit", opt->emit, "write a job script instead of running: slurm");
  sub->add_option("--merge", opt->merge, "aggregate these shard folders into --out instead of running");
  commands.add(sub, [opt] { return run_stress_command(*opt); });
}

}  // namespace trajfuse::cli
