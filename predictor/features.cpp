#include "predictor/features.hpp"

#include <algorithm>
#include <cmath>

#include "predictor/errors.hpp"
#include "predictor/math.hpp"

namespace trajfuse {

std::string feature_frame_name(FeatureFrame frame) {
  return frame == FeatureFrame::kHeading ? "heading" : "translate";
}

FeatureFrame feature_frame_from_name(const std::string& name) {
  if (name == "heading") return FeatureFrame::kHeading;
  if (name == "translate") return FeatureFrame::kTranslate;
  throw InputError("unknown feature frame '" + name + "' (expected heading or translate)");
}

FrameTransform make_feature_frame(FeatureFrame frame, const Point2& now, double heading) {
  FrameTransform t;
  t.origin = now;
  if (frame == FeatureFrame::kHeading) {
    t.cos_theta = std::cos(heading);
    t.sin_theta = std::sin(heading);
  }
  return t;
}

FeatureBuilder::FeatureBuilder(const PredictorConfig& predictor, FeatureFrame frame)
    : generator_(predictor), frame_(frame) {
  layout_.horizon = predictor.horizon;
  layout_.modes = kNumModes;
}

FeatureBuilder::FeatureBuilder(const PredictorConfig& predictor, FeatureFrame frame,
                               const LeaderContextConfig* leader, const MapContextConfig* map,
                               const FollowCandidateConfig* follow, const LeaderContextConfig* follow_search,
                               const SharpTurnConfig* sharp_turns, const BaselineModesConfig* baseline_modes)
    : FeatureBuilder(predictor, frame) {
  if (leader) {
    leader_ = true;
    leader_config_ = *leader;
    layout_.context += kLeaderContextSize;
  }
  if (map) {
    map_ = true;
    map_config_ = *map;
    layout_.context += kMapContextSize;
  }
  if (follow) {
    if (!follow_search) throw InputError("the follow candidate needs the leader search rules");
    follow_ = true;
    follow_config_ = *follow;
    follow_search_ = *follow_search;
    layout_.extra += 1;
  }
  if (sharp_turns) {
    sharp_turns_ = true;
    sharp_turns_config_ = *sharp_turns;
    layout_.extra += 2;
  }
  if (baseline_modes) {
    if (baseline_modes->count < 1 || baseline_modes->count > kMaxBaselineAlternatives) {
      throw InputError("the baseline's alternatives must number 1 to " + std::to_string(kMaxBaselineAlternatives));
    }
    alternatives_ = baseline_modes->count;
    layout_.context += 1 + alternatives_;
    layout_.extra += alternatives_;
  }
}

std::vector<std::string> extra_candidate_names(bool follow, bool sharp_turns, int baseline_alternatives) {
  std::vector<std::string> names;
  if (follow) names.emplace_back("follow");
  if (sharp_turns) {
    names.emplace_back("sharp_left");
    names.emplace_back("sharp_right");
  }
  for (int i = 0; i < baseline_alternatives; ++i) names.push_back("baseline_mode_" + std::to_string(i + 2));
  return names;
}

void map_features(const MapContextConfig& c, const Point2& now, double heading, const AgentContext* context,
                  std::span<double> out) {
  std::fill(out.begin(), out.end(), 0.0);
  if (!context) return;
  const LaneCenterline* lane = nullptr;
  std::size_t seg = 0;
  double along_seg = 0.0, best = 0.0;
  for (const LaneCenterline& l : context->map) {
    for (std::size_t j = 0; j + 1 < l.points.size(); ++j) {
      const Point2 d = l.points[j + 1] - l.points[j];
      const double len2 = d.squaredNorm();
      if (!(len2 > 0.0)) continue;
      if (std::abs(wrap_angle(std::atan2(d.y(), d.x()) - heading)) > c.max_heading_difference) continue;
      const double t = std::clamp((now - l.points[j]).dot(d) / len2, 0.0, 1.0);
      const double dist = (now - (l.points[j] + t * d)).norm();
      if (dist <= c.lane_half_width && (!lane || dist < best)) {
        lane = &l;
        seg = j;
        along_seg = t;
        best = dist;
      }
    }
  }
  if (!lane) return;
  const auto& p = lane->points;
  // Walk from the projection to the end, noting the heading at `lookahead`.
  double walked = 0.0;
  double ahead_heading = 0.0;
  bool heading_set = false;
  for (std::size_t j = seg; j + 1 < p.size(); ++j) {
    const Point2 d = p[j + 1] - p[j];
    const double len = d.norm() * (j == seg ? 1.0 - along_seg : 1.0);
    if (!heading_set && walked + len >= c.lookahead && d.squaredNorm() > 0.0) {
      ahead_heading = std::atan2(d.y(), d.x());
      heading_set = true;
    }
    walked += len;
  }
  if (!heading_set) {  // the lane ends before `lookahead`: its last segment
    for (std::size_t j = p.size() - 1; j > seg; --j) {
      const Point2 d = p[j] - p[j - 1];
      if (d.squaredNorm() > 0.0) {
        ahead_heading = std::atan2(d.y(), d.x());
        break;
      }
    }
  }
  const bool ends = walked < c.range - c.end_margin;
  out[0] = 1.0;
  out[1] = ends ? 1.0 : 0.0;
  out[2] = ends ? walked : 0.0;
  out[3] = wrap_angle(ahead_heading - heading);
}

bool is_standing(HistoryView history, const StandstillGateConfig& gate, double dt) {
  const auto n = static_cast<int>(history.size());
  if (n < gate.steps + 1) return false;
  for (int i = n - gate.steps; i < n; ++i) {
    if (!((history[i] - history[i - 1]).norm() < gate.speed * dt)) return false;
  }
  return true;
}

LeaderMatch find_leader(const LeaderContextConfig& c, const Point2& now, double heading,
                        const AgentContext* context) {
  LeaderMatch m;
  if (!context) return m;
  // The lane corridor is judged in the heading frame whatever feature_frame is.
  const FrameTransform frame = make_feature_frame(FeatureFrame::kHeading, now, heading);
  double best_x = 0.0;
  for (const Neighbor& nb : context->neighbors) {
    if (nb.history.empty()) continue;
    const Point2 p = frame.to_local(nb.history.back());
    if (!(p.x() > 0.0 && p.x() <= c.range && std::abs(p.y()) <= c.lane_half_width)) continue;
    if (std::abs(wrap_angle(nb.heading - heading)) > c.max_heading_difference) continue;
    if (!m.nb || p.x() < best_x) {
      m.nb = &nb;
      best_x = p.x();
    }
  }
  if (!m.nb) return m;
  m.gap = best_x - 0.5 * (context->length + m.nb->length);
  m.along = m.nb->speed * std::cos(wrap_angle(m.nb->heading - heading));
  return m;
}

void leader_features(const LeaderContextConfig& c, const Point2& now, double heading, double speed, double dt,
                     const AgentContext* context, std::span<double> out) {
  std::fill(out.begin(), out.end(), 0.0);
  const LeaderMatch m = find_leader(c, now, heading, context);
  if (!m.nb) return;
  const double gap = m.gap;
  const double along = m.along;
  const double closing = speed - along;
  // Constant deceleration that cancels the closing speed within the gap.
  const double required =
      closing > 0.0 ? std::min(closing * closing / (2.0 * std::max(gap, c.min_gap)), c.max_required_decel) : 0.0;
  out[0] = 1.0;
  out[1] = gap;
  out[2] = along;
  out[3] = closing;
  out[4] = required;
  const auto& h = m.nb->history;
  const std::size_t n = h.size();
  if (n >= 4) {
    // Speed of the last step minus that two steps earlier, over 2 dt.
    const double v_last = (h[n - 1] - h[n - 2]).norm() / dt;
    const double v_before = (h[n - 3] - h[n - 4]).norm() / dt;
    out[5] = (v_last - v_before) / (2.0 * dt);
    out[6] = 1.0;
  }
}

namespace {
// One trajectory into the feature frame, point by point.
void to_local(const FrameTransform& frame, const Trajectory& world, int horizon, Trajectory& local) {
  local.resize(horizon, 2);
  for (int t = 0; t < horizon; ++t) local.row(t) = frame.to_local(world.row(t).transpose()).transpose();
}
}  // namespace

void FeatureBuilder::build(HistoryView history, const Trajectory& baseline, FusionInputs& in,
                           std::span<double> features, const AgentContext* context) const {
  prepare(history, in, context);
  assemble(history, baseline, in, features, context);
}

void FeatureBuilder::prepare(HistoryView history, FusionInputs& in, const AgentContext* context) const {
  validate_history(history, generator_.config().history);
  generator_.generate(history, in.ekf);
  // Section 6: origin q_now, +x along x_hat.theta.
  in.frame = make_feature_frame(frame_, history.back(), in.ekf.state[UnicycleModel::THETA]);
  const int horizon = layout_.horizon;
  for (int k = 0; k < kNumModes; ++k) in.world[k + 1] = in.ekf.candidates[k];
  for (int k = 1; k < kNumFusionCandidates; ++k) to_local(in.frame, in.world[k], horizon, in.local[k]);
  if (follow_) {
    // C_{M+1}: behind the leader the IDM's speed; no leader: the CV candidate.
    const int k = kNumFusionCandidates;
    const LeaderMatch m = find_leader(follow_search_, history.back(), in.ekf.state[UnicycleModel::THETA], context);
    if (m.nb) {
      follow_candidate(follow_config_, in.ekf.state, FollowLeader{m.gap, m.along}, generator_.config().dt, horizon,
                       in.world[k]);
    } else {
      in.world[k] = in.world[1];
    }
    to_local(in.frame, in.world[k], horizon, in.local[k]);
  }
  if (sharp_turns_) {
    // After the follow candidate when there is one. They need no C_0 and no
    // context.
    const int first = kNumFusionCandidates + (follow_ ? 1 : 0);
    const SharpTurnConfig& c = sharp_turns_config_;
    const double omega_rep = in.ekf.omega_rep;
    const UnicycleModel::Control left(c.accel, std::max(omega_rep, c.yaw_rate));
    const UnicycleModel::Control right(c.accel, std::min(omega_rep, -c.yaw_rate));
    generator_.rollout(in.ekf.state, left, in.world[first]);
    generator_.rollout(in.ekf.state, right, in.world[first + 1]);
    for (int k = first; k < first + 2; ++k) to_local(in.frame, in.world[k], horizon, in.local[k]);
  }
}

void FeatureBuilder::assemble(HistoryView history, const Trajectory& baseline, FusionInputs& in,
                              std::span<double> features, const AgentContext* context) const {
  const int horizon = layout_.horizon;
  if (baseline.rows() != horizon) {
    throw InputError("baseline has " + std::to_string(baseline.rows()) + " points, expected " +
                     std::to_string(horizon));
  }
  in.world[0] = baseline;
  to_local(in.frame, in.world[0], horizon, in.local[0]);
  if (alternatives_ > 0) add_baseline_alternatives(baseline, in, context);
  assemble_features(layout_, in.local, in.ekf.mode_probs, in.ekf.motion_summary, features);
  auto offset = static_cast<std::size_t>(layout_.context_offset());
  if (leader_) {
    leader_features(leader_config_, history.back(), in.ekf.state[UnicycleModel::THETA],
                    in.ekf.state[UnicycleModel::V], generator_.config().dt, context,
                    features.subspan(offset, kLeaderContextSize));
    offset += kLeaderContextSize;
  }
  if (map_) {
    map_features(map_config_, history.back(), in.ekf.state[UnicycleModel::THETA], context,
                 features.subspan(offset, kMapContextSize));
    offset += kMapContextSize;
  }
  if (alternatives_ > 0) {
    for (int i = 0; i <= alternatives_; ++i) features[offset + i] = in.baseline_probs[i];
  }
  // C - C_0 of every extra candidate ends phi.
  const double* c0 = in.local[0].data();
  for (int i = 0; i < layout_.extra; ++i) {
    const double* ck = in.local[kNumFusionCandidates + i].data();
    const auto base = static_cast<std::size_t>(layout_.extra_offset(i));
    for (int j = 0; j < layout_.trajectory_size(); ++j) features[base + j] = ck[j] - c0[j];
  }
}

void FeatureBuilder::add_baseline_alternatives(const Trajectory& baseline, FusionInputs& in,
                                               const AgentContext* context) const {
  const int horizon = layout_.horizon;
  const int first = layout_.candidates() - alternatives_;
  in.baseline_probs.fill(0.0);
  std::span<const Trajectory> modes;
  std::span<const double> probs;
  if (context) {
    modes = context->baseline_modes;
    probs = context->baseline_probs;
  }
  if (modes.size() != probs.size()) {
    throw InputError("baseline has " + std::to_string(modes.size()) + " modes and " + std::to_string(probs.size()) +
                     " probabilities");
  }
  // A single-mode baseline (or none given): C_0 is all it predicts.
  if (modes.empty()) in.baseline_probs[0] = 1.0;
  // Modes by decreasing probability, first on ties (Prediction::most_probable's rule).
  std::array<int, kMaxBaselineModes> order{};
  if (modes.size() > order.size()) {
    throw InputError("baseline has " + std::to_string(modes.size()) + " modes, at most " +
                     std::to_string(order.size()) + " can be fused");
  }
  const int n = static_cast<int>(modes.size());
  // Insertion sort: stable, and unlike std::stable_sort it never allocates
  // (fusion is allocation-free after construction).
  for (int k = 0; k < n; ++k) {
    int j = k;
    for (; j > 0 && probs[order[j - 1]] < probs[k]; --j) order[j] = order[j - 1];
    order[j] = k;
  }
  // C_0 is the first mode equal to it (by value: K-mode fusion passes each
  // mode in turn, top-1 fusion the most probable); the others, in order, are
  // its alternatives.
  bool c0_found = false;
  int next = 0;
  for (int r = 0; r < n; ++r) {
    const Trajectory& m = modes[order[r]];
    if (m.rows() != horizon || !m.allFinite()) {
      throw InputError("baseline mode " + std::to_string(order[r]) + " has " + std::to_string(m.rows()) +
                       " points" + (m.allFinite() ? "" : " with non-finite values") + ", expected " +
                       std::to_string(horizon) + " finite points");
    }
    if (!c0_found && m == baseline) {
      c0_found = true;
      in.baseline_probs[0] = probs[order[r]];
      continue;
    }
    if (next < alternatives_) {
      in.world[first + next] = m;
      to_local(in.frame, m, horizon, in.local[first + next]);
      in.baseline_probs[1 + next] = probs[order[r]];
      ++next;
    }
  }
  // Missing alternatives: C_0 itself at probability 0.
  for (; next < alternatives_; ++next) {
    in.world[first + next] = baseline;
    in.local[first + next] = in.local[0];
  }
}

void assemble_features(const FeatureLayout& layout,
                       const std::array<Trajectory, kMaxFusionCandidates>& local,
                       const std::array<double, kNumModes>& mode_probs,
                       const std::array<double, kMotionSummarySize>& motion_summary,
                       std::span<double> phi) {
  const int n = layout.trajectory_size();
  const double* c0 = local[0].data();  // row-major: x_1, y_1, ..., x_T, y_T
  for (int j = 0; j < n; ++j) phi[layout.baseline_offset() + j] = c0[j];
  for (int k = 1; k <= layout.modes; ++k) {
    const double* ck = local[k].data();
    for (int j = 0; j < n; ++j) phi[layout.delta_offset(k) + j] = ck[j] - c0[j];
  }
  // C_bar = sum_k pi_k C_k over the EKF modes, then minus C_0.
  for (int j = 0; j < n; ++j) {
    double bar = 0.0;
    for (int k = 1; k <= layout.modes; ++k) bar += mode_probs[k - 1] * local[k].data()[j];
    phi[layout.mean_delta_offset() + j] = bar - c0[j];
  }
  int best = 0;  // argmax pi, first on ties
  for (int k = 0; k < layout.modes; ++k) {
    phi[layout.probs_offset() + k] = mode_probs[k];
    if (mode_probs[k] > mode_probs[best]) best = k;
  }
  for (int k = 0; k < layout.modes; ++k) phi[layout.onehot_offset() + k] = k == best ? 1.0 : 0.0;
  for (int i = 0; i < kMotionSummarySize; ++i) phi[layout.summary_offset() + i] = motion_summary[i];
}

FeatureStats FeatureStats::compute(const Eigen::MatrixXd& features, double std_floor) {
  if (features.cols() < 1) throw InputError("feature statistics need at least one training sample");
  FeatureStats s;
  const Eigen::Index rows = features.rows(), cols = features.cols();
  s.mean.assign(rows, 0.0);
  s.std.assign(rows, 0.0);
  for (Eigen::Index r = 0; r < rows; ++r) {
    double sum = 0.0;
    for (Eigen::Index c = 0; c < cols; ++c) sum += features(r, c);
    const double mean = sum / static_cast<double>(cols);
    double sq = 0.0;
    for (Eigen::Index c = 0; c < cols; ++c) sq += (features(r, c) - mean) * (features(r, c) - mean);
    s.mean[r] = mean;
    s.std[r] = std::max(std::sqrt(sq / static_cast<double>(cols)), std_floor);
  }
  return s;
}

void FeatureStats::standardize(std::span<double> x) const {
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = (x[i] - mean[i]) / std[i];
}

}  // namespace trajfuse
