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

#include "predictor/follow_candidate.hpp"
#include "predictor/mode_candidates.hpp"
#include "predictor/sample.hpp"
#include "predictor/types.hpp"

namespace trajfuse {

// Candidates fused: C_0 (baseline) and the EKF modes C_1..C_M (the paper);
// the extended variant may add, in this order, the follow candidate
// (follow_candidate.hpp), the two sharp-turn candidates (SharpTurnConfig) and
// up to kMaxBaselineAlternatives of the baseline's other modes
// (BaselineModesConfig).
inline constexpr int kNumFusionCandidates = kNumModes + 1;
inline constexpr int kMaxBaselineAlternatives = 7;
inline constexpr int kMaxExtraCandidates = 3 + kMaxBaselineAlternatives;
inline constexpr int kMaxFusionCandidates = kNumFusionCandidates + kMaxExtraCandidates;

// The two sharp-turn candidates of the extended variant (docs/fusion.md "The
// sharp-turn candidates"): the unicycle from x_hat under the constant control
// (accel, max(omega_rep, yaw_rate)) and (accel, min(omega_rep, -yaw_rate)).
// Why: the paper's Left and Right floor the yaw rate at 0.18 rad/s, a curve
// of about 45 m radius at 8 m/s, while a junction turn is nearer 0.35 rad/s;
// a convex combination cannot reach past its widest candidate, so a turn
// sharper than the floor that has not yet shown in omega_rep is out of reach.
// With both floors the weights span the yaw rates between.
struct SharpTurnConfig {
  bool enabled = false;
  double yaw_rate = 0.35;  // rad/s, the floor of |omega| (above the paper's 0.18)
  double accel = 0.0;      // m/s^2 through the turn (negative: braking)
};

// The baseline's other modes as candidates (docs/fusion.md "The baseline's
// other modes"): after the sharp turns, the `count` most probable modes of
// the baseline prediction other than C_0, most probable first (first on
// ties), each with its probability as a feature. Why: a multimodal
// predictor's second and third modes often hold the braking or the turn its
// top mode missed (on the seed-4 set the best of its top 2 modes is 26 %
// better than its top mode), and the EKF's evidence can tell which. A
// prediction with fewer modes fills the missing ones with C_0 at
// probability 0: a copy of C_0 adds nothing to the convex combination.
inline constexpr int kMaxBaselineModes = 64;  // modes a prediction may have for this
struct BaselineModesConfig {
  bool enabled = false;
  int count = 3;  // alternatives to C_0, 1..kMaxBaselineAlternatives
};

// The names of the extra candidates, in their order (checkpoint
// network.candidates, evaluate's weight columns): follow, sharp_left,
// sharp_right, then baseline_mode_2.. (the rank of the mode by probability).
std::vector<std::string> extra_candidate_names(bool follow, bool sharp_turns, int baseline_alternatives = 0);
inline constexpr int kMotionSummarySize = 5;

enum class FeatureFrame { kHeading, kTranslate };
std::string feature_frame_name(FeatureFrame frame);
// Throws InputError on a name other than "heading" or "translate".
FeatureFrame feature_frame_from_name(const std::string& name);

// A vehicle that stands in the last `steps` history steps (each shorter than
// speed * dt) gets the weights (1, 0, ..., 0): exactly C_0. A softmax never
// gives an exact zero, so without this any weight on a moving EKF candidate
// moves a standing car (diagnosis in docs/fusion.md).
struct StandstillGateConfig {
  bool enabled = true;
  double speed = 0.5;  // m/s, the stationary threshold of method.md section 9
  int steps = 1;       // history steps that must all be slower than `speed` (1: v_now of method.md 9)
  // Training only: false (the format-2 behaviour before this key) leaves gated
  // samples out of every epoch, true trains on them like the paper (their
  // ungated output gets the gradient; inference still gives them C_0).
  // Checkpoints write the key only when true, so older files read as false.
  bool train_on_gated = false;
};

// The nearest neighbour ahead in the agent's lane (feature frame: x > 0,
// |y| <= lane_half_width, heading within max_heading_difference), as
// features: present flag, gap, its speed along our heading, closing speed,
// the constant deceleration that would stop the closing before the gap is
// used up, its own acceleration (and whether it is known). Absent leader:
// flag 0 and every other entry 0, so a missing leader is never a zero gap.
struct LeaderContextConfig {
  bool enabled = true;
  double range = 50.0;                    // m ahead (the samples' neighbour radius)
  double lane_half_width = 1.8;           // m
  double max_heading_difference = 0.785;  // rad
  double min_gap = 0.5;                   // m, floor of the gap in the required deceleration
  double max_required_decel = 10.0;       // m/s^2, clip of the required deceleration
};

// The agent's own lane from the sample's map (centrelines of the lanes
// reachable within `range` ahead): the centreline segment nearest to q_now
// within lane_half_width whose direction is within max_heading_difference of
// the heading. Features: [found, the lane ends ahead (its centreline stops
// more than end_margin short of range: a junction, a stop line), distance to
// that end (0 when it does not end ahead), the lane's heading `lookahead` m
// further along (or at its end) minus ours]. No lane found: all 0.
struct MapContextConfig {
  bool enabled = true;
  double range = 50.0;                    // m, how far ahead the samples' map reaches
  double lane_half_width = 1.8;           // m
  double max_heading_difference = 0.785;  // rad
  double end_margin = 2.0;                // m
  double lookahead = 20.0;                // m
};

inline constexpr int kLeaderContextSize = 7;
inline constexpr int kMapContextSize = 4;

// What a sample carries beyond the history (extended variant only). A null
// context, or one without neighbours, is "no leader": flag 0.
struct AgentContext {
  double length = 0.0;  // the agent's own length, m (0 if unknown)
  std::span<const Neighbor> neighbors;
  std::span<const LaneCenterline> map;
  // The baseline prediction's modes and probabilities (BaselineModesConfig);
  // empty: a single-mode baseline, C_0 alone.
  std::span<const Trajectory> baseline_modes;
  std::span<const double> baseline_probs;
};
inline AgentContext agent_context(const Sample& s) { return AgentContext{s.length, s.neighbors, s.map, {}, {}}; }
// With the baseline prediction's modes (nullptr: none).
inline AgentContext agent_context(const Sample& s, const Prediction* p) {
  AgentContext c = agent_context(s);
  if (p) {
    c.baseline_modes = p->modes;
    c.baseline_probs = p->probs;
  }
  return c;
}

// The leader of LeaderContextConfig's search (the nearest neighbour ahead in
// the lane corridor of the heading frame at `now`): the neighbour, its
// bumper-to-bumper gap and its speed along `heading`. nb == nullptr: none.
struct LeaderMatch {
  const Neighbor* nb = nullptr;
  double gap = 0.0;
  double along = 0.0;
};
LeaderMatch find_leader(const LeaderContextConfig& config, const Point2& now, double heading,
                        const AgentContext* context);

// True when each of the last `steps` history steps is shorter than speed * dt.
bool is_standing(HistoryView history, const StandstillGateConfig& gate, double dt);

// The leader block (kLeaderContextSize numbers, LeaderContextConfig):
// [present, gap, leader speed along our heading, closing speed,
//  required deceleration, leader acceleration, leader acceleration known].
// now/heading/speed: the agent's q_now, x_hat.theta and x_hat.v.
void leader_features(const LeaderContextConfig& config, const Point2& now, double heading, double speed,
                     double dt, const AgentContext* context, std::span<double> out);

// The map block (kMapContextSize numbers, MapContextConfig).
void map_features(const MapContextConfig& config, const Point2& now, double heading, const AgentContext* context,
                  std::span<double> out);

// Where each block of phi starts, for a horizon T and M EKF modes, plus the
// optional context blocks of the extended variant at the end.
struct FeatureLayout {
  int horizon = 6;
  int modes = kNumModes;
  // kLeaderContextSize with leader context + kMapContextSize with map context
  // + 1 + alternatives with the baseline's modes (their probabilities)
  int context = 0;
  // candidates beyond C_0..C_M (follow, sharp left and right, the baseline's
  // alternatives); their C - C_0 end phi
  int extra = 0;

