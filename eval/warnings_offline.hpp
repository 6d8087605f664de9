#pragma once
// Open-loop collision-warning scoring on recorded samples (method.md 10,
// docs/evaluation.md "Collision warnings"). Every sample with an ego future
// is one (ego, other = the sample's agent, tick = the sample's time) record:
// the ego's recorded future against the agent's predicted future (one variant)
// and its true future. Variants are scored side by side on the same ticks.
#include <functional>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "eval/evaluation_input.hpp"
#include "eval/warnings.hpp"
#include "predictor/predictor_config.hpp"

namespace trajfuse {

struct OfflineWarningVariant {
  std::string name;
  // Writes the variant's predicted future of sample i (as many rows as the
  // sample's future, world frame). Called only for samples that are scored.
  std::function<void(std::size_t i, Trajectory& out)> predict;
};

struct WarningEvaluation {
  std::size_t samples = 0;          // all samples
  std::size_t with_ego_future = 0;  // samples whose ego_future is given
  std::size_t self = 0;             // skipped: the sample's agent is the ego itself
  std::size_t out_of_radius = 0;    // skipped: agent farther than `radius` from the ego now
  std::size_t scored = 0;           // ticks scored per variant
  std::size_t ego_pose_extrapolated = 0;  // scored ticks without "ego_now" (extrapolated back)
  std::size_t egos = 0;             // distinct egos
  double dt = 0.0;
  double ego_hours = 0.0;           // distinct (ego, t) with an ego future, x dt
  std::vector<std::string> names;   // variants in report order
  std::vector<WarningMetrics> metrics;
  std::vector<std::string> notes;   // e.g. why a variant is missing
  WarningConfig config;             // what it was scored with
  bool any() const { return with_ego_future > 0; }
};

// The ego's pose now: "ego_now"/"ego_heading" when the sample gives them, else
// extrapolated one step back from the ego future at constant velocity
// (2 Y_1 - Y_2; heading along the first ego step at least min_heading_step
// long, 0 if none). Size: "ego_size", else the config's ego_length x ego_width.
FootprintPath ego_footprint(const EvalSample& s, const WarningConfig& c, Point2& now_storage);

// Scores every variant on the same ticks. Throws InputError naming the sample
// when the scored samples disagree on dt or a future's length.
WarningEvaluation score_offline_warnings(const SampleSet& samples, std::span<const OfflineWarningVariant> variants,
                                         const WarningConfig& c);

// Built-in variants (method.md 10): constant velocity from the last two history
// points; C_bar of the EKF candidates (histories of 2 points: constant velocity);
// the truth (oracle, the upper bound).
OfflineWarningVariant cv_warning_variant(const SampleSet& samples);
OfflineWarningVariant ekf_mean_warning_variant(const SampleSet& samples, const PredictorConfig& predictor);
OfflineWarningVariant oracle_warning_variant(const SampleSet& samples);

// The variants of each evaluation kind. Fusion: cv, ekf_mean, baseline (C_0),
// fused, oracle; `base_of` / `fused_of` map sample i to its record.
WarningEvaluation fusion_warnings(const SampleSet& samples, const PredictionSet& baseline,
                                  const std::vector<std::size_t>& base_of, const FusedSet& fused,
                                  const std::vector<std::size_t>& fused_of, const PredictorConfig& predictor,
                                  const WarningConfig& c);
// Predictions: cv, ekf_mean, each NAME's most probable mode, oracle (a NAME
// equal to a built-in one is reported as "NAME (file)").
WarningEvaluation predictions_warnings(const SampleSet& samples, const std::vector<PredictionSet>& sets,
                                       const WarningConfig& c);

nlohmann::ordered_json warning_evaluation_to_json(const WarningEvaluation& w);

}  // namespace trajfuse
