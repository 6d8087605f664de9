#include "predictor/fusion_config.hpp"

#include <cmath>

#include "predictor/config_keys.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {

namespace {

// Every key of configs/fusion.yaml with the rule its value obeys. The names
// (`variant`, `features.frame`) are converted by from_node.
void declare_keys(ConfigKeys& k, FusionConfig& c) {
  ExtendedFusionConfig& e = c.extended;
  const ValueRule heading = rule([](double x) { return x > 0 && x <= 3.15; }, "must be in (0, pi]");
  const ValueRule follow_accel = rule([](double x) { return x > 0 && x <= 20.0; }, "must be in (0, 20] m/s^2");
  const ValueRule follow_speed = rule([](double x) { return x > 0 && x <= 70.0; }, "must be in (0, 70] m/s");
  k.add("extended.standstill_gate.enabled", e.standstill_gate.enabled)
      .add("extended.standstill_gate.speed", e.standstill_gate.speed, {positive()})
      .add("extended.standstill_gate.steps", e.standstill_gate.steps,
           {rule([](double x) { return x >= 1 && x <= 7; }, "must be between 1 and 7 (history steps)")})
      .add("extended.standstill_gate.train_on_gated", e.standstill_gate.train_on_gated)
      .add("extended.leader.enabled", e.leader.enabled)
      .add("extended.leader.range", e.leader.range, {positive()})
      .add("extended.leader.lane_half_width", e.leader.lane_half_width, {positive()})
      .add("extended.leader.max_heading_difference", e.leader.max_heading_difference, {heading})
      .add("extended.leader.min_gap", e.leader.min_gap, {positive()})
      .add("extended.leader.max_required_decel", e.leader.max_required_decel, {positive()})
      .add("extended.map.enabled", e.map.enabled)
      .add("extended.map.range", e.map.range, {positive()})
      .add("extended.map.lane_half_width", e.map.lane_half_width, {positive()})
      .add("extended.map.max_heading_difference", e.map.max_heading_difference, {heading})
      .add("extended.map.end_margin", e.map.end_margin, {non_negative()})
      .add("extended.map.lookahead", e.map.lookahead, {positive()})
      .add("extended.follow.enabled", e.follow.enabled)
      // Physical ranges: beyond them the rollout overflows (1e300 m/s^2 gives inf positions).
      .add("extended.follow.accel", e.follow.accel, {follow_accel})
      .add("extended.follow.decel", e.follow.decel, {follow_accel})
      .add("extended.follow.time_headway", e.follow.time_headway, {between(0.0, 10.0)})
      .add("extended.follow.min_gap", e.follow.min_gap, {between(0.0, 50.0)})
      .add("extended.follow.max_decel", e.follow.max_decel, {follow_accel})
      .add("extended.follow.min_desired_speed", e.follow.min_desired_speed, {follow_speed})
      .add("extended.follow.substeps", e.follow.substeps, {between(1, 100)})
      .add("extended.sharp_turns.enabled", e.sharp_turns.enabled)
      .add("extended.sharp_turns.yaw_rate", e.sharp_turns.yaw_rate,
           {rule([](double x) { return x > 0 && x <= 1.0; }, "must be in (0, 1] rad/s")})
      .add("extended.sharp_turns.accel", e.sharp_turns.accel, {between(-10.0, 5.0)})
      .add("extended.baseline_modes.enabled", e.baseline_modes.enabled)
      .add("extended.baseline_modes.count", e.baseline_modes.count,
           {between(1, kMaxBaselineAlternatives)})
      .add("extended.regime_balance", e.regime_balance, {closed_unit()})
      .add("extended.heldout_fit", e.heldout_fit,
           {rule([](double x) { return x >= 0 && x < 1; }, "must be in [0, 1)")})
      .add("features.std_floor", c.std_floor, {positive()})
      .add("network.hidden", c.hidden, {rule([](double h) { return h >= 1 && h <= 4096; },
                                            "sizes must be between 1 and 4096")})
      .add("objective.smooth_l1_beta", c.objective.smooth_l1_beta, {positive()})
      .add("objective.l_ce", c.objective.l_ce, {non_negative()})
      .add("objective.l_base", c.objective.l_base, {non_negative()})
      .add("objective.l_guard", c.objective.l_guard, {non_negative()})
      .add("objective.guard_margin", c.objective.guard_margin, {non_negative()})
      .add("training.epochs", c.epochs, {at_least(1)})
      .add("training.batch_size", c.batch_size, {at_least(1)})
      .add("training.seed", c.seed, {non_negative()})
      .add("training.threads", c.threads, {between(1, 64)})
      .add("training.adam.learning_rate", c.adam.learning_rate, {positive()})
      .add("training.adam.beta1", c.adam.beta1, {half_open_unit()})
      .add("training.adam.beta2", c.adam.beta2, {half_open_unit()})
      .add("training.adam.eps", c.adam.eps, {positive()});
}

FusionConfig from_node(const YAML::Node& root_node, const std::string& name,
                       const FusionVariant* absent_variant) {
  FusionConfig c;
  if (absent_variant && !(root_node.IsMap() && root_node["variant"])) c.variant = *absent_variant;
  std::string variant = fusion_variant_name(c.variant);
  std::string frame = feature_frame_name(c.frame);
  ConfigKeys keys;
  keys.add_choice("variant", variant, {"paper", "extended"});
  declare_keys(keys, c);
  keys.add_custom("features.frame", [&](YamlMap& features, const std::string& key) {
    features.read(key, frame);
    try {
      c.frame = feature_frame_from_name(frame);
    } catch (const InputError& e) {
      features.fail(key, std::string("is invalid: ") + e.what());
    }
  });
  // The extended variant's own objective terms; absent: objective's.
  keys.add_custom("extended.objective.l_guard", [&](YamlMap& objective, const std::string& key) {
    if (!objective.has(key)) return;
    double v = 0.0;
    objective.read(key, v);
    if (!(v >= 0.0 && std::isfinite(v))) objective.fail(key, "must be a finite number >= 0");
    c.extended.l_guard = v;
  });
  keys.add_custom("extended.objective.smooth_l1_beta", [&](YamlMap& objective, const std::string& key) {
    if (!objective.has(key)) return;
    double v = 0.0;
    objective.read(key, v);
    if (!(v > 0.0 && std::isfinite(v))) objective.fail(key, "must be a finite number > 0");
    c.extended.smooth_l1_beta = v;
  });
  keys.read(root_node, name);
  c.variant = variant == "paper" ? FusionVariant::kPaper : FusionVariant::kExtended;
  c.validate(name);
  return c;
}

}  // namespace

