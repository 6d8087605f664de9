#pragma once
// The online prediction chain (issue #7, closed loop): what the closed loop
// calls every tick for every vehicle near an ego. One variant picks what an
// agent with a full history gets:
//   none      everyone stands still (the future repeats the last point)
//   cv        constant velocity from the last two points
//   ekf_mean  C_bar = sum_k pi_k C_k of the EKF candidates (method.md 5, 6)
//   baseline  C_0, the baseline predictor's most probable mode
//   fused     the fusion model over C_0 and the EKF candidates (method.md 6, 7)
//   external  C_0 of a baseline that runs in another process
//   oracle    the true future: supplied by the caller (sim side), never here
// Agents seen for less than the full history fall back by length, the same in
// every variant except `none` (which stands everyone still): 3..H-1 points
// the EKF C_bar, 2 points constant velocity, 1 point standing still.
// World frame throughout. libsumo-free.
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "predictor/fusion_model.hpp"
#include "predictor/fusion_pipeline.hpp"
#include "predictor/mode_candidates.hpp"
#include "predictor/predictor.hpp"
#include "predictor/predictor_config.hpp"

namespace trajfuse {

enum class OnlineVariant { none, cv, ekf_mean, baseline, fused, external, oracle };

// InputError naming the bad name and the valid ones.
OnlineVariant parse_online_variant(const std::string& name);
std::string to_string(OnlineVariant v);
std::vector<std::string> online_variant_names();

struct OnlinePrediction {
  std::string id;
  Trajectory future;        // horizon points, world frame
  int history_points = 0;   // what the agent had (1..H)
  // Which branch ran, decided by the history length alone (H points: full,
  // 3..H-1: ekf_short, 2: cv_short, 1: standstill), so the counts are the
  // same for every variant on the same traffic.
  enum class Source { full, ekf_short, cv_short, standstill } source = Source::full;
};

// "full", "ekf_short", "cv_short", "standstill" (the metrics.json keys).
std::string to_string(OnlinePrediction::Source s);

// Seconds spent per stage by predict() since the last reset_times(): the
// baseline predictor's call, the EKF candidates (ekf_mean, the short
// histories, and inside the fusion), the fusion network and weighting.
struct OnlineChainTimes {
  double baseline = 0.0, candidates = 0.0, fusion = 0.0;
};

// Not thread-safe (it owns scratch buffers and the predictor): one per thread.
class OnlineChain {
 public:
  // baseline: the Predictor behind baseline, fused and external (may be null
  // for the others); fusion: the checkpoint for fused. InputError when the
  // variant's parts are missing or disagree with `config` (history, horizon).
  OnlineChain(OnlineVariant v, const PredictorConfig& config, std::unique_ptr<Predictor> baseline,
              std::optional<FusionModel> fusion);
  ~OnlineChain();
  OnlineChain(OnlineChain&&) noexcept;
  OnlineChain& operator=(OnlineChain&&) noexcept;

  // One tick: all agents (Samples whose history has 1..H finite points, world
  // frame; `future` unused), out[i] for agents[i] (out is resized). The
  // baseline predictor sees the full-history agents of the tick in one call.
  // InputError for a bad history (naming the agent) or for `oracle`;
  // RuntimeFailure naming the variant when the baseline predictor fails or
  // answers out of contract. Reuses its buffers: in steady state (same
  // agents) no allocation besides what the baseline predictor does itself.
  void predict(std::span<const Sample> agents, std::vector<OnlinePrediction>& out);

  const OnlineChainTimes& times() const { return times_; }
  void reset_times() { times_ = {}; }

  OnlineVariant variant() const { return variant_; }
  const PredictorConfig& config() const { return config_; }

 private:
  void predict_short(const Sample& agent, OnlinePrediction& out);
  void run_baseline(std::span<const Sample> agents, std::vector<OnlinePrediction>& out);
  [[noreturn]] void fail(const std::string& what) const;

  OnlineVariant variant_;
  PredictorConfig config_;
  CandidateGenerator generator_;
  std::unique_ptr<Predictor> baseline_;
  std::unique_ptr<FusionPipeline> fusion_;
  // Scratch, reused from tick to tick.
  CandidateSet candidates_;
  std::vector<std::size_t> full_index_;     // agents with a full history
  std::vector<Sample> full_agents_;         // their copies when the tick is mixed
  std::vector<Prediction> predictions_;     // the baseline's answer
  std::vector<HistoryView> histories_;
  std::vector<const Trajectory*> c0_;
  std::vector<FusionResult> fused_;
  std::vector<AgentContext> contexts_;  // neighbours for the extended fusion variant
  OnlineChainTimes times_;
};

}  // namespace trajfuse
