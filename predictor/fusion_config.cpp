#include "predictor/fusion_config.hpp"

#include "predictor/config_reader.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {

namespace {

FusionConfig from_node(const YAML::Node& root_node, const std::string& name) {
  FusionConfig c;
  YamlMap root(root_node, name, "");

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
}

FusionConfig load_fusion_config(const std::string& path) {
  return from_node(load_yaml_file(path), path);
}

FusionConfig fusion_config_from_yaml(const std::string& text, const std::string& name) {
  return from_node(load_yaml_text(text, name), name);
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
  return j;
}

}  // namespace trajfuse
