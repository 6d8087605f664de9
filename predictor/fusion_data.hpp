#pragma once
// Training and held-out sets for the fusion network: samples joined with their
// baseline predictions by id, pushed once through the feature builder
// (method.md sections 5 and 6), with the per-sample constants of the
// objective (section 8) precomputed. Training then never touches JSON again.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "predictor/features.hpp"
#include "predictor/fusion_config.hpp"
#include "predictor/sample.hpp"

namespace trajfuse {

// The prediction with each sample's id (K-mode fusion takes all its modes).
// Throws InputError naming both files and the first few ids when a sample has
// no prediction, an id appears twice in either file.
std::vector<const Prediction*> match_predictions(const std::vector<Sample>& samples,
                                                 const std::string& samples_name,
                                                 const std::vector<Prediction>& predictions,
                                                 const std::string& predictions_name);

// C_0 of each prediction: its most probable mode.
std::vector<const Trajectory*> most_probable_modes(const std::vector<const Prediction*>& predictions);

// extended.heldout_fit: moves the share `fit` of the held-out samples to the
// end of `train`, whole agents at a time (an agent is in the share when the
// FNV-1a hash of "scene/agent", or of the id when both are empty, through
// mix64 maps below `fit` in [0, 1)), keeping both sets' order. Deterministic and independent
// of the file order. Returns how many moved; throws InputError naming
// `heldout_name` when no held-out sample would be left to choose the
// checkpoint.
std::size_t move_heldout_share(double fit, std::vector<Sample>& heldout, std::vector<Sample>& train,
                               const std::string& heldout_name);

// Throws InputError when the two sets share a sample id (a held-out sample
// that is also trained on would make checkpoint selection meaningless).
void check_disjoint(const std::vector<Sample>& a, const std::string& a_name,
                    const std::vector<Sample>& b, const std::string& b_name);

// One column per sample, everything in the feature frame.
struct FusionDataset {
  FeatureLayout layout;
  Eigen::MatrixXd features;    // phi, unstandardised: layout.length() x N
  Eigen::MatrixXd candidates;  // C_0..C_M stacked, each 2T numbers: (M+1) 2T x N
  Eigen::MatrixXd targets;     // Y: 2T x N
  std::vector<double> baseline_loss;  // b_i, mean SmoothL1 of C_0
  std::vector<int> oracle;            // k*_i
  // Extended variant only (empty otherwise): samples the standstill gate
  // fixes to C_0 (1) and the samples' truth-labelled regime index
  // (cv, accel, decel, left, right, stationary; -1 when the sample has none).
  std::vector<char> gated;
  std::vector<int> regime;
  int size() const { return static_cast<int>(targets.cols()); }
};

// `name` (the samples file) prefixes errors, which also name the sample id.
FusionDataset build_fusion_dataset(const FeatureBuilder& builder, const std::vector<Sample>& samples,
                                   const std::vector<const Trajectory*>& baselines,
                                   double smooth_l1_beta, const std::string& name);
// The same with what the fusion config's variant needs: the leader context
// from each sample's neighbours, the standstill gate and the regimes.
// `predictions` (one per sample, or null: single-mode baselines) give the
// baseline's other modes (extended.baseline_modes).
FusionDataset build_fusion_dataset(const FeatureBuilder& builder, const std::vector<Sample>& samples,
                                   const std::vector<const Trajectory*>& baselines, const FusionConfig& config,
                                   const std::string& name,
                                   const std::vector<const Prediction*>* predictions = nullptr);

// The regime names of method.md section 9 in the order of FusionDataset::regime.
int regime_index(const std::string& name);

}  // namespace trajfuse
