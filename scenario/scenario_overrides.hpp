#pragma once
// Scenario overrides (`--set key.path=value`): a patch of the scenario's YAML
// document applied before the strict reader, so that a mistyped key is still
// an error naming it and every value is checked like one written in the file.
// A numeric part indexes a list entry (`stressors.ego_events.0.brake_decel`).
// Used by `trajfuse simulate --set`, `closed-loop --set` and by sweep and
// stress parameters (docs/sweeps.md, docs/stress.md).
#include <string>
#include <vector>

#include "scenario/scenario.hpp"

namespace trajfuse::sim {

struct ScenarioOverride {
  std::string key;    // dotted key path, e.g. "traffic.demand"
  std::string value;  // YAML text: "3000", "[4, 8]", "true", "warn"
};

// Parses "key.path=value". Throws InputError naming the text when there is no
// '=', the key is empty or a path segment is empty.
ScenarioOverride parse_override(const std::string& text);

// Reads the scenario file `path` with `overrides` applied in order (a later
// one wins). Throws InputError: for a key path through a non-mapping value,
// for a value that is not valid YAML, and (from the strict reader) for an
// unknown key or a bad value, naming the file and the key path.
Scenario load_scenario_with_overrides(const std::string& path, const std::vector<ScenarioOverride>& overrides);

}  // namespace trajfuse::sim
