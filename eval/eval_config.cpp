#include "eval/eval_config.hpp"

#include "predictor/config_reader.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {

namespace {

void read_regime(YamlMap& m, RegimeConfig& r) {
  m.read("stationary_speed", r.stationary_speed);
  m.read("min_heading_step", r.min_heading_step);
  m.read("turn_threshold", r.turn_threshold);
  m.read("accel_threshold", r.accel_threshold);
  m.finish();
}

EvalConfig from_node(const YAML::Node& root_node, const std::string& name) {
  EvalConfig c;
  YamlMap root(root_node, name, "");

  YamlMap regime = root.child("regime");
  read_regime(regime, c.regime);

  YamlMap metrics = root.child("metrics");
  metrics.read("top_k", c.top_k);
  metrics.read("miss_threshold", c.miss_threshold);
  metrics.finish();

  YamlMap consistency = root.child("consistency");
  consistency.read("baseline_tolerance", c.baseline_tolerance);
  consistency.read("weight_sum_tolerance", c.weight_sum_tolerance);
  consistency.finish();

  YamlMap bootstrap = root.child("bootstrap");
  bootstrap.read("resamples", c.bootstrap_resamples);
  int seed = static_cast<int>(c.bootstrap_seed);
  bootstrap.read("seed", seed);
  if (seed < 0) bootstrap.fail("seed", "must be >= 0");
  c.bootstrap_seed = static_cast<unsigned long long>(seed);
  bootstrap.read("confidence", c.bootstrap_confidence);
  bootstrap.finish();

  YamlMap report = root.child("report");
  report.read("examples_per_regime", c.examples_per_regime);
  report.read("cdf_max_points", c.cdf_max_points);
  report.finish();

  YamlMap warnings = root.child("warnings");
  read_warning_config(warnings, c.warnings);

  root.finish();
  c.validate(name);
  return c;
}

}  // namespace

void EvalConfig::validate(const std::string& where) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key '" + key + "' " + what);
  };
  if (!(regime.stationary_speed >= 0)) bad("regime.stationary_speed", "must be >= 0");
  if (!(regime.min_heading_step >= 0)) bad("regime.min_heading_step", "must be >= 0");
  if (!(regime.turn_threshold > 0)) bad("regime.turn_threshold", "must be positive");
  if (!(regime.accel_threshold > 0)) bad("regime.accel_threshold", "must be positive");
  if (top_k.empty()) bad("metrics.top_k", "must list at least one k");
  for (int k : top_k) {
    if (k < 1) bad("metrics.top_k", "entries must be >= 1");
  }
  if (!(miss_threshold > 0)) bad("metrics.miss_threshold", "must be positive");
  if (!(baseline_tolerance >= 0)) bad("consistency.baseline_tolerance", "must be >= 0");
  if (!(weight_sum_tolerance >= 0)) bad("consistency.weight_sum_tolerance", "must be >= 0");
  if (bootstrap_resamples < 1) bad("bootstrap.resamples", "must be >= 1");
  if (!(bootstrap_confidence > 0 && bootstrap_confidence < 1)) {
    bad("bootstrap.confidence", "must be between 0 and 1 (exclusive)");
  }
  if (examples_per_regime < 0) bad("report.examples_per_regime", "must be >= 0");
  if (cdf_max_points < 2) bad("report.cdf_max_points", "must be >= 2");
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