std::vector<std::string> candidate_names(const FusionConfig& fusion) {
  std::vector<std::string> names = {"baseline"};
  for (auto m : kModeNames) names.emplace_back(m);
  for (auto& e : extra_candidate_names(fusion.follow_candidate(), fusion.sharp_turns(), fusion.baseline_alternatives())) {
    names.push_back(e);
  }
  return names;
}

std::string fusion_variant_name(FusionVariant v) { return v == FusionVariant::kPaper ? "paper" : "extended"; }

void FusionConfig::validate(const std::string& where) const {
  FusionConfig copy = *this;
  ConfigKeys keys;
  declare_keys(keys, copy);
  keys.validate(where);
  if (hidden.empty()) throw InputError(where + ": key 'network.hidden' must list at least one hidden layer size");
  if (extended.l_guard && !(*extended.l_guard >= 0.0 && std::isfinite(*extended.l_guard))) {
    throw InputError(where + ": key 'extended.objective.l_guard' must be a finite number >= 0");
  }
  if (extended.smooth_l1_beta && !(*extended.smooth_l1_beta > 0.0 && std::isfinite(*extended.smooth_l1_beta))) {
    throw InputError(where + ": key 'extended.objective.smooth_l1_beta' must be a finite number > 0");
  }
}

FusionConfig load_fusion_config(const std::string& path) {
  return from_node(load_yaml_file(path), path, nullptr);
}

