// trajfuse merge: shard outputs of a sweep -> the single-machine summary
// (studies/sweep_merge.hpp, docs/sweeps.md).
#include "apps/command.hpp"

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "predictor/errors.hpp"
#include "studies/sweep_merge.hpp"

namespace trajfuse::cli {

namespace {

struct MergeOptions {
  std::vector<std::string> dirs;
  std::string out;
};

int run_merge(const MergeOptions& opt) {
  const sim::MergeResult r = sim::merge_sweeps(opt.dirs, opt.out);
  for (const auto& id : r.failed_jobs) std::cerr << "trajfuse merge: failed job " << id << '\n';
  std::cerr << "trajfuse merge: " << opt.dirs.size() << " shards, " << r.jobs << " jobs, " << r.failed_jobs.size()
            << " failed -> " << (std::filesystem::path(opt.out) / "summary.md").string() << '\n';
  return r.failed_jobs.empty() ? 0 : static_cast<int>(ExitCode::kRuntime);
}

}  // namespace

void add_merge_command(CLI::App& app, CommandSet& commands) {
  auto opt = std::make_shared<MergeOptions>();
  CLI::App* sub = app.add_subcommand("merge", "join the shard folders of a sweep into one summary");
  sub->add_option("dirs", opt->dirs, "the shard folders (each written by sweep --shard I/N)")->required();
  sub->add_option("--out", opt->out, "where summary.json/md/csv go")->required();
  commands.add(sub, [opt] { return run_merge(*opt); });
}

}  // namespace trajfuse::cli
