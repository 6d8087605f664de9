#include "predictor/predictor_config.hpp"

#include "predictor/config_keys.hpp"
#include "predictor/errors.hpp"
#include "predictor/types.hpp"

namespace trajfuse {

namespace {

// Every key of configs/predictor.yaml with the rule its value obeys; the
// rules that tie several keys together follow in validate().
void declare_keys(ConfigKeys& k, PredictorConfig& c) {
  k.add("sample.dt", c.dt, {positive()})
      .add("sample.history", c.history, {between(3, kMaxSteps)})
      .add("sample.horizon", c.horizon, {between(1, kMaxSteps)})
      .add("observations.min_heading_step", c.min_heading_step, {non_negative()})
      .add("observations.v_max", c.v_max, {positive()})
      .add("observations.a_min", c.a_min)
      .add("observations.a_max", c.a_max)
      .add("observations.omega_max", c.omega_max, {positive()})
      .add("ekf.p0", c.p0, {positive()})
      .add("ekf.q", c.q, {non_negative()})
      .add("ekf.r", c.r, {positive()})
      .add("modes.control_window", c.control_window)
      .add("modes.accel_min", c.accel_min)
      .add("modes.decel_max", c.decel_max)
      .add("modes.left_min", c.left_min)
      .add("modes.right_max", c.right_max)
      .add("scores.a_thr", c.a_thr)
      .add("scores.omega_thr", c.omega_thr);
  const ValueRule scale = positive();
  k.add("scores.cv.bias", c.cv_bias)
      .add("scores.cv.a_scale", c.cv_a_scale, {scale})
      .add("scores.cv.omega_scale", c.cv_omega_scale, {scale})
      .add("scores.longitudinal.a_scale", c.long_a_scale, {scale})
      .add("scores.longitudinal.omega_scale", c.long_omega_scale, {scale})
      .add("scores.turning.omega_scale", c.turn_omega_scale, {scale})
      .add("scores.turning.a_scale", c.turn_a_scale, {scale});
}

PredictorConfig from_node(const YAML::Node& root_node, const std::string& name) {
  PredictorConfig c;
  ConfigKeys keys;
  declare_keys(keys, c);
  keys.read(root_node, name);
  c.validate(name);
  return c;
}

}  // namespace

void PredictorConfig::validate(const std::string& where) const {
  PredictorConfig copy = *this;
  ConfigKeys keys;
  declare_keys(keys, copy);
  keys.validate(where);
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key '" + key + "' " + what);
  };
  if (!(a_min <= 0 && a_max >= 0)) bad("observations.a_min", "and a_max must bracket 0");
  if (control_window < 1 || control_window > history - 1) {
    bad("modes.control_window", "must be between 1 and history - 1");
  }
}

PredictorConfig load_predictor_config(const std::string& path) {
  return from_node(load_yaml_file(path), path);
}

PredictorConfig predictor_config_from_yaml(const std::string& text, const std::string& name) {
  return from_node(load_yaml_text(text, name), name);
}

nlohmann::ordered_json predictor_config_to_json(const PredictorConfig& c) {
  nlohmann::ordered_json j;
  j["sample"] = {{"dt", c.dt}, {"history", c.history}, {"horizon", c.horizon}};
  j["observations"] = {{"min_heading_step", c.min_heading_step}, {"v_max", c.v_max},
                       {"a_min", c.a_min}, {"a_max", c.a_max}, {"omega_max", c.omega_max}};
  j["ekf"] = {{"p0", c.p0}, {"q", c.q}, {"r", c.r}};
  j["modes"] = {{"control_window", c.control_window}, {"accel_min", c.accel_min},
                {"decel_max", c.decel_max}, {"left_min", c.left_min},
                {"right_max", c.right_max}};
  nlohmann::ordered_json scores;
  scores["a_thr"] = c.a_thr;
  scores["omega_thr"] = c.omega_thr;
  scores["cv"] = {{"bias", c.cv_bias}, {"a_scale", c.cv_a_scale},
                  {"omega_scale", c.cv_omega_scale}};
  scores["longitudinal"] = {{"a_scale", c.long_a_scale}, {"omega_scale", c.long_omega_scale}};
  scores["turning"] = {{"omega_scale", c.turn_omega_scale}, {"a_scale", c.turn_a_scale}};
  j["scores"] = std::move(scores);
  return j;
}

}  // namespace trajfuse
