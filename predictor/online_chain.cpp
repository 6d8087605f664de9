#include "predictor/online_chain.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <utility>

#include "predictor/errors.hpp"

namespace trajfuse {

namespace {

constexpr std::array<std::pair<OnlineVariant, const char*>, 7> kVariantNames = {{
    {OnlineVariant::none, "none"},
    {OnlineVariant::cv, "cv"},
    {OnlineVariant::ekf_mean, "ekf_mean"},
    {OnlineVariant::baseline, "baseline"},
    {OnlineVariant::fused, "fused"},
    {OnlineVariant::external, "external"},
    {OnlineVariant::oracle, "oracle"},
}};

bool uses_baseline(OnlineVariant v) {
  return v == OnlineVariant::baseline || v == OnlineVariant::fused || v == OnlineVariant::external;
}

// The future repeats the last point.
void stand_still(const Point2& now, int horizon, Trajectory& out) {
  out.resize(horizon, 2);
  for (int t = 0; t < horizon; ++t) out.row(t) = now.transpose();
}

// The last step repeated: now + (t + 1) (q_now - q_prev).
void constant_velocity(HistoryView h, int horizon, Trajectory& out) {
  const Point2 now = h.back();
  const Point2 step = h[h.size() - 1] - h[h.size() - 2];
  out.resize(horizon, 2);
  for (int t = 0; t < horizon; ++t) out.row(t) = (now + step * (t + 1)).transpose();
}

// C_bar = sum_k pi_k C_k (method.md section 6).
void weighted_mean_candidate(const CandidateSet& c, int horizon, Trajectory& out) {
  out.setZero(horizon, 2);
  for (int k = 0; k < kNumModes; ++k) out += c.mode_probs[k] * c.candidates[k];
}

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

OnlinePrediction::Source source_for(int points, int full) {
  if (points >= full) return OnlinePrediction::Source::full;
  if (points >= 3) return OnlinePrediction::Source::ekf_short;
  if (points == 2) return OnlinePrediction::Source::cv_short;
  return OnlinePrediction::Source::standstill;
}

}  // namespace

std::vector<std::string> online_variant_names() {
  std::vector<std::string> names;
  for (const auto& [v, name] : kVariantNames) names.emplace_back(name);
  return names;
}

OnlineVariant parse_online_variant(const std::string& name) {
  for (const auto& [v, n] : kVariantNames) {
    if (name == n) return v;
  }
  std::string known;
  for (const auto& n : online_variant_names()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown predictor variant '" + name + "' (valid: " + known + ")");
}

std::string to_string(OnlineVariant v) {
  for (const auto& [variant, name] : kVariantNames) {
    if (variant == v) return name;
  }
  return "unknown";
}

std::string to_string(OnlinePrediction::Source s) {
  switch (s) {
    case OnlinePrediction::Source::full: return "full";
    case OnlinePrediction::Source::ekf_short: return "ekf_short";
    case OnlinePrediction::Source::cv_short: return "cv_short";
    case OnlinePrediction::Source::standstill: return "standstill";
  }
  return "unknown";
}

OnlineChain::OnlineChain(OnlineVariant v, const PredictorConfig& config, std::unique_ptr<Predictor> baseline,
                         std::optional<FusionModel> fusion)
    : variant_(v), config_(config), generator_(config), baseline_(std::move(baseline)) {
  const std::string where = "online chain '" + to_string(v) + "'";
  config_.validate(where);
  if (uses_baseline(v) && !baseline_) throw InputError(where + " needs a baseline predictor");
  if (v == OnlineVariant::fused) {
    if (!fusion) throw InputError(where + " needs a fusion checkpoint");
    if (fusion->predictor.history != config_.history || fusion->predictor.horizon != config_.horizon) {
      throw InputError(where + ": the fusion checkpoint was trained for history " +
                       std::to_string(fusion->predictor.history) + " and horizon " +
                       std::to_string(fusion->predictor.horizon) + ", the chain runs history " +
                       std::to_string(config_.history) + " and horizon " + std::to_string(config_.horizon));
    }
    fusion_ = std::make_unique<FusionPipeline>(std::move(*fusion));
    fusion_->time_candidates(true);
  }
}

OnlineChain::~OnlineChain() = default;
OnlineChain::OnlineChain(OnlineChain&&) noexcept = default;
OnlineChain& OnlineChain::operator=(OnlineChain&&) noexcept = default;

void OnlineChain::fail(const std::string& what) const {
  throw RuntimeFailure("online chain '" + to_string(variant_) + "': " + what);
}

void OnlineChain::predict_short(const Sample& agent, OnlinePrediction& out) {
  const HistoryView h(agent.history);
  const int horizon = config_.horizon;
  if (variant_ == OnlineVariant::none || h.size() == 1) {
    stand_still(h.back(), horizon, out.future);
  } else if (h.size() == 2) {
    constant_velocity(h, horizon, out.future);
  } else {
    const auto t0 = Clock::now();
    generator_.generate(h, candidates_);
    weighted_mean_candidate(candidates_, horizon, out.future);
    times_.candidates += since(t0);
  }
}

void OnlineChain::predict(std::span<const Sample> agents, std::vector<OnlinePrediction>& out) {
  if (variant_ == OnlineVariant::oracle) {
    throw InputError("online chain 'oracle': the true futures come from the simulation, not the chain");
  }
  const int full = config_.history, horizon = config_.horizon;
  out.resize(agents.size());
  full_index_.clear();
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const Sample& a = agents[i];
    const int n = static_cast<int>(a.history.size());
    if (n < 1 || n > full) {
      throw InputError("agent '" + a.id + "' has " + std::to_string(n) + " history points, the online chain takes 1 to " +
                       std::to_string(full));
    }
    for (int k = 0; k < n; ++k) {
      if (!std::isfinite(a.history[k].x()) || !std::isfinite(a.history[k].y())) {
        throw InputError("agent '" + a.id + "' history point " + std::to_string(k) + " is not finite");
      }
    }
    OnlinePrediction& o = out[i];
    o.id = a.id;
    o.history_points = n;
    o.source = source_for(n, full);
    if (n < full) {
      predict_short(a, o);
      continue;
    }
    switch (variant_) {
      case OnlineVariant::none: stand_still(a.history.back(), horizon, o.future); break;
      case OnlineVariant::cv: constant_velocity(a.history, horizon, o.future); break;
      case OnlineVariant::ekf_mean: {
        const auto t0 = Clock::now();
        generator_.generate(a.history, candidates_);
        weighted_mean_candidate(candidates_, horizon, o.future);
        times_.candidates += since(t0);
        break;
      }
      default: full_index_.push_back(i); break;  // baseline, fused, external: one call below
    }
  }
  if (!full_index_.empty()) run_baseline(agents, out);
}

void OnlineChain::run_baseline(std::span<const Sample> agents, std::vector<OnlinePrediction>& out) {
  const int horizon = config_.horizon;
  // The predictor sees one contiguous span: the tick itself when every agent
  // has a full history (the steady state), else copies into reused slots.
  std::span<const Sample> batch = agents;
  if (full_index_.size() != agents.size()) {
    full_agents_.resize(full_index_.size());
    for (std::size_t j = 0; j < full_index_.size(); ++j) full_agents_[j] = agents[full_index_[j]];
    batch = full_agents_;
  }
  const std::string name = baseline_->name();
  const auto t_baseline = Clock::now();
  try {
    baseline_->predict(batch, horizon, predictions_);
  } catch (const std::exception& e) {
    fail("baseline predictor '" + name + "' failed: " + e.what());
  }
  times_.baseline += since(t_baseline);
  if (predictions_.size() != batch.size()) {
    fail("baseline predictor '" + name + "' answered " + std::to_string(predictions_.size()) + " predictions for " +
         std::to_string(batch.size()) + " agents");
  }
  for (std::size_t j = 0; j < batch.size(); ++j) {
    const Prediction& p = predictions_[j];
    if (p.modes.empty() || p.modes.size() != p.probs.size()) {
      fail("baseline predictor '" + name + "' gave agent '" + batch[j].id + "' " + std::to_string(p.modes.size()) +
           " modes and " + std::to_string(p.probs.size()) + " probabilities");
    }
    const Trajectory& c0 = p.most_probable();
    if (c0.rows() != horizon || !c0.allFinite()) {
      fail("baseline predictor '" + name + "' gave agent '" + batch[j].id + "' a most probable mode of " +
           std::to_string(c0.rows()) + " points" + (c0.allFinite() ? "" : " with non-finite values") +
           ", expected " + std::to_string(horizon) + " finite points");
    }
  }

  if (variant_ != OnlineVariant::fused) {
    for (std::size_t j = 0; j < batch.size(); ++j) out[full_index_[j]].future = predictions_[j].most_probable();
    return;
  }
  const auto t_fusion = Clock::now();
  const double candidates_before = fusion_->candidate_seconds();
  histories_.resize(batch.size());
  c0_.resize(batch.size());
  fused_.resize(batch.size());
  contexts_.resize(batch.size());
  for (std::size_t j = 0; j < batch.size(); ++j) {
    histories_[j] = batch[j].history;
    c0_[j] = &predictions_[j].most_probable();
    contexts_[j] = agent_context(batch[j], &predictions_[j]);
  }
  fusion_->fuse_batch(histories_, c0_, fused_, contexts_);
  for (std::size_t j = 0; j < batch.size(); ++j) out[full_index_[j]].future = fused_[j].fused;
  // The candidates made inside the fusion are counted as candidates.
  const double candidates = fusion_->candidate_seconds() - candidates_before;
  times_.candidates += candidates;
  times_.fusion += since(t_fusion) - candidates;
}

}  // namespace trajfuse
