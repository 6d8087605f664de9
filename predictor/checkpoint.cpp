#include "predictor/checkpoint.hpp"

#include <cmath>
#include <cstdio>

#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/version.hpp"

namespace trajfuse {

namespace {

using Json = nlohmann::ordered_json;
using Reader = JsonFieldReader;

nlohmann::ordered_json layout_to_json(const FeatureLayout& l, const FusionConfig& fusion) {
  nlohmann::ordered_json blocks = nlohmann::ordered_json::array();
  auto add = [&](const std::string& name, int offset, int size) {
    blocks.push_back({{"block", name}, {"offset", offset}, {"size", size}});
  };
  add("baseline", l.baseline_offset(), l.trajectory_size());
  for (int k = 1; k <= l.modes; ++k) {
    add(std::string(kModeNames[k - 1]) + "_minus_baseline", l.delta_offset(k), l.trajectory_size());
  }
  add("weighted_mean_minus_baseline", l.mean_delta_offset(), l.trajectory_size());
  add("mode_probs", l.probs_offset(), l.modes);
  add("most_probable_mode_onehot", l.onehot_offset(), l.modes);
  add("motion_summary", l.summary_offset(), kMotionSummarySize);
  int offset = l.context_offset();
  if (fusion.leader_context()) {
    add("leader_context", offset, kLeaderContextSize);
    offset += kLeaderContextSize;
  }
  if (fusion.map_context()) {
    add("map_context", offset, kMapContextSize);
    offset += kMapContextSize;
  }
  const int alternatives = fusion.baseline_alternatives();
  if (alternatives > 0) add("baseline_mode_probs", offset, 1 + alternatives);
  const auto extras = extra_candidate_names(fusion.follow_candidate(), fusion.sharp_turns(), alternatives);
  for (std::size_t i = 0; i < extras.size(); ++i) {
    add(extras[i] + "_minus_baseline", l.extra_offset(static_cast<int>(i)), l.trajectory_size());
  }
  return blocks;
}

}  // namespace



nlohmann::ordered_json fusion_configs_to_json(const PredictorConfig& predictor, const FusionConfig& fusion) {
  nlohmann::ordered_json j;
  j["predictor"] = predictor_config_to_json(predictor);
  j["fusion"] = fusion_config_to_json(fusion);
  return j;
}

nlohmann::ordered_json fusion_provenance(const PredictorConfig& predictor, const FusionConfig& fusion,
                                         const nlohmann::ordered_json& inputs) {
  nlohmann::ordered_json p;
  p["trajfuse_version"] = kVersion;
  p["git_commit"] = kGitCommit;
  p["build_type"] = kBuildType;
  p["config_hash"] = "fnv1a64:" + fnv1a64_hex(dump_json(fusion_configs_to_json(predictor, fusion)));
  p["seed"] = fusion.seed;
  p["inputs"] = inputs;
  return p;
}

std::string checkpoint_to_text(const FusionModel& m) {
  const FeatureLayout layout = m.layout();
  nlohmann::ordered_json j;
  j["format"] = m.fusion.is_paper()            ? kFusionCheckpointFormat
                : m.fusion.baseline_modes()   ? kFusionCheckpointFormatBaselineModes
                : m.fusion.sharp_turns()      ? kFusionCheckpointFormatSharpTurns
                : m.fusion.follow_candidate() ? kFusionCheckpointFormatFollow
                                              : kFusionCheckpointFormatExtended;
  j["provenance"] = m.provenance;
  j["config"] = fusion_configs_to_json(m.predictor, m.fusion);

  nlohmann::ordered_json features;
  features["frame"] = feature_frame_name(m.fusion.frame);
  features["horizon"] = layout.horizon;
  features["modes"] = layout.modes;
  features["length"] = layout.length();
  features["layout"] = layout_to_json(layout, m.fusion);
  features["mean"] = m.stats.mean;
  features["std"] = m.stats.std;
  j["features"] = std::move(features);

  nlohmann::ordered_json network;
  network["hidden_activation"] = "relu";
  network["output"] = "softmax";
  network["candidates"] = candidate_names(m.fusion);
  network["layers"] = dense_layers_to_json(m.network);
  j["network"] = std::move(network);

  const TrainingSummary& t = m.training;
  nlohmann::ordered_json training;
  training["epochs"] = t.epochs;
  training["best_epoch"] = t.best_epoch;
  training["heldout_ade"] = t.heldout_ade;
  training["heldout_fde"] = t.heldout_fde;
  training["heldout_baseline_ade"] = t.heldout_baseline_ade;
  training["heldout_oracle_ade"] = t.heldout_oracle_ade;
  training["train_samples"] = t.train_samples;
  training["heldout_samples"] = t.heldout_samples;
  nlohmann::ordered_json history = nlohmann::ordered_json::array();
  for (const auto& e : t.history) {
    history.push_back({{"epoch", e.epoch},
                       {"loss", e.loss},
                       {"smooth_l1", e.terms.smooth_l1},
                       {"cross_entropy", e.terms.cross_entropy},
                       {"baseline_retention", e.terms.baseline_retention},
                       {"guard", e.terms.guard},
                       {"heldout_ade", e.heldout_ade},
                       {"heldout_fde", e.heldout_fde}});
  }
  training["history"] = std::move(history);
  j["training"] = std::move(training);

  return seal_with_checksum(j);
}

FusionModel checkpoint_from_text(const std::string& text, const std::string& name) {
  const Json j = open_sealed(text, name,
                             std::vector<std::string>{kFusionCheckpointFormat, kFusionCheckpointFormatExtended,
                                                      kFusionCheckpointFormatFollow,
                                                      kFusionCheckpointFormatSharpTurns,
                                                      kFusionCheckpointFormatBaselineModes});
  Reader r(name);
  FusionModel m;
  m.provenance = r.object(j, "provenance", "");
  const Json& config = r.object(j, "config", "");
  m.predictor = predictor_config_from_yaml(r.object(config, "predictor", "config").dump(),
                                           name + ": config.predictor");
  const Json& fusion = r.object(config, "fusion", "config");
  // Format 1 predates variants: its config has no `variant` and is the paper.
  const std::string format = r.string(j, "format", "");
  const bool follow_format = format == kFusionCheckpointFormatFollow;
  const bool sharp_format = format == kFusionCheckpointFormatSharpTurns;
  const bool modes_format = format == kFusionCheckpointFormatBaselineModes;
  const bool extended_format =
      follow_format || sharp_format || modes_format || format == kFusionCheckpointFormatExtended;
  if (extended_format != fusion.contains("variant")) {
    r.fail("config.fusion.variant", extended_format ? "is required in formats 2 to 5" : "is not allowed in format 1");
  }
  m.fusion = fusion_config_from_yaml(fusion.dump(), name + ": config.fusion", FusionVariant::kPaper);
  if (extended_format == m.fusion.is_paper()) {
    r.fail("config.fusion.variant", "disagrees with the format (1: paper, 2 to 5: extended)");
  }
  // Format 3 is format 2 plus the follow candidate, and only that; format 4
  // is format 2 plus the sharp turns, with or without the follow candidate;
  // format 5 is format 2 plus the baseline's modes, with or without either.
  if (modes_format != m.fusion.baseline_modes()) {
    r.fail("config.fusion.extended.baseline_modes.enabled",
           modes_format ? "must be true in format 5" : "is only allowed in format 5");
  }
  if (!modes_format && sharp_format != m.fusion.sharp_turns()) {
    r.fail("config.fusion.extended.sharp_turns.enabled",
           sharp_format ? "must be true in format 4" : "is only allowed in formats 4 and 5");
  }
  if (!modes_format && !sharp_format && follow_format != m.fusion.follow_candidate()) {
    r.fail("config.fusion.extended.follow.enabled",
           follow_format ? "must be true in format 3" : "is only allowed in formats 3 to 5");
  }
  const FeatureLayout layout = m.layout();

  const Json& features = r.object(j, "features", "");
  if (r.string(features, "frame", "features") != feature_frame_name(m.fusion.frame)) {
    r.fail("features.frame", "disagrees with config.fusion.features.frame");
  }
  if (r.integer(features, "horizon", "features") != layout.horizon) {
    r.fail("features.horizon", "disagrees with config.predictor.sample.horizon");
  }
  if (r.integer(features, "modes", "features") != layout.modes) {
    r.fail("features.modes", "must be " + std::to_string(layout.modes));
  }
  if (r.integer(features, "length", "features") != layout.length()) {
    r.fail("features.length", "must be " + std::to_string(layout.length()) + " for horizon " +
                                  std::to_string(layout.horizon));
  }
  const auto n_features = static_cast<std::size_t>(layout.length());
  m.stats.mean = r.numbers(features, "mean", "features", n_features);
  m.stats.std = r.numbers(features, "std", "features", n_features);
  for (std::size_t i = 0; i < n_features; ++i) {
    if (!(m.stats.std[i] > 0)) r.fail("features.std[" + std::to_string(i) + "]", "must be positive");
  }

  const Json& network = r.object(j, "network", "");
  if (r.string(network, "hidden_activation", "network") != "relu") {
    r.fail("network.hidden_activation", "must be 'relu'");
  }
  if (r.string(network, "output", "network") != "softmax") r.fail("network.output", "must be 'softmax'");
  const Json& layers = r.get(network, "layers", "network");
  std::vector<int> sizes = {layout.length()};
  sizes.insert(sizes.end(), m.fusion.hidden.begin(), m.fusion.hidden.end());
  sizes.push_back(layout.candidates());
  m.network = dense_layers_from_json(layers, sizes, r, "network.layers");

  const Json& training = r.object(j, "training", "");
  TrainingSummary& t = m.training;
  t.epochs = r.integer(training, "epochs", "training");
  t.best_epoch = r.integer(training, "best_epoch", "training");
  t.heldout_ade = r.number(training, "heldout_ade", "training");
  t.heldout_fde = r.number(training, "heldout_fde", "training");
  t.heldout_baseline_ade = r.number(training, "heldout_baseline_ade", "training");
  t.heldout_oracle_ade = r.number(training, "heldout_oracle_ade", "training");
  t.train_samples = r.integer(training, "train_samples", "training");
  t.heldout_samples = r.integer(training, "heldout_samples", "training");
  const Json& history = r.get(training, "history", "training");
  if (!history.is_array()) r.fail("training.history", "must be a list");
  for (std::size_t i = 0; i < history.size(); ++i) {
    const std::string path = "training.history[" + std::to_string(i) + "]";
    const Json& e = history[i];
    EpochRecord rec;
    rec.epoch = r.integer(e, "epoch", path);
    rec.loss = r.number(e, "loss", path);
    rec.terms.smooth_l1 = r.number(e, "smooth_l1", path);
    rec.terms.cross_entropy = r.number(e, "cross_entropy", path);
    rec.terms.baseline_retention = r.number(e, "baseline_retention", path);
    rec.terms.guard = r.number(e, "guard", path);
    rec.heldout_ade = r.number(e, "heldout_ade", path);
    rec.heldout_fde = r.number(e, "heldout_fde", path);
    t.history.push_back(rec);
  }
  if (t.best_epoch < 1 || t.best_epoch > t.epochs) r.fail("training.best_epoch", "must be between 1 and epochs");
  return m;
}

void save_checkpoint(const std::string& path, const FusionModel& model) {
  write_made_text_file_atomic(path, [&] { return checkpoint_to_text(model); });
}

FusionModel load_checkpoint(const std::string& path) {
  return checkpoint_from_text(read_text_file(path), path);
}

}  // namespace trajfuse
