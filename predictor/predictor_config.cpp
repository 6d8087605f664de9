#include "predictor/predictor_config.hpp"

#include "predictor/config_reader.hpp"
#include "predictor/errors.hpp"
#include "predictor/types.hpp"

namespace trajfuse {

namespace {

PredictorConfig from_node(const YAML::Node& root_node, const std::string& name) {
  PredictorConfig c;
  YamlMap root(root_node, name, "");

  YamlMap sample = root.child("sample");
  sample.read("dt", c.dt);
  sample.read("history", c.history);
  sample.read("horizon", c.horizon);
  sample.finish();

  YamlMap obs = root.child("observations");
  obs.read("min_heading_step", c.min_heading_step);
  obs.read("v_max", c.v_max);
  obs.read("a_min", c.a_min);
  obs.read("a_max", c.a_max);
  obs.read("omega_max", c.omega_max);
  obs.finish();

  YamlMap ekf = root.child("ekf");
  ekf.read("p0", c.p0);
  ekf.read("q", c.q);
  ekf.read("r", c.r);
  ekf.finish();

  YamlMap modes = root.child("modes");
  modes.read("control_window", c.control_window);
  modes.read("accel_min", c.accel_min);
  modes.read("decel_max", c.decel_max);
  modes.read("left_min", c.left_min);
  modes.read("right_max", c.right_max);
  modes.finish();

  YamlMap scores = root.child("scores");
  scores.read("a_thr", c.a_thr);
  scores.read("omega_thr", c.omega_thr);
  YamlMap cv = scores.child("cv");
  cv.read("bias", c.cv_bias);
  cv.read("a_scale", c.cv_a_scale);
  cv.read("omega_scale", c.cv_omega_scale);
  cv.finish();
  YamlMap lon = scores.child("longitudinal");
  lon.read("a_scale", c.long_a_scale);
  lon.read("omega_scale", c.long_omega_scale);
  lon.finish();
  YamlMap turn = scores.child("turning");
  turn.read("omega_scale", c.turn_omega_scale);
  turn.read("a_scale", c.turn_a_scale);
  turn.finish();
  scores.finish();

  root.finish();
  c.validate(name);
  return c;
}

}  // namespace

void PredictorConfig::validate(const std::string& where) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key '" + key + "' " + what);
  };
  if (!(dt > 0)) bad("sample.dt", "must be positive");
  if (history < 3 || history > kMaxSteps) bad("sample.history", "must be between 3 and 32");
  if (horizon < 1 || horizon > kMaxSteps) bad("sample.horizon", "must be between 1 and 32");
  if (!(min_heading_step >= 0)) bad("observations.min_heading_step", "must be >= 0");
  if (!(v_max > 0)) bad("observations.v_max", "must be positive");
  if (!(a_min <= 0 && a_max >= 0)) bad("observations.a_min", "and a_max must bracket 0");
  if (!(omega_max > 0)) bad("observations.omega_max", "must be positive");
  for (int i = 0; i < 4; ++i) {
    if (!(p0[i] > 0)) bad("ekf.p0", "must be positive");
    if (!(q[i] >= 0)) bad("ekf.q", "must be >= 0");
    if (!(r[i] > 0)) bad("ekf.r", "must be positive");
  }
  if (control_window < 1 || control_window > history - 1) {
    bad("modes.control_window", "must be between 1 and history - 1");
  }
  for (double s : {cv_a_scale, cv_omega_scale, long_a_scale, long_omega_scale, turn_omega_scale,
                   turn_a_scale}) {
    if (!(s > 0)) bad("scores", "scales must be positive");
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