FusionConfig fusion_config_from_yaml(const std::string& text, const std::string& name) {
  return from_node(load_yaml_text(text, name), name, nullptr);
}

FusionConfig fusion_config_from_yaml(const std::string& text, const std::string& name,
                                     FusionVariant absent_variant) {
  return from_node(load_yaml_text(text, name), name, &absent_variant);
}

nlohmann::ordered_json fusion_config_to_json(const FusionConfig& c) {
  nlohmann::ordered_json j;
  j["features"] = {{"frame", feature_frame_name(c.frame)}, {"std_floor", c.std_floor}};
  j["network"] = {{"hidden", c.hidden}};
  j["objective"] = {{"smooth_l1_beta", c.objective.smooth_l1_beta},
                    {"l_ce", c.objective.l_ce},
                    {"l_base", c.objective.l_base},
                    {"l_guard", c.objective.l_guard},
                    {"guard_margin", c.objective.guard_margin}};
  nlohmann::ordered_json training;
  training["epochs"] = c.epochs;
  training["batch_size"] = c.batch_size;
  training["seed"] = c.seed;
  training["threads"] = c.threads;
  training["adam"] = {{"learning_rate", c.adam.learning_rate},
                      {"beta1", c.adam.beta1},
                      {"beta2", c.adam.beta2},
                      {"eps", c.adam.eps}};
  j["training"] = std::move(training);
  if (c.is_paper()) return j;  // exactly the pre-variant keys (byte-identical checkpoints)
  const ExtendedFusionConfig& e = c.extended;
  j["variant"] = fusion_variant_name(c.variant);
  nlohmann::ordered_json gate = {
      {"enabled", e.standstill_gate.enabled}, {"speed", e.standstill_gate.speed}, {"steps", e.standstill_gate.steps}};
  // Written only when set: checkpoints without it are byte for byte what they were.
  if (e.standstill_gate.train_on_gated) gate["train_on_gated"] = true;
  j["extended"] = {
      {"standstill_gate", std::move(gate)},
      {"leader",
       {{"enabled", e.leader.enabled},
        {"range", e.leader.range},
        {"lane_half_width", e.leader.lane_half_width},
        {"max_heading_difference", e.leader.max_heading_difference},
        {"min_gap", e.leader.min_gap},
        {"max_required_decel", e.leader.max_required_decel}}},
      {"map",
       {{"enabled", e.map.enabled},
        {"range", e.map.range},
        {"lane_half_width", e.map.lane_half_width},
        {"max_heading_difference", e.map.max_heading_difference},
        {"end_margin", e.map.end_margin},
        {"lookahead", e.map.lookahead}}},
      {"regime_balance", e.regime_balance}};
  if (e.follow.enabled) {
    j["extended"]["follow"] = {{"enabled", true},
                               {"accel", e.follow.accel},
                               {"decel", e.follow.decel},
                               {"time_headway", e.follow.time_headway},
                               {"min_gap", e.follow.min_gap},
                               {"max_decel", e.follow.max_decel},
                               {"min_desired_speed", e.follow.min_desired_speed},
                               {"substeps", e.follow.substeps}};
  }
  if (e.sharp_turns.enabled) {
    j["extended"]["sharp_turns"] = {
        {"enabled", true}, {"yaw_rate", e.sharp_turns.yaw_rate}, {"accel", e.sharp_turns.accel}};
  }
  // Written only when set: checkpoints without it are byte for byte what they were.
  if (e.heldout_fit > 0) j["extended"]["heldout_fit"] = e.heldout_fit;
  if (e.baseline_modes.enabled) {
    j["extended"]["baseline_modes"] = {{"enabled", true}, {"count", e.baseline_modes.count}};
  }
  if (e.l_guard) j["extended"]["objective"]["l_guard"] = *e.l_guard;
  if (e.smooth_l1_beta) j["extended"]["objective"]["smooth_l1_beta"] = *e.smooth_l1_beta;
  return j;
}

}  // namespace trajfuse
