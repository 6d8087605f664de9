#include "studies/regression_suite.hpp"

#include <yaml-cpp/yaml.h>

#include "predictor/config_keys.hpp"
#include "predictor/errors.hpp"

namespace trajfuse::sim {

namespace {

// A gate rule as written: `better` is a word until the entry is read.
struct GateEntry {
  GateRule rule;
  std::string better = "lower";
};

void declare_gate_rule(ConfigKeys& keys, GateEntry& g) {
  keys.add("metric", g.rule.pattern)
      .add_choice("better", g.better, {"lower", "higher"})
      .add("absolute", g.rule.absolute)
      .add("relative", g.rule.relative)
      .add_check("", [&g](YamlMap& r) {
        if (g.rule.pattern.empty()) r.fail("metric", "must name a metric or a pattern with '*'");
        if (!(g.rule.absolute >= 0) || !(g.rule.relative >= 0)) r.fail("absolute", "tolerances must be >= 0");
      });
}

}  // namespace

RegressionSuite load_regression_suite(const std::string& path) {
  const YAML::Node doc = load_yaml_file(path);
  RegressionSuite suite;
  suite.file = path;
  std::string format;
  std::vector<GateEntry> gate;
  ConfigKeys keys;
  keys.add("format", format)
      .add_check("", [&format](YamlMap& root) {
        if (format != kRegressionSuiteFormat) {
          root.fail("format", "is '" + format + "', expected '" + kRegressionSuiteFormat + "'");
        }
      })
      .add("name", suite.name)
      .add_custom("study", [&suite, &path](YamlMap& root, const std::string& key) {
        if (!root.has(key)) root.fail(key, "is missing (the run config of the suite)");
        suite.study = study_config_from_node(root.raw(key), path, key);
      })
      .add_list("gate", [&gate](ConfigKeys& e, const ConfigKeys::EntryInfo&) { declare_gate_rule(e, gate.emplace_back()); },
                {"must be a list of rules", 1, ""});
  YamlMap root(doc, path, "");
  keys.read_into(root);
  root.finish();
  for (const auto& g : gate) {
    GateRule rule = g.rule;
    rule.better = g.better == "higher" ? GateRule::Better::kHigher : GateRule::Better::kLower;
    suite.rules.push_back(rule);
  }
  return suite;
}

}  // namespace trajfuse::sim
