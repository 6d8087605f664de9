#include "studies/sweep_check.hpp"

#include <yaml-cpp/yaml.h>

#include "predictor/config_reader.hpp"
#include "predictor/errors.hpp"
#include "scenario/scenario_overrides.hpp"

namespace trajfuse::sim {

void check_sweep_parameters(const SweepConfig& c) {
  if (c.command != "simulate" || c.parameters.empty()) return;
  // The config was read already; parse its text again only for the lines.
  const YAML::Node doc = load_yaml_text(c.text, c.file);
  for (const auto& [key, values] : c.parameters) {
    std::string where = c.file;
    const YAML::Node params = doc["parameters"];
    if (params && params.IsMap() && params[key] && params[key].Mark().line >= 0) {
      where += ":" + std::to_string(params[key].Mark().line + 1);
    }
    for (const auto& value : values) {
      for (const auto& [name, file] : c.scenarios) {
        try {
          const Scenario s = load_scenario_with_overrides(file, {ScenarioOverride{key, value}});
          validate_scenario(s, file);
        } catch (const InputError& e) {
          throw InputError(where + ": parameters." + key + " = " + value + " does not apply to scenario '" + name +
                           "': " + e.what());
        }
      }
    }
  }
}

}  // namespace trajfuse::sim
