#include "studies/study_config.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "predictor/config_keys.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"

namespace trajfuse::sim {

namespace {

// The run config's keys. The rules with a line are the ones validate()
// checks again for a config built in code, worded the same.
void declare_study(ConfigKeys& k, StudyConfig& c, std::string& format, std::vector<int> (&seeds)[3], int (&ints)[3]) {
  k.add("format", format)
      .add_check("", [&format](YamlMap& root) {
        if (!format.empty() && format != kStudyConfigFormat) {
          root.fail("format", "is '" + format + "', expected '" + kStudyConfigFormat + "'");
        }
      })
      .add("families", c.families)
      .add("scenarios_dir", c.scenarios_dir)
      .add("seeds.train", seeds[0])
      .add("seeds.heldout", seeds[1])
      .add("seeds.eval", seeds[2])
      .add("duration", c.duration, {positive()})
      .add("jobs", c.jobs, {at_least(1)})
      .add("job_timeout", c.job_timeout, {positive()})
      .add("step_timeout", c.step_timeout, {positive()})
      .add("baseline.config", c.baseline_config)
      .add("baseline.epochs", c.baseline_epochs, {rule([](double x) { return x >= 0; }, "must be >= 0 (0 = the baseline config's)")})
      .add("fusion.config", c.fusion_config)
      .add("fusion.epochs", c.fusion_epochs, {rule([](double x) { return x >= 0; }, "must be >= 0 (0 = the fusion config's)")})
      .add("evaluation.config", c.eval_config)
      .add("closed_loop.enabled", c.closed_loop.enabled)
      .add("closed_loop.scenarios", c.closed_loop.scenarios)
      .add("closed_loop.seeds.from", ints[0])
      .add("closed_loop.seeds.to", ints[1])
      .add("closed_loop.predictors", c.closed_loop.predictors)
      .add("closed_loop.config", c.closed_loop.config);
  declare_study_transfer(k, c.transfer);
  declare_study_ablation(k, c.ablation);
  k.add("quick.duration", c.quick.duration, {positive()})
      .add("quick.baseline_epochs", c.quick.baseline_epochs, {at_least(1)})
      .add("quick.fusion_epochs", c.quick.fusion_epochs, {at_least(1)})
      .add("quick.closed_loop_seeds", ints[2], {at_least(1)});
}

StudyConfig from_node(const YAML::Node& node, const std::string& name, const std::string& key_path) {
  StudyConfig c;
  std::string format;
  // Seeds are read as int lists and widened; an absent list keeps its default.
  std::vector<int> seeds[3];
  std::vector<std::int64_t>* const splits[3] = {&c.seeds.train, &c.seeds.heldout, &c.seeds.eval};
  for (int i = 0; i < 3; ++i) seeds[i].assign(splits[i]->begin(), splits[i]->end());
  int ints[3] = {static_cast<int>(c.closed_loop.seed_from), static_cast<int>(c.closed_loop.seed_to),
                 static_cast<int>(c.quick.closed_loop_seeds)};
  ConfigKeys keys;
  declare_study(keys, c, format, seeds, ints);
  YamlMap root(node, name, key_path);
  keys.read_into(root);
  root.finish();
  for (int i = 0; i < 3; ++i) splits[i]->assign(seeds[i].begin(), seeds[i].end());
  c.closed_loop.seed_from = ints[0];
  c.closed_loop.seed_to = ints[1];
  c.quick.closed_loop_seeds = ints[2];
  c.validate(name);
  return c;
}

}  // namespace

void StudyConfig::validate(const std::string& where) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key '" + key + "' " + what);
  };
  if (families.empty()) bad("families", "must name at least one scenario family");
  if (std::set<std::string>(families.begin(), families.end()).size() != families.size()) {
    bad("families", "names a family twice");
  }
  const std::pair<const char*, const std::vector<std::int64_t>*> splits[] = {
      {"seeds.train", &seeds.train}, {"seeds.heldout", &seeds.heldout}, {"seeds.eval", &seeds.eval}};
  std::set<std::int64_t> all;
  std::size_t total = 0;
  for (const auto& [key, list] : splits) {
    if (list->empty()) bad(key, "must list at least one seed");
    for (auto s : *list) {
      if (s < 0) bad(key, "holds a negative seed");
    }
    all.insert(list->begin(), list->end());
    total += list->size();
  }
  // The paper's protocol: no seed serves two of training, selection, evaluation.
  if (all.size() != total) bad("seeds", "train, heldout and eval seeds must be disjoint and distinct");
  if (!(duration > 0)) bad("duration", "must be positive");
  if (jobs < 1) bad("jobs", "must be at least 1");
  if (!(job_timeout > 0)) bad("job_timeout", "must be positive");
  if (!(step_timeout > 0)) bad("step_timeout", "must be positive");
  if (baseline_epochs < 0) bad("baseline.epochs", "must be >= 0 (0 = the baseline config's)");
  if (fusion_epochs < 0) bad("fusion.epochs", "must be >= 0 (0 = the fusion config's)");
  if (closed_loop.enabled) {
    if (closed_loop.scenarios.empty()) bad("closed_loop.scenarios", "must name at least one scenario");
    if (closed_loop.predictors.empty()) bad("closed_loop.predictors", "must name at least one variant");
    if (closed_loop.seed_from < 0 || closed_loop.seed_to < closed_loop.seed_from) {
      bad("closed_loop.seeds", "must satisfy 0 <= from <= to");
    }
  }
  validate_study_transfer(transfer, where);
  validate_study_ablation(ablation, where);
  if (!(quick.duration > 0)) bad("quick.duration", "must be positive");
  if (quick.baseline_epochs < 1) bad("quick.baseline_epochs", "must be at least 1");
  if (quick.fusion_epochs < 1) bad("quick.fusion_epochs", "must be at least 1");
  if (quick.closed_loop_seeds < 1) bad("quick.closed_loop_seeds", "must be at least 1");
}

