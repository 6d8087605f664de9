// trajfuse simulate: one scenario, one seed -> tracks + samples (sim/simulate.hpp).
#include "apps/command.hpp"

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
#include "scenario/scenario_overrides.hpp"
#include "sim/simulate.hpp"

namespace trajfuse::cli {

namespace {

struct SimulateOptions {
  std::string scenario;
  std::string sumocfg;
  std::string net;
  std::vector<std::string> routes;
  std::vector<std::string> additional;
  std::string name;
  std::vector<std::string> sets;  // --set key.path=value, scenario YAML only
  long long seed = 0;
  double duration = 0.0;
  double warmup = 0.0;
  bool has_duration = false;
  bool has_warmup = false;
  std::string out;
  std::string config;
  std::string cache_dir;
  bool quiet = false;
  std::string samples_format = "jsonl";
};

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A scenario name from a file name: the part sample ids can carry.
std::string name_from_file(const std::string& path) {
  std::string stem = std::filesystem::path(path).filename().string();
  for (const char* ext : {".sumocfg", ".net.xml", ".xml", ".yaml", ".yml"}) {
    if (ends_with(stem, ext)) {
      stem.resize(stem.size() - std::string(ext).size());
      break;
    }
  }
  for (char& c : stem) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
  }
  return stem.empty() ? "sumo" : stem;
}

sim::Scenario scenario_from_options(const SimulateOptions& opt) {
  const int given = !opt.scenario.empty() + !opt.sumocfg.empty() + !opt.net.empty();
  if (given != 1) throw InputError("give exactly one of --scenario, --sumocfg or --net");
  if (!opt.sets.empty() && (opt.scenario.empty() || ends_with(opt.scenario, ".sumocfg"))) {
    throw InputError("--set applies to a scenario YAML (--scenario)");
  }
  if (opt.net.empty() && (!opt.routes.empty() || !opt.additional.empty())) {
    throw InputError("--routes and --additional go with --net");
  }
  std::string cfg = opt.sumocfg;
  if (!opt.scenario.empty() && ends_with(opt.scenario, ".sumocfg")) cfg = opt.scenario;

  sim::Scenario s;
  if (!cfg.empty() || !opt.net.empty()) {
    sim::ExternalScenario files;
    files.config = cfg;
    files.net = opt.net;
    files.routes = opt.routes;
    files.additional = opt.additional;
    auto must_exist = [](const char* option, const std::string& f) {
      if (!f.empty() && !std::filesystem::is_regular_file(f)) {
        throw InputError(std::string(option) + ": file not found: " + f);
      }
    };
    must_exist(cfg == opt.sumocfg ? "--sumocfg" : "--scenario", cfg);
    must_exist("--net", opt.net);
    for (const auto& r : opt.routes) must_exist("--routes", r);
    for (const auto& a : opt.additional) must_exist("--additional", a);
    s = sim::external_scenario(name_from_file(cfg.empty() ? opt.net : cfg), files);
  } else {
    std::vector<sim::ScenarioOverride> overrides;
    for (const auto& text : opt.sets) overrides.push_back(sim::parse_override(text));
    s = sim::load_scenario_with_overrides(opt.scenario, overrides);
  }
  if (!opt.name.empty()) s.name = opt.name;
  if (opt.has_duration) s.duration = opt.duration;
  if (opt.has_warmup) s.warmup = opt.warmup;
  const bool overridden = opt.has_duration || opt.has_warmup || !opt.name.empty();
  sim::validate_scenario(s, s.file.empty() ? "command line" : s.file + (overridden ? " (with command-line overrides)" : ""));
  return s;
}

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
  sub->add_option("--scenario", opt->scenario, "scenario YAML (scenarios/*.yaml) or a .sumocfg");
  sub->add_option("--sumocfg", opt->sumocfg, "an existing SUMO scenario, run unchanged");
  sub->add_option("--net", opt->net, "an existing SUMO network (.net.xml), with --routes");
  sub->add_option("--routes", opt->routes, "route files for --net")->delimiter(',');
  sub->add_option("--additional", opt->additional, "additional files for --net")->delimiter(',');
  sub->add_option("--name", opt->name, "scenario name in ids and manifest (default: from the file)");
  sub->add_option("--set", opt->sets, "override a scenario key, e.g. --set traffic.demand=3000 (repeatable)");
  sub->add_option("--seed", opt->seed, "seed of SUMO, stressors and perception noise")
      ->required()
      ->check(CLI::Range(0LL, 2147483647LL));
  sub->add_option_function<double>(
      "--duration", [opt](double v) {
        opt->duration = v;
        opt->has_duration = true;
      },
      "simulated seconds recorded after the warm-up (default: the scenario's)");
  sub->add_option_function<double>(
      "--warmup", [opt](double v) {
        opt->warmup = v;
        opt->has_warmup = true;
      },
      "simulated seconds before recording starts (default: the scenario's)");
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
