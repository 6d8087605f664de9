// trajfuse simulate: one scenario, one seed -> tracks + samples (sim/simulate.hpp).
#include "apps/command.hpp"
#include "apps/scenario_options.hpp"

#ifdef TRAJFUSE_WITH_SUMO
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "predictor/errors.hpp"
#include "scenario/scenario.hpp"
#include "sim/simulate.hpp"

namespace trajfuse::cli {

namespace {

struct SimulateOptions : ScenarioOptions {
  std::string out;
  std::string config;
  std::string cache_dir;
  bool quiet = false;
  std::string samples_format = "jsonl";
};

int run_simulate(const SimulateOptions& opt) {
  sim::SimulateRequest req;
  req.scenario = scenario_from_options(opt);
  req.config = opt.config.empty() ? sim::SimConfig{} : sim::load_sim_config(opt.config);
  req.config_file = opt.config;
  req.seed = static_cast<std::uint64_t>(opt.seed);
  req.out_dir = opt.out;
  req.cache_dir = opt.cache_dir;
  req.compact_samples = opt.samples_format == "compact";
  const bool terminal = !opt.quiet && ::isatty(STDERR_FILENO);
  const std::string label = req.scenario.name + " seed " + std::to_string(opt.seed);
  if (terminal) {
    req.progress = [label](const sim::RunProgress& p) {
      std::fprintf(stderr, "\rtrajfuse simulate: %s  t=%.0f/%.0f s  %zu vehicles   ", label.c_str(), p.time, p.end,
                   p.vehicles);
      std::fflush(stderr);
    };
  }
  const sim::SimulateSummary sum = sim::simulate(req);
  if (terminal) {
    std::fprintf(stderr, "\rtrajfuse simulate: %s  %zu vehicles, %zu samples -> %s (%.1f s)\n", label.c_str(),
                 sum.vehicles, sum.windows.samples, opt.out.c_str(), sum.wall_seconds);
  }
  return 0;
}

}  // namespace

void add_simulate_command(CLI::App& app, CommandSet& commands) {
  auto opt = std::make_shared<SimulateOptions>();
  CLI::App* sub = app.add_subcommand("simulate", "one scenario, one seed -> tracks + samples (headless SUMO)");
  add_scenario_options(sub, opt);
  sub->add_option("--out", opt->out, "output folder (created; earlier outputs in it are replaced)")->required();
  sub->add_option("--config", opt->config, "harness config YAML (default: built-in, = configs/sim.yaml)");
  sub->add_option("--cache-dir", opt->cache_dir,
                  "where compiled scenarios are kept (default: $TRAJFUSE_CACHE_DIR or ~/.cache/trajfuse)");
  sub->add_flag("--quiet", opt->quiet, "no progress line even on a terminal");
  sub->add_option("--samples-format", opt->samples_format,
                  "jsonl: samples.jsonl; compact: samples.jsonl.zst, about 10x smaller, read by every command "
                  "(trajfuse export samples gives the JSONL back)")
      ->check(CLI::IsMember({"jsonl", "compact"}));
  commands.add(sub, [opt] { return run_simulate(*opt); });
}

}  // namespace trajfuse::cli

#else  // built without the SUMO harness (TRAJFUSE_WITH_SUMO=OFF)
#include "predictor/errors.hpp"

namespace trajfuse::cli {
void add_simulate_command(CLI::App& app, CommandSet& commands) {
  CLI::App* sub = app.add_subcommand("simulate", "one scenario, one seed -> tracks + samples (needs SUMO)");
  sub->allow_extras();
  commands.add(sub, []() -> int { throw RuntimeFailure("this trajfuse was built without SUMO (TRAJFUSE_WITH_SUMO=OFF)"); });
}
}  // namespace trajfuse::cli
#endif