std::string StudyConfig::resolve(const std::string& relative) const {
  namespace fs = std::filesystem;
  if (fs::path(relative).is_absolute()) return relative;
  const fs::path base = file.empty() ? fs::path("configs") : fs::path(file).parent_path();
  return (base / relative).lexically_normal().string();
}

StudyConfig StudyConfig::quick_variant() const {
  StudyConfig q = *this;
  q.duration = quick.duration;
  q.baseline_epochs = quick.baseline_epochs;
  q.fusion_epochs = quick.fusion_epochs;
  q.closed_loop.seed_to = std::min(closed_loop.seed_to, closed_loop.seed_from + quick.closed_loop_seeds - 1);
  return q;
}

StudyConfig study_config_from_node(const YAML::Node& node, const std::string& name, const std::string& key_path) {
  StudyConfig c = from_node(node, name, key_path);
  c.file = name;
  return c;
}

StudyConfig study_config_from_yaml(const std::string& text, const std::string& name) {
  StudyConfig c = from_node(load_yaml_text(text, name), name, "");
  c.file = name;
  c.text = text;
  return c;
}

StudyConfig load_study_config(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the run config");
  std::ostringstream ss;
  ss << in.rdbuf();
  return study_config_from_yaml(ss.str(), path);
}

std::string study_config_json(const StudyConfig& c) {
  nlohmann::ordered_json j;
  j["format"] = kStudyConfigFormat;
  j["families"] = c.families;
  j["scenarios_dir"] = c.scenarios_dir;
  j["seeds"] = {{"train", c.seeds.train}, {"heldout", c.seeds.heldout}, {"eval", c.seeds.eval}};
  j["duration"] = c.duration;
  j["jobs"] = c.jobs;
  j["job_timeout"] = c.job_timeout;
  // Only when changed: a study on the default keeps its identity (plan.json) from before the key existed.
  if (c.step_timeout != kDefaultStepTimeout) j["step_timeout"] = c.step_timeout;
  j["baseline"] = {{"config", c.baseline_config}, {"epochs", c.baseline_epochs}};
  j["fusion"] = {{"config", c.fusion_config}, {"epochs", c.fusion_epochs}};
  j["evaluation"] = {{"config", c.eval_config}};
  j["closed_loop"] = {{"enabled", c.closed_loop.enabled},
                      {"scenarios", c.closed_loop.scenarios},
                      {"seeds", {{"from", c.closed_loop.seed_from}, {"to", c.closed_loop.seed_to}}},
                      {"predictors", c.closed_loop.predictors},
                      {"config", c.closed_loop.config}};
  // Only when on: a config without the section keeps the hash (plan.json) it always had.
  if (c.transfer.enabled) j["transfer"] = study_transfer_json(c.transfer);
  if (c.ablation.enabled) j["ablation"] = study_ablation_json(c.ablation);  // the same: hash kept when off
  j["quick"] = {{"duration", c.quick.duration},
                {"baseline_epochs", c.quick.baseline_epochs},
                {"fusion_epochs", c.quick.fusion_epochs},
                {"closed_loop_seeds", c.quick.closed_loop_seeds}};
  return dump_json(j);
}

}  // namespace trajfuse::sim
