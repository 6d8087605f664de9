#include "studies/transfer_config.hpp"

#include <algorithm>
#include <set>

#include "predictor/config_reader.hpp"
#include "predictor/errors.hpp"

namespace trajfuse::sim {

StudyTransfer read_study_transfer(YamlMap& root) {
  StudyTransfer t;
  if (!root.has("transfer")) return t;
  YamlMap m = root.child("transfer");
  t.enabled = true;  // a section written out is meant to run; `enabled: false` keeps it for later
  m.read("enabled", t.enabled);
  if (m.has("seeds")) {
    std::vector<int> seeds;
    m.read("seeds", seeds);
    t.seeds.assign(seeds.begin(), seeds.end());
  }
  const YAML::Node list = m.raw("predictors");
  if (list.IsDefined() && !list.IsNull()) {
    if (!list.IsSequence()) m.fail("predictors", "must be a list of {name, predictor, ...} entries");
    for (std::size_t i = 0; i < list.size(); ++i) {
      YamlMap e(list[i], m.file(), m.key_path("predictors") + "[" + std::to_string(i) + "]");
      TransferPredictor p;
      e.read("name", p.name);
      e.read("predictor", p.predictor);
      e.read("config", p.config);
      e.read("path", p.path);
      e.read("eval_path", p.eval_path);
      e.read("command", p.command);
      e.read("top_k", p.top_k);
      e.read("mode_policy", p.mode_policy);
      // Each entry's own keys are checked where they are, so the message points at its line.
      if (p.name.empty()) e.fail("name", "is required");
      if (p.predictor != "context_net" && p.predictor != "file" && p.predictor != "external") {
        e.fail("predictor", "is '" + p.predictor + "', expected context_net, file or external");
      }
      if (!p.config.empty() && p.predictor != "context_net") e.fail("config", "applies to context_net only");
      if (p.predictor == "file" && p.path.empty()) e.fail("path", "is required for a file predictor");
      if (p.predictor == "file" && p.eval_path.empty()) e.fail("eval_path", "is required for a file predictor");
      if (p.predictor != "file" && !p.path.empty()) e.fail("path", "applies to a file predictor only");
      if (p.predictor != "file" && !p.eval_path.empty()) e.fail("eval_path", "applies to a file predictor only");
      if (p.predictor == "external" && p.command.empty()) e.fail("command", "is required for an external predictor");
      if (p.predictor != "external" && !p.command.empty()) e.fail("command", "applies to an external predictor only");
      if (p.top_k < 1) e.fail("top_k", "must be at least 1");
      if (p.mode_policy != "all" && p.mode_policy != "diverse") {
        e.fail("mode_policy", "is '" + p.mode_policy + "', expected all or diverse");
      }
      if (p.top_k == 1 && p.mode_policy != "all") e.fail("mode_policy", "applies to top_k > 1 only");
      e.finish();
      t.predictors.push_back(p);
    }
  }
  m.finish();
  return t;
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
    list.push_back({{"name", p.name}, {"predictor", p.predictor}, {"config", p.config}, {"path", p.path},
                    {"eval_path", p.eval_path}, {"command", p.command}, {"top_k", p.top_k}});
    // Only when set: a config written before the key existed keeps its resolved form and hash.
    if (p.mode_policy != "all") list.back()["mode_policy"] = p.mode_policy;
  }
  j["predictors"] = std::move(list);
  return j;
}

}  // namespace trajfuse::sim
