#pragma once
// Fusion features (method.md section 6): the baseline C_0 and the EKF
// candidates C_1..C_M moved into the feature frame, and the feature vector
//   phi = [C_0 | C_1-C_0 ... C_M-C_0 | C_bar-C_0 | pi | onehot(argmax pi) | s]
// of length 2T(M+2) + 2M + 5 (99 for T = 6, M = 5), standardised with the
// training set's statistics.
#include <Eigen/Core>
#include <array>
#include <span>
#include <string>
#include <vector>

#include "predictor/mode_candidates.hpp"
#include "predictor/types.hpp"

namespace trajfuse {

// Candidates fused: C_0 (baseline) and the EKF modes C_1..C_M.
inline constexpr int kNumFusionCandidates = kNumModes + 1;
inline constexpr int kMotionSummarySize = 5;

enum class FeatureFrame { kHeading, kTranslate };
std::string feature_frame_name(FeatureFrame frame);
// Throws InputError on a name other than "heading" or "translate".
FeatureFrame feature_frame_from_name(const std::string& name);

// Where each block of phi starts, for a horizon T and M EKF modes.
struct FeatureLayout {
  int horizon = 6;
  int modes = kNumModes;

  int trajectory_size() const { return 2 * horizon; }
  int baseline_offset() const { return 0; }
  // C_k - C_0 for k = 1..M starts at delta_offset(k).
  int delta_offset(int k) const { return trajectory_size() * k; }
  int mean_delta_offset() const { return trajectory_size() * (modes + 1); }
  int probs_offset() const { return trajectory_size() * (modes + 2); }
  int onehot_offset() const { return probs_offset() + modes; }
  int summary_offset() const { return onehot_offset() + modes; }
  int length() const { return summary_offset() + kMotionSummarySize; }
};

// The feature frame: origin at q_now, +x along the EKF heading (heading) or
// the world axes (translate). local = R(-theta) (world - origin).
struct FrameTransform {
  Point2 origin = Point2::Zero();
  double cos_theta = 1.0;
  double sin_theta = 0.0;

  Point2 to_local(const Point2& p) const {
    const Point2 d = p - origin;
    return {cos_theta * d.x() + sin_theta * d.y(), -sin_theta * d.x() + cos_theta * d.y()};
  }
  Point2 to_world(const Point2& p) const {
    return {origin.x() + cos_theta * p.x() - sin_theta * p.y(),
            origin.y() + sin_theta * p.x() + cos_theta * p.y()};
  }
};

FrameTransform make_feature_frame(FeatureFrame frame, const Point2& now, double heading);

// Everything fusion needs about one agent: the EKF output, the frame, and the
// candidates C_0..C_M in both frames. Fixed capacity, no allocation.
struct FusionInputs {
  CandidateSet ekf;
  FrameTransform frame;
  std::array<Trajectory, kNumFusionCandidates> world;  // C_0..C_M, world frame
  std::array<Trajectory, kNumFusionCandidates> local;  // the same in the feature frame
};

// History + baseline -> EKF candidates -> feature frame -> phi (unstandardised).
class FeatureBuilder {
 public:
  FeatureBuilder(const PredictorConfig& predictor, FeatureFrame frame);

  // history: config.history finite points; baseline: config.horizon points.
  // Throws InputError otherwise. Fills `inputs` and writes phi into
  // `features` (layout().length() numbers). Never allocates.
  void build(HistoryView history, const Trajectory& baseline, FusionInputs& inputs,
             std::span<double> features) const;

  const FeatureLayout& layout() const { return layout_; }
  const CandidateGenerator& generator() const { return generator_; }
  FeatureFrame frame() const { return frame_; }

 private:
  CandidateGenerator generator_;
  FeatureFrame frame_;
  FeatureLayout layout_;
};

// phi from candidates already in the feature frame (C_0..C_M), the mode
// probabilities and the motion summary. Exposed for tests.
void assemble_features(const FeatureLayout& layout,
                       const std::array<Trajectory, kNumFusionCandidates>& local,
                       const std::array<double, kNumModes>& mode_probs,
                       const std::array<double, kMotionSummarySize>& motion_summary,
                       std::span<double> features);

// Standardisation (method.md section 6): per entry, population mean and
// standard deviation over the training set, the deviation floored.
struct FeatureStats {
  std::vector<double> mean;
  std::vector<double> std;

  // features: one column per training sample.
  static FeatureStats compute(const Eigen::MatrixXd& features, double std_floor);
  // x <- (x - mean) / std, in place.
  void standardize(std::span<double> x) const;
  int size() const { return static_cast<int>(mean.size()); }
};

}  // namespace trajfuse
