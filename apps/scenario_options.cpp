#include "apps/scenario_options.hpp"

#include <cctype>
#include <filesystem>

#include "predictor/errors.hpp"
#include "scenario/scenario_overrides.hpp"

namespace trajfuse::cli {

namespace {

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

}  // namespace

sim::Scenario scenario_from_options(const ScenarioOptions& opt) {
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

void add_scenario_options(CLI::App* sub, const std::shared_ptr<ScenarioOptions>& opt) {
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
}

}  // namespace trajfuse::cli
