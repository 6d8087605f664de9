#pragma once
// The EKF multi-mode candidate generator (method.md sections 4 and 5): filter
// the history, then roll the unicycle forward under five constant controls.
#include <array>
#include <string_view>

#include "predictor/observations.hpp"
#include "predictor/predictor_config.hpp"
#include "predictor/types.hpp"
#include "predictor/unicycle_model.hpp"

namespace trajfuse {

inline constexpr int kNumModes = 5;
enum ModeIndex : int { kCv = 0, kAccel = 1, kDecel = 2, kLeft = 3, kRight = 4 };
inline constexpr std::array<std::string_view, kNumModes> kModeNames = {"cv", "accel", "decel",
                                                                        "left", "right"};

struct CandidateSet {
  UnicycleModel::State state;            // x_hat
  UnicycleModel::Covariance covariance;  // P_hat
  double a_rep = 0.0;
  double omega_rep = 0.0;
  std::array<UnicycleModel::Control, kNumModes> controls;  // constant control per mode
  std::array<Trajectory, kNumModes> candidates;            // C_1..C_5, T points each
  std::array<double, kNumModes> mode_probs{};              // pi = softmax(score)
  std::array<double, kNumModes> mode_scores{};
  // s = [v, a_rep, omega_rep, sqrt(P00 + P11), sqrt(P33)]
  std::array<double, 5> motion_summary{};
};

class CandidateGenerator {
 public:
  explicit CandidateGenerator(const PredictorConfig& config);

  // Any history of 3 to kMaxSteps finite points, oldest first. Shorter
  // histories than config.history average over min(control_window, n - 1)
  // controls. Throws InputError on a history shorter than 3 points. The
  // output-parameter form exists for the hot loop: it never allocates.
  void generate(HistoryView history, CandidateSet& out) const;
  CandidateSet generate(HistoryView history) const;

  // x_hat and P_hat alone (method.md section 4).
  void filter(const Observations& obs, UnicycleModel::State& x, UnicycleModel::Covariance& P) const;

  // C_k: the positions after applying f 1..T times from x0 with constant u.
  void rollout(const UnicycleModel::State& x0, const UnicycleModel::Control& u, Trajectory& traj) const;

  const PredictorConfig& config() const { return config_; }
  int horizon() const { return config_.horizon; }

 private:
  PredictorConfig config_;
  UnicycleModel model_;
  UnicycleModel::Covariance p0_, q_, r_;
};

// Throws InputError unless the history has `expected` points (any count >= 3
// when expected <= 0), all finite. `what` names the record in the message.
void validate_history(HistoryView history, int expected);

}  // namespace trajfuse
