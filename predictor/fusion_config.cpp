#include "predictor/fusion_config.hpp"

#include "predictor/config_reader.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {

namespace {

void read_extended(YamlMap& root, ExtendedFusionConfig& e) {
  YamlMap ext = root.child("extended");
  YamlMap gate = ext.child("standstill_gate");
  gate.read("enabled", e.standstill_gate.enabled);
  gate.read("speed", e.standstill_gate.speed);
  gate.read("steps", e.standstill_gate.steps);
  gate.finish();
  YamlMap leader = ext.child("leader");
  leader.read("enabled", e.leader.enabled);
  leader.read("range", e.leader.range);
  leader.read("lane_half_width", e.leader.lane_half_width);
  leader.read("max_heading_difference", e.leader.max_heading_difference);
  leader.read("min_gap", e.leader.min_gap);
  leader.read("max_required_decel", e.leader.max_required_decel);
  leader.finish();
  YamlMap map = ext.child("map");
  map.read("enabled", e.map.enabled);
  map.read("range", e.map.range);
  map.read("lane_half_width", e.map.lane_half_width);
  map.read("max_heading_difference", e.map.max_heading_difference);
  map.read("end_margin", e.map.end_margin);
  map.read("lookahead", e.map.lookahead);
  map.finish();
  ext.read("regime_balance", e.regime_balance);
  ext.finish();
}

FusionConfig from_node(const YAML::Node& root_node, const std::string& name,
                       const FusionVariant* absent_variant) {
  FusionConfig c;
  YamlMap root(root_node, name, "");
  if (absent_variant && !root.has("variant")) c.variant = *absent_variant;
  std::string variant = fusion_variant_name(c.variant);
  root.read("variant", variant);
  if (variant == "paper") {
    c.variant = FusionVariant::kPaper;
  } else if (variant == "extended") {
    c.variant = FusionVariant::kExtended;
  } else {
    root.fail("variant", "is '" + variant + "', expected paper or extended");
  }
  read_extended(root, c.extended);

  YamlMap features = root.child("features");
  std::string frame = feature_frame_name(c.frame);
  features.read("frame", frame);
  try {
    c.frame = feature_frame_from_name(frame);
  } catch (const InputError& e) {
    features.fail("frame", std::string("is invalid: ") + e.what());
  }
  features.read("std_floor", c.std_floor);
  features.finish();

  YamlMap network = root.child("network");
  network.read("hidden", c.hidden);
  network.finish();

  YamlMap objective = root.child("objective");
  objective.read("smooth_l1_beta", c.objective.smooth_l1_beta);
  objective.read("l_ce", c.objective.l_ce);
  objective.read("l_base", c.objective.l_base);
  objective.read("l_guard", c.objective.l_guard);
  objective.read("guard_margin", c.objective.guard_margin);
  objective.finish();

  YamlMap training = root.child("training");
  training.read("epochs", c.epochs);
  training.read("batch_size", c.batch_size);
  training.read("seed", c.seed);
  training.read("threads", c.threads);
  YamlMap adam = training.child("adam");
  adam.read("learning_rate", c.adam.learning_rate);
  adam.read("beta1", c.adam.beta1);
  adam.read("beta2", c.adam.beta2);
  adam.read("eps", c.adam.eps);
  adam.finish();
  training.finish();

  root.finish();
  c.validate(name);
  return c;
}

}  // namespace

std::string fusion_variant_name(FusionVariant v) { return v == FusionVariant::kPaper ? "paper" : "extended"; }

void FusionConfig::validate(const std::string& where) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key '" + key + "' " + what);
  };
  if (!(std_floor > 0)) bad("features.std_floor", "must be positive");
  if (hidden.empty()) bad("network.hidden", "must list at least one hidden layer size");
  for (int h : hidden) {
    if (h < 1 || h > 4096) bad("network.hidden", "sizes must be between 1 and 4096");
  }
  if (!(objective.smooth_l1_beta > 0)) bad("objective.smooth_l1_beta", "must be positive");
  if (!(objective.l_ce >= 0)) bad("objective.l_ce", "must be >= 0");
  if (!(objective.l_base >= 0)) bad("objective.l_base", "must be >= 0");
  if (!(objective.l_guard >= 0)) bad("objective.l_guard", "must be >= 0");
  if (!(objective.guard_margin >= 0)) bad("objective.guard_margin", "must be >= 0");
  if (epochs < 1) bad("training.epochs", "must be at least 1");
  if (batch_size < 1) bad("training.batch_size", "must be at least 1");
  if (seed < 0) bad("training.seed", "must be >= 0");
  if (threads < 1 || threads > 64) bad("training.threads", "must be between 1 and 64");
  if (!(adam.learning_rate > 0)) bad("training.adam.learning_rate", "must be positive");
  if (!(adam.beta1 >= 0 && adam.beta1 < 1)) bad("training.adam.beta1", "must be in [0, 1)");
  if (!(adam.beta2 >= 0 && adam.beta2 < 1)) bad("training.adam.beta2", "must be in [0, 1)");
  if (!(adam.eps > 0)) bad("training.adam.eps", "must be positive");
  const ExtendedFusionConfig& e = extended;
  if (!(e.standstill_gate.speed > 0)) bad("extended.standstill_gate.speed", "must be positive");
  if (e.standstill_gate.steps < 1 || e.standstill_gate.steps > 7) {
    bad("extended.standstill_gate.steps", "must be between 1 and 7 (history steps)");
  }
  if (!(e.leader.range > 0)) bad("extended.leader.range", "must be positive");
  if (!(e.leader.lane_half_width > 0)) bad("extended.leader.lane_half_width", "must be positive");
  if (!(e.leader.max_heading_difference > 0 && e.leader.max_heading_difference <= 3.15)) {
    bad("extended.leader.max_heading_difference", "must be in (0, pi]");
  }
  if (!(e.leader.min_gap > 0)) bad("extended.leader.min_gap", "must be positive");
  if (!(e.leader.max_required_decel > 0)) bad("extended.leader.max_required_decel", "must be positive");
  if (!(e.map.range > 0)) bad("extended.map.range", "must be positive");
  if (!(e.map.lane_half_width > 0)) bad("extended.map.lane_half_width", "must be positive");
  if (!(e.map.max_heading_difference > 0 && e.map.max_heading_difference <= 3.15)) {
    bad("extended.map.max_heading_difference", "must be in (0, pi]");
  }
  if (!(e.map.end_margin >= 0)) bad("extended.map.end_margin", "must be >= 0");
  if (!(e.map.lookahead > 0)) bad("extended.map.lookahead", "must be positive");
  if (!(e.regime_balance >= 0 && e.regime_balance <= 1)) bad("extended.regime_balance", "must be in [0, 1]");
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
  j["extended"] = {
      {"standstill_gate",
       {{"enabled", e.standstill_gate.enabled}, {"speed", e.standstill_gate.speed}, {"steps", e.standstill_gate.steps}}},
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
  return j;
}

}  // namespace trajfuse