  int trajectory_size() const { return 2 * horizon; }
  int baseline_offset() const { return 0; }
  // C_k - C_0 for k = 1..M starts at delta_offset(k).
  int delta_offset(int k) const { return trajectory_size() * k; }
  int mean_delta_offset() const { return trajectory_size() * (modes + 1); }
  int probs_offset() const { return trajectory_size() * (modes + 2); }
  int onehot_offset() const { return probs_offset() + modes; }
  int summary_offset() const { return onehot_offset() + modes; }
  int context_offset() const { return summary_offset() + kMotionSummarySize; }
  // C - C_0 of the i-th extra candidate (C_{M+1+i}).
  int extra_offset(int i) const { return context_offset() + context + i * trajectory_size(); }
  int length() const { return extra_offset(extra); }
  // The network's outputs: C_0, the M modes and the extra candidates.
  int candidates() const { return modes + 1 + extra; }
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
// candidates C_0..C_M (and the extra candidates C_{M+1}.. when the layout
// has them) in both frames. Fixed capacity, no allocation.
struct FusionInputs {
  CandidateSet ekf;
  FrameTransform frame;
  // With the baseline's modes: p(C_0), then each alternative's (0: absent).
  std::array<double, kMaxBaselineAlternatives + 1> baseline_probs{};
  std::array<Trajectory, kMaxFusionCandidates> world;  // C_0..C_M and extras, world frame
  std::array<Trajectory, kMaxFusionCandidates> local;  // the same in the feature frame
};

// History + baseline -> EKF candidates -> feature frame -> phi (unstandardised).
class FeatureBuilder {
 public:
  FeatureBuilder(const PredictorConfig& predictor, FeatureFrame frame);
  // With the leader and/or map blocks appended, in that order (extended
  // variant; a null config leaves its block out).
  // `follow` adds the follow candidate; its leader is found with `leader`'s
  // search rules (required then, whether or not the leader block is on).
  // `sharp_turns` adds the two sharp-turn candidates after it, and
  // `baseline_modes` the baseline's alternatives (from the context) last.
  FeatureBuilder(const PredictorConfig& predictor, FeatureFrame frame, const LeaderContextConfig* leader,
                 const MapContextConfig* map, const FollowCandidateConfig* follow = nullptr,
                 const LeaderContextConfig* follow_search = nullptr, const SharpTurnConfig* sharp_turns = nullptr,
                 const BaselineModesConfig* baseline_modes = nullptr);

