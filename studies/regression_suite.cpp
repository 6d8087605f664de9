#include "studies/regression_suite.hpp"

#include <yaml-cpp/yaml.h>

#include "predictor/config_reader.hpp"
#include "predictor/errors.hpp"

namespace trajfuse::sim {

RegressionSuite load_regression_suite(const std::string& path) {
  const YAML::Node doc = load_yaml_file(path);
  RegressionSuite suite;
  suite.file = path;
  YamlMap root(doc, path, "");
  std::string format;
  root.read("format", format);
  if (format != kRegressionSuiteFormat) {
    root.fail("format", "is '" + format + "', expected '" + kRegressionSuiteFormat + "'");
  }
  root.read("name", suite.name);
  if (!root.has("study")) root.fail("study", "is missing (the run config of the suite)");
  suite.study = study_config_from_node(root.raw("study"), path, "study");
  const YAML::Node gate = root.raw("gate");
  if (!gate || !gate.IsSequence() || gate.size() == 0) root.fail("gate", "must be a list of rules");
  for (std::size_t i = 0; i < gate.size(); ++i) {
    YamlMap r(gate[i], path, "gate[" + std::to_string(i) + "]");
    GateRule rule;
    std::string better = "lower";
    r.read("metric", rule.pattern);
    r.read("better", better);
    r.read("absolute", rule.absolute);
    r.read("relative", rule.relative);
    r.finish();
    if (rule.pattern.empty()) r.fail("metric", "must name a metric or a pattern with '*'");
    if (better == "lower") {
      rule.better = GateRule::Better::kLower;
    } else if (better == "higher") {
      rule.better = GateRule::Better::kHigher;
    } else {
      r.fail("better", "is '" + better + "', expected lower or higher");
    }
    if (!(rule.absolute >= 0) || !(rule.relative >= 0)) r.fail("absolute", "tolerances must be >= 0");
    suite.rules.push_back(rule);
  }
  root.finish();
  return suite;
}

}  // namespace trajfuse::sim
