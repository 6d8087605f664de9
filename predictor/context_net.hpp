#pragma once
// `context_net`, the built-in neural baseline: an MLP over the agent-frame
// context (predictor/context_encoder.hpp) that outputs K trajectories as
// offsets from constant velocity, with mode probabilities; trained with a
// winner-takes-all regression loss plus mode classification (docs/baselines.md).
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "predictor/context_encoder.hpp"
#include "predictor/dense_adam.hpp"
#include "predictor/dense_network.hpp"
#include "predictor/features.hpp"
#include "predictor/predictor.hpp"

namespace trajfuse {

struct ContextNetConfig {
  ContextEncoderConfig encoder;
  int modes = 5;                       // K
  std::vector<int> hidden = {128, 128};
  double offset_scale = 1.0;           // m per network output unit
  // An agent at rest (present speed < encoder.rest_speed) gets standing still
  // as its most probable mode; the other modes keep the network's output, so
  // a start stays among the K (docs/baselines.md: chosen by measurement).
  bool rest_gate = true;
  double std_floor = 1e-6;
  // Training.
  double smooth_l1_beta = 1.0;         // m
  double l_cls = 0.5;                  // weight of the mode-classification term
  AdamConfig adam;
  int epochs = 30;
  int batch_size = 256;
  int seed = 0;

  int output_size() const { return modes * 2 * encoder.horizon + modes; }
  void validate(const std::string& where) const;
};

ContextNetConfig load_context_net_config(const std::string& path);
ContextNetConfig context_net_config_from_yaml(const std::string& text, const std::string& name);
nlohmann::ordered_json context_net_config_to_json(const ContextNetConfig& c);

struct ContextNetEpoch {
  int epoch = 0;
  double regression = 0.0;      // WTA SmoothL1, training mean
  double classification = 0.0;  // cross-entropy, training mean
  double heldout_ade = 0.0;     // most probable mode
  double heldout_min_ade = 0.0; // best of K
};

struct ContextNetTraining {
  int epochs = 0;
  int best_epoch = 0;
  double heldout_ade = 0.0;
  double heldout_fde = 0.0;
  double heldout_min_ade = 0.0;
  double heldout_cv_ade = 0.0;  // constant velocity on the same samples, for reference
  int train_samples = 0;
  int heldout_samples = 0;
  std::vector<ContextNetEpoch> history;
};

struct ContextNetModel {
  ContextNetConfig config;
  FeatureStats stats;
  DenseNetwork<double> network;
  ContextNetTraining training;
  nlohmann::ordered_json provenance = nlohmann::ordered_json::object();
};

// /2: the encoder gained the target's acceleration and at-rest flag and the
// interaction slots (issue #5); /1 checkpoints must be retrained.
inline constexpr const char* kContextNetCheckpointFormat = "trajfuse.context-net-checkpoint/2";

// Trains on `train`, keeps the epoch with the lowest held-out ADE of the most
// probable mode. Samples need `history` points of history and `horizon` of
// future (InputError naming the first bad sample otherwise). Progress lines go
// to `progress` when given.
ContextNetModel train_context_net(const std::vector<Sample>& train, const std::vector<Sample>& heldout,
                                  const ContextNetConfig& config, std::ostream* progress = nullptr);

std::string context_net_to_text(const ContextNetModel& model);
ContextNetModel context_net_from_text(const std::string& text, const std::string& name);
void save_context_net(const std::string& path, const ContextNetModel& model);
ContextNetModel load_context_net(const std::string& path);

// Inference: frozen weights, float arithmetic, batched over the agents of a tick.
class ContextNetPredictor final : public Predictor {
 public:
  explicit ContextNetPredictor(ContextNetModel model);
  std::string name() const override { return "context_net"; }
  void predict(std::span<const Sample> agents, int horizon, std::vector<Prediction>& out) override;
  const ContextNetModel& model() const { return model_; }

 private:
  ContextNetModel model_;
  DenseNetwork<float> network_;
  DenseWorkspace<float> workspace_;
  Eigen::MatrixXf inputs_;
  std::vector<double> features_;
  std::vector<bool> rest_;  // per agent of the tick: the rest gate applies
};

}  // namespace trajfuse