  // history: config.history finite points; baseline: config.horizon points.
  // Throws InputError otherwise. Fills `inputs` and writes phi into
  // `features` (layout().length() numbers). Never allocates.
  void build(HistoryView history, const Trajectory& baseline, FusionInputs& inputs,
             std::span<double> features, const AgentContext* context = nullptr) const;
  // build() in two halves, so that K baseline modes of one agent share one
  // EKF run and one set of extra candidates (K-mode fusion, docs/fusion.md):
  // prepare() validates the history and fills everything but C_0 (EKF,
  // frame, C_1..C_M, the follow candidate, whose leader comes with
  // `context`, and the sharp turns); assemble() puts `baseline` in as C_0,
  // takes the baseline's alternatives to it from `context`, and writes phi,
  // with the context blocks from the same `context`.
  // build() = prepare() + assemble(), the same arithmetic, so the numbers
  // are identical.
  void prepare(HistoryView history, FusionInputs& inputs, const AgentContext* context = nullptr) const;
  void assemble(HistoryView history, const Trajectory& baseline, FusionInputs& inputs,
                std::span<double> features, const AgentContext* context = nullptr) const;

  const FeatureLayout& layout() const { return layout_; }
  const CandidateGenerator& generator() const { return generator_; }
  FeatureFrame frame() const { return frame_; }

 private:
  CandidateGenerator generator_;
  FeatureFrame frame_;
  FeatureLayout layout_;
  bool leader_ = false;
  LeaderContextConfig leader_config_;
  bool map_ = false;
  MapContextConfig map_config_;
  bool follow_ = false;
  FollowCandidateConfig follow_config_;
  LeaderContextConfig follow_search_;
  bool sharp_turns_ = false;
  SharpTurnConfig sharp_turns_config_;
  int alternatives_ = 0;  // BaselineModesConfig::count when on
  // The baseline's alternatives to `baseline` into in.world/in.local and
  // in.baseline_probs (assemble()).
  void add_baseline_alternatives(const Trajectory& baseline, FusionInputs& in, const AgentContext* context) const;
};

// phi from candidates already in the feature frame (C_0..C_M), the mode
// probabilities and the motion summary. Exposed for tests.
void assemble_features(const FeatureLayout& layout,
                       const std::array<Trajectory, kMaxFusionCandidates>& local,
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
