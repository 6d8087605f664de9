#pragma once
// The scenario options `trajfuse simulate` and `trajfuse live` share: one of
// --scenario (YAML or .sumocfg), --sumocfg, --net with --routes and
// --additional; --name, --set, --seed, --duration, --warmup. One parser, so
// both commands take and refuse the same inputs with the same messages.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace trajfuse::cli {

struct ScenarioOptions {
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
};

// Declares the options on `sub` (--seed required).
void add_scenario_options(CLI::App* sub, const std::shared_ptr<ScenarioOptions>& opt);

// The scenario the options name, validated; InputError naming the option or
// file at fault (a file that does not exist, two inputs at once, ...).
sim::Scenario scenario_from_options(const ScenarioOptions& opt);

}  // namespace trajfuse::cli
