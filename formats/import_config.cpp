#include "formats/import_config.hpp"

#include <utility>

#include "formats/windows_yaml.hpp"
#include "predictor/config_reader.hpp"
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

void read_nuscenes(YamlMap& m, NuScenesImportConfig& n) {
  m.read("keyframe_period", n.keyframe_period);
  YamlMap agents = m.child("agents");
  agents.read("vehicle_category", n.vehicle_category);
  agents.read("excluded_category_words", n.excluded_category_words);
  agents.read("excluded_attributes", n.excluded_attributes);
  agents.finish();
  YamlMap ego = m.child("ego");
  ego.read("channel", n.ego_channel);
  ego.read("agent", n.ego_agent);
  ego.read("length", n.ego_length);
  ego.read("width", n.ego_width);
  ego.finish();
  YamlMap held = m.child("held_out");
  held.read("fraction", n.held_out_fraction);
  held.read("seed", n.held_out_seed);
  held.finish();
  m.finish();
}

void read_csv(YamlMap& m, CsvImportConfig& c) {
  YamlMap cols = m.child("columns");
  for (const auto& [key, member] : column_fields()) cols.read(key, c.columns.*member);
  cols.finish();
  m.read("time_unit", c.time_unit);
  m.read("max_gap_periods", c.max_gap_periods);
  m.read("types", c.types);
  m.finish();
}

ImportConfig from_node(const YAML::Node& node, const std::string& name) {
  ImportConfig c;
  YamlMap root(node, name, "");
  YamlMap windows = root.child("windows");
  read_window_config(windows, c.windows);
  YamlMap nuscenes = root.child("nuscenes");
  read_nuscenes(nuscenes, c.nuscenes);
  YamlMap csv = root.child("csv");
  read_csv(csv, c.csv);
  root.finish();
  c.validate(name);
  return c;
}

bool whole_ms(double seconds) {
  const double ms = seconds * 1000.0;
  return ms == static_cast<double>(static_cast<long long>(ms + (ms >= 0 ? 0.5 : -0.5)));
}

}  // namespace

void ImportConfig::validate(const std::string& where) const {
  windows.validate(where);
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key '" + key + "' " + what);
  };
  const NuScenesImportConfig& n = nuscenes;
  if (!(n.keyframe_period > 0) || !whole_ms(n.keyframe_period)) {
    bad("nuscenes.keyframe_period", "must be positive and a whole number of milliseconds");
  }
  if (n.vehicle_category.empty()) bad("nuscenes.agents.vehicle_category", "must not be empty");
  if (n.ego_channel.empty()) bad("nuscenes.ego.channel", "must not be empty");
  if (n.ego_agent.empty()) bad("nuscenes.ego.agent", "must not be empty");
  if (!(n.ego_length > 0)) bad("nuscenes.ego.length", "must be positive");
  if (!(n.ego_width > 0)) bad("nuscenes.ego.width", "must be positive");
  if (!(n.held_out_fraction >= 0 && n.held_out_fraction < 1)) bad("nuscenes.held_out.fraction", "must be in [0, 1)");
  if (n.held_out_seed < 0) bad("nuscenes.held_out.seed", "must be >= 0");
  const CsvImportConfig& c = csv;
  for (const char* required : {"agent", "time", "x", "y"}) {
    for (const auto& [key, member] : column_fields()) {
      if (std::string(key) == required && (c.columns.*member).empty()) {
        bad(std::string("csv.columns.") + key, "must name a column");
      }
    }
  }
  if (c.columns.vx.empty() != c.columns.vy.empty()) bad("csv.columns.vx", "and csv.columns.vy go together");
  if (c.time_unit != "ms" && c.time_unit != "s") bad("csv.time_unit", "must be 'ms' or 's'");
  if (!(c.max_gap_periods >= 1)) bad("csv.max_gap_periods", "must be >= 1");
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
