#include "scenario/scenario_overrides.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <optional>

#include "predictor/config_reader.hpp"
#include "predictor/errors.hpp"

namespace trajfuse::sim {

namespace {

std::vector<std::string> split_path(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

// "0", "12": a list index; anything else is a key.
std::optional<std::size_t> list_index(const std::string& part) {
  if (part.empty() || part.size() > 6 || !std::all_of(part.begin(), part.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    return std::nullopt;
  }
  return static_cast<std::size_t>(std::stoul(part));
}

// yaml-cpp nodes are handles: assigning through a subscript edits the document.
void apply(YAML::Node root, const ScenarioOverride& o, const std::string& file) {
  YAML::Node value;
  try {
    value = YAML::Load(o.value);
  } catch (const YAML::Exception& e) {
    throw InputError("--set " + o.key + "=" + o.value + ": the value is not valid YAML: " + e.msg);
  }
  const std::vector<std::string> parts = split_path(o.key);
  YAML::Node node = root;
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    walked += (walked.empty() ? "" : ".") + parts[i];
    // A number indexes an existing list entry (stressors.ego_events.0.gap): the
    // difficulty keys of the conflict scenarios live in such entries.
    if (node.IsSequence()) {
      const std::optional<std::size_t> index = list_index(parts[i]);
      if (!index || *index >= node.size()) {
        throw InputError(file + ": --set " + o.key + ": '" + walked + "': the list has " + std::to_string(node.size()) +
                         " entries, index them 0.." + std::to_string(node.size() == 0 ? 0 : node.size() - 1));
      }
      YAML::Node entry = node[*index];
      if (!entry.IsMap()) throw InputError(file + ": --set " + o.key + ": key '" + walked + "' is not a mapping");
      node.reset(entry);
      continue;
    }
    YAML::Node next = node[parts[i]];
    if (next && next.IsSequence()) {
      node.reset(next);
      continue;
    }
    if (!next || next.IsNull()) {
      next = YAML::Node(YAML::NodeType::Map);
      node[parts[i]] = next;
    } else if (!next.IsMap()) {
      throw InputError(file + ": --set " + o.key + ": key '" + walked + "' is not a mapping");
    }
    node.reset(next);  // rebinds; operator= would overwrite the parent's value
  }
  if (node.IsSequence()) {
    const std::optional<std::size_t> index = list_index(parts.back());
    if (!index || *index >= node.size()) {
      throw InputError(file + ": --set " + o.key + ": '" + o.key + "' indexes a list of " + std::to_string(node.size()) +
                       " entries");
    }
    node[*index] = value;
    return;
  }
  node[parts.back()] = value;
}

}  // namespace

ScenarioOverride parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) throw InputError("--set " + text + ": expected key.path=value");
  ScenarioOverride o{text.substr(0, eq), text.substr(eq + 1)};
  for (const auto& part : split_path(o.key)) {
    if (part.empty()) throw InputError("--set " + text + ": the key path has an empty part");
  }
  return o;
}

Scenario load_scenario_with_overrides(const std::string& path, const std::vector<ScenarioOverride>& overrides) {
  if (overrides.empty()) return load_scenario(path);
  YAML::Node root = load_yaml_file(path);
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) throw InputError(path + ": a scenario must be a mapping of keys to values");
  for (const auto& o : overrides) apply(root, o, path);
  const std::string base = std::filesystem::absolute(path).parent_path().string();
  try {
    return scenario_from_node(root, path, base);
  } catch (const InputError& e) {
    // A value set on the command line has no line in the file (yaml-cpp
    // marks it line 1): blame the --set argument that put it there. The
    // last override of a key is the one in effect.
    const std::string what = e.what();
    for (auto o = overrides.rbegin(); o != overrides.rend(); ++o) {
      const std::size_t at = what.find("key '" + o->key + "'");
      if (at == std::string::npos) continue;
      throw InputError("--set " + o->key + "=" + o->value + " (over " + path + "): " + what.substr(at));
    }
    throw;
  }
}

}  // namespace trajfuse::sim
