#include "formats/import_config.hpp"

#include <utility>

#include "formats/time_ms.hpp"
#include "formats/windows_yaml.hpp"
#include "predictor/config_keys.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {

namespace {

// The csv.columns keys, in the YAML file's order.
const std::vector<std::pair<const char*, std::string CsvColumns::*>>& column_fields() {
  static const std::vector<std::pair<const char*, std::string CsvColumns::*>> fields = {
      {"scene", &CsvColumns::scene},   {"agent", &CsvColumns::agent},     {"time", &CsvColumns::time},
      {"x", &CsvColumns::x},           {"y", &CsvColumns::y},             {"heading", &CsvColumns::heading},
      {"speed", &CsvColumns::speed},   {"vx", &CsvColumns::vx},           {"vy", &CsvColumns::vy},
      {"length", &CsvColumns::length}, {"width", &CsvColumns::width},     {"type", &CsvColumns::type}};
  return fields;
}

// Every key of configs/import.yaml with the rule its value obeys; the rules
// between keys follow in validate().
void declare_keys(ConfigKeys& k, ImportConfig& c) {
  NuScenesImportConfig& n = c.nuscenes;
  k.add("nuscenes.keyframe_period", n.keyframe_period,
        {rule([](double x) { return x > 0 && aligned_to_ms(x); },
              "must be positive and a whole number of milliseconds")})
      .add_required("nuscenes.agents.vehicle_category", n.vehicle_category)
      .add("nuscenes.agents.excluded_category_words", n.excluded_category_words)
      .add("nuscenes.agents.excluded_attributes", n.excluded_attributes)
      .add_required("nuscenes.ego.channel", n.ego_channel)
      .add_required("nuscenes.ego.agent", n.ego_agent)
      .add("nuscenes.ego.length", n.ego_length, {positive()})
      .add("nuscenes.ego.width", n.ego_width, {positive()})
      .add("nuscenes.held_out.fraction", n.held_out_fraction, {half_open_unit()})
      .add("nuscenes.held_out.seed", n.held_out_seed, {non_negative()});
  for (const auto& [key, member] : column_fields()) k.add(std::string("csv.columns.") + key, c.csv.columns.*member);
  k.add_choice("csv.time_unit", c.csv.time_unit, {"ms", "s"})
      .add("csv.max_gap_periods", c.csv.max_gap_periods, {at_least(1)})
      .add("csv.types", c.csv.types);
}

ImportConfig from_node(const YAML::Node& node, const std::string& name) {
  ImportConfig c;
  ConfigKeys keys;
  keys.add_section("windows", [&c](YamlMap& windows) { read_window_config(windows, c.windows); });
  declare_keys(keys, c);
  keys.read(node, name);
  c.validate(name);
  return c;
}

}  // namespace

void ImportConfig::validate(const std::string& where) const {
  windows.validate(where);
  ImportConfig copy = *this;
  ConfigKeys keys;
  declare_keys(keys, copy);
  keys.validate(where);
  const CsvColumns& cols = csv.columns;
  for (const auto& [key, member] : column_fields()) {
    const std::string k = key;
    if ((k == "agent" || k == "time" || k == "x" || k == "y") && (cols.*member).empty()) {
      throw InputError(where + ": key 'csv.columns." + k + "' must name a column");
    }
  }
  if (cols.vx.empty() != cols.vy.empty()) {
    throw InputError(where + ": key 'csv.columns.vx' and csv.columns.vy go together");
  }
}

ImportConfig load_import_config(const std::string& path) { return from_node(load_yaml_file(path), path); }

ImportConfig import_config_from_yaml(const std::string& text, const std::string& name) {
  return from_node(load_yaml_text(text, name), name);
}

nlohmann::ordered_json import_config_to_json(const ImportConfig& c) {
  nlohmann::ordered_json j;
  j["windows"] = window_config_to_json(c.windows);
  const NuScenesImportConfig& n = c.nuscenes;
  j["nuscenes"] = {{"keyframe_period", n.keyframe_period},
                   {"agents",
                    {{"vehicle_category", n.vehicle_category},
                     {"excluded_category_words", n.excluded_category_words},
                     {"excluded_attributes", n.excluded_attributes}}},
                   {"ego",
                    {{"channel", n.ego_channel}, {"agent", n.ego_agent}, {"length", n.ego_length},
                     {"width", n.ego_width}}},
                   {"held_out", {{"fraction", n.held_out_fraction}, {"seed", n.held_out_seed}}}};
  nlohmann::ordered_json cols;
  for (const auto& [key, member] : column_fields()) cols[key] = c.csv.columns.*member;
  j["csv"] = {{"columns", cols},
              {"time_unit", c.csv.time_unit},
              {"max_gap_periods", c.csv.max_gap_periods},
              {"types", c.csv.types}};
  return j;
}

void apply_column_mapping(CsvColumns& columns, const std::string& mapping, const std::string& where) {
  std::size_t begin = 0;
  while (begin <= mapping.size()) {
    std::size_t end = mapping.find(',', begin);
    if (end == std::string::npos) end = mapping.size();
    const std::string entry = mapping.substr(begin, end - begin);
    begin = end + 1;
    if (entry.empty()) continue;
    const auto eq = entry.find('=');
    if (eq == std::string::npos) {
      throw InputError(where + ": entry '" + entry + "' must be quantity=column");
    }
    const std::string key = entry.substr(0, eq);
    bool known = false;
    for (const auto& [name, member] : column_fields()) {
      if (key == name) {
        columns.*member = entry.substr(eq + 1);
        known = true;
      }
    }
    if (!known) {
      throw InputError(where + ": unknown quantity '" + key +
                       "' (known: scene, agent, time, x, y, heading, speed, vx, vy, length, width, type)");
    }
  }
}

}  // namespace trajfuse
