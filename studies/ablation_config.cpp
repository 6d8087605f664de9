#include "studies/ablation_config.hpp"

#include <set>

#include "predictor/config_keys.hpp"
#include "predictor/errors.hpp"
#include "predictor/fusion_config.hpp"
#include "studies/study_config.hpp"

namespace trajfuse::sim {

namespace {

void read_ablation_section(YamlMap& root, const std::string& key, StudyAblation& a) {
  if (!root.has(key)) return;
  YamlMap m = root.child(key);
  a.enabled = true;  // a section written out is meant to run; `enabled: false` keeps it for later
  ConfigKeys keys;
  keys.add("enabled", a.enabled)
      .add_list("variants",
                [&a](ConfigKeys& e, const ConfigKeys::EntryInfo&) {
                  AblationVariant& v = a.variants.emplace_back();
                  e.add_required("name", v.name).add_required("config", v.config);
                },
                {"must be a list of {name, config} entries", 0, ""})
      .add("noisy_families", a.noisy_families);
  keys.read_into(m);
  m.finish();
}

}  // namespace

void declare_study_ablation(ConfigKeys& keys, StudyAblation& a) {
  keys.add_custom("ablation", [&a](YamlMap& root, const std::string& key) { read_ablation_section(root, key, a); });
}

void validate_study_ablation(const StudyAblation& a, const std::string& where) {
  if (!a.enabled) return;
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key 'ablation." + key + "' " + what);
  };
  if (a.variants.empty()) bad("variants", "must list at least one variant");
  std::set<std::string> names;
  for (const auto& v : a.variants) {
    // Names become file names under ablation/.
    for (char ch : v.name) {
      const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                      ch == '_' || ch == '-';
      if (!ok) bad("variants", "name '" + v.name + "' may hold only letters, digits, '_' and '-'");
    }
    if (v.name.empty()) bad("variants", "holds an entry without a name");
    if (v.config.empty()) bad("variants", "entry '" + v.name + "' has no config");
    if (!names.insert(v.name).second) bad("variants", "names '" + v.name + "' twice");
  }
  std::set<std::string> noisy;
  for (const auto& f : a.noisy_families) {
    if (!noisy.insert(f).second) bad("noisy_families", "names '" + f + "' twice");
  }
}

nlohmann::ordered_json study_ablation_json(const StudyAblation& a) {
  nlohmann::ordered_json j;
  j["enabled"] = a.enabled;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& v : a.variants) list.push_back({{"name", v.name}, {"config", v.config}});
  j["variants"] = std::move(list);
  j["noisy_families"] = a.noisy_families;
  return j;
}

void check_ablation_variants(const StudyConfig& c) {
  if (!c.ablation.enabled) return;
  for (const auto& v : c.ablation.variants) {
    try {
      load_fusion_config(c.resolve(v.config));
    } catch (const InputError& e) {
      throw InputError(std::string(e.what()) + " (ablation variant '" + v.name + "' of " +
                       (c.file.empty() ? std::string("the run config") : c.file) + ")");
    }
  }
}

}  // namespace trajfuse::sim
