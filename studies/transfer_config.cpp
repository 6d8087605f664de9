#include "studies/transfer_config.hpp"

#include <algorithm>
#include <set>

#include "predictor/config_keys.hpp"
#include "predictor/errors.hpp"

namespace trajfuse::sim {

namespace {

// One entry of `transfer.predictors`; the rules between its keys are checked
// where the entry stands, so the message points at its line.
void declare_transfer_predictor(ConfigKeys& keys, TransferPredictor& p) {
  keys.add("name", p.name)
      .add_choice("predictor", p.predictor, {"context_net", "file", "external"})
      .add("config", p.config)
      .add("path", p.path)
      .add("eval_path", p.eval_path)
      .add("command", p.command)
      .add("top_k", p.top_k, {at_least(1)})
      .add_choice("mode_policy", p.mode_policy, {"all", "diverse"})
      .add_check("", [&p](YamlMap& e) {
        if (p.name.empty()) e.fail("name", "is required");
        if (!p.config.empty() && p.predictor != "context_net") e.fail("config", "applies to context_net only");
        if (p.predictor == "file" && p.path.empty()) e.fail("path", "is required for a file predictor");
        if (p.predictor == "file" && p.eval_path.empty()) e.fail("eval_path", "is required for a file predictor");
        if (p.predictor != "file" && !p.path.empty()) e.fail("path", "applies to a file predictor only");
        if (p.predictor != "file" && !p.eval_path.empty()) e.fail("eval_path", "applies to a file predictor only");
        if (p.predictor == "external" && p.command.empty()) e.fail("command", "is required for an external predictor");
        if (p.predictor != "external" && !p.command.empty()) e.fail("command", "applies to an external predictor only");
        if (p.top_k == 1 && p.mode_policy != "all") e.fail("mode_policy", "applies to top_k > 1 only");
      });
}

void read_transfer_section(YamlMap& root, const std::string& key, StudyTransfer& t) {
  if (!root.has(key)) return;
  YamlMap m = root.child(key);
  t.enabled = true;  // a section written out is meant to run; `enabled: false` keeps it for later
  std::vector<int> seeds;
  ConfigKeys keys;
  keys.add("enabled", t.enabled)
      .add("seeds", seeds)
      .add_list("predictors",
                [&t](ConfigKeys& e, const ConfigKeys::EntryInfo&) { declare_transfer_predictor(e, t.predictors.emplace_back()); },
                {"must be a list of {name, predictor, ...} entries", 0, ""});
  keys.read_into(m);
  m.finish();
  if (m.has("seeds")) t.seeds.assign(seeds.begin(), seeds.end());
}

}  // namespace

void declare_study_transfer(ConfigKeys& keys, StudyTransfer& t) {
  keys.add_custom("transfer", [&t](YamlMap& root, const std::string& key) { read_transfer_section(root, key, t); });
}

void validate_study_transfer(const StudyTransfer& t, const std::string& where) {
  if (!t.enabled) return;
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key 'transfer." + key + "' " + what);
  };
  if (t.seeds.empty()) bad("seeds", "must list at least one fusion training seed");
  std::set<std::int64_t> seeds;
  for (auto s : t.seeds) {
    if (s < 0) bad("seeds", "holds a negative seed");
    if (!seeds.insert(s).second) bad("seeds", "names seed " + std::to_string(s) + " twice");
  }
  if (t.predictors.empty()) bad("predictors", "must list at least one predictor");
  std::set<std::string> names;
  for (const auto& p : t.predictors) {
    // Names become file names under transfer/.
    for (char ch : p.name) {
      const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                      ch == '_' || ch == '-';
      if (!ok) bad("predictors", "name '" + p.name + "' may hold only letters, digits, '_' and '-'");
    }
    if (!names.insert(p.name).second) bad("predictors", "names '" + p.name + "' twice");
  }
}

void check_transfer_top_k(const StudyTransfer& t, const std::vector<int>& eval_top_k, const std::string& eval_config) {
  if (!t.enabled) return;
  for (const auto& p : t.predictors) {
    if (p.top_k > 1 && std::find(eval_top_k.begin(), eval_top_k.end(), p.top_k) == eval_top_k.end()) {
      throw InputError(eval_config + ": key 'metrics.top_k' lacks " + std::to_string(p.top_k) +
                       ", which transfer entry '" + p.name + "' reports (top_k)");
    }
  }
}

nlohmann::ordered_json study_transfer_json(const StudyTransfer& t) {
  nlohmann::ordered_json j;
  j["enabled"] = t.enabled;
  j["seeds"] = t.seeds;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& p : t.predictors) {
    nlohmann::ordered_json entry = {{"name", p.name},           {"predictor", p.predictor}, {"config", p.config},
                                    {"path", p.path},           {"eval_path", p.eval_path}, {"command", p.command},
                                    {"top_k", p.top_k}};
    // The policy changes the fused modes, so it is part of the plan's hash
    // (a finished run of another policy is refused, not reported as this one);
    // `all`, the default, is left out so that runs made before the key existed keep their hash.
    if (p.mode_policy != "all") entry["mode_policy"] = p.mode_policy;
    list.push_back(std::move(entry));
  }
  j["predictors"] = std::move(list);
  return j;
}

}  // namespace trajfuse::sim
