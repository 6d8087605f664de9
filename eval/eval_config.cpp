#include "eval/eval_config.hpp"

#include "predictor/config_keys.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {

namespace {

// Every key of configs/eval.yaml with the rule its value obeys.
void declare_keys(ConfigKeys& k, EvalConfig& c) {
  k.add("regime.stationary_speed", c.regime.stationary_speed, {non_negative()})
      .add("regime.min_heading_step", c.regime.min_heading_step, {non_negative()})
      .add("regime.turn_threshold", c.regime.turn_threshold, {positive()})
      .add("regime.accel_threshold", c.regime.accel_threshold, {positive()})
      .add("metrics.top_k", c.top_k, {rule([](double x) { return x >= 1; }, "entries must be at least 1")})
      .add("metrics.miss_threshold", c.miss_threshold, {positive()})
      .add("consistency.baseline_tolerance", c.baseline_tolerance, {non_negative()})
      .add("consistency.weight_sum_tolerance", c.weight_sum_tolerance, {non_negative()})
      .add("bootstrap.resamples", c.bootstrap_resamples, {at_least(1)})
      .add("bootstrap.confidence", c.bootstrap_confidence,
           {rule([](double x) { return x > 0 && x < 1; }, "must be in (0, 1)")})
      .add("report.examples_per_regime", c.examples_per_regime, {non_negative()})
      .add("report.cdf_max_points", c.cdf_max_points, {at_least(2)});
}

EvalConfig from_node(const YAML::Node& root_node, const std::string& name) {
  EvalConfig c;
  ConfigKeys keys;
  declare_keys(keys, c);
  // The seed is a 64-bit value in the report but a plain non-negative number in YAML.
  keys.add_custom("bootstrap.seed", [&c](YamlMap& bootstrap, const std::string& key) {
    int seed = static_cast<int>(c.bootstrap_seed);
    bootstrap.read(key, seed);
    if (seed < 0) bootstrap.fail(key, "must be >= 0");
    c.bootstrap_seed = static_cast<unsigned long long>(seed);
  });
  keys.add_section("warnings", [&c](YamlMap& warnings) { read_warning_config(warnings, c.warnings); });
  keys.read(root_node, name);
  c.validate(name);
  return c;
}

}  // namespace

void EvalConfig::validate(const std::string& where) const {
  EvalConfig copy = *this;
  ConfigKeys keys;
  declare_keys(keys, copy);
  keys.validate(where);
  if (top_k.empty()) throw InputError(where + ": key 'metrics.top_k' must list at least one k");
  warnings.validate(where);
}

EvalConfig load_eval_config(const std::string& path) { return from_node(load_yaml_file(path), path); }

EvalConfig eval_config_from_yaml(const std::string& text, const std::string& name) {
  return from_node(load_yaml_text(text, name), name);
}

RegimeConfig load_regime_config(const std::string& path) { return load_eval_config(path).regime; }

nlohmann::ordered_json eval_config_to_json(const EvalConfig& c) {
  nlohmann::ordered_json j;
  j["regime"] = {{"stationary_speed", c.regime.stationary_speed},
                 {"min_heading_step", c.regime.min_heading_step},
                 {"turn_threshold", c.regime.turn_threshold},
                 {"accel_threshold", c.regime.accel_threshold}};
  j["metrics"] = {{"top_k", c.top_k}, {"miss_threshold", c.miss_threshold}};
  j["consistency"] = {{"baseline_tolerance", c.baseline_tolerance},
                      {"weight_sum_tolerance", c.weight_sum_tolerance}};
  j["bootstrap"] = {{"resamples", c.bootstrap_resamples},
                    {"seed", c.bootstrap_seed},
                    {"confidence", c.bootstrap_confidence}};
  j["report"] = {{"examples_per_regime", c.examples_per_regime},
                 {"cdf_max_points", c.cdf_max_points}};
  j["warnings"] = warning_config_to_json(c.warnings);
  return j;
}

}  // namespace trajfuse
