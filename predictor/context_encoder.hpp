#pragma once
// Inputs of the built-in context-aware baseline (`context_net`), in the agent
// frame (origin at the present position, +x along the present heading): the
// target's history, its nearest neighbours, the vehicles that bound its next
// seconds (leader, follower, ahead-left, ahead-right: gaps, closing speeds,
// their accelerations), the lane centrelines ahead and the ego's planned
// future, flattened into one fixed-size vector for an MLP.
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "predictor/features.hpp"
#include "predictor/sample.hpp"

namespace trajfuse {

struct ContextEncoderConfig {
  int history = 8;              // points of the target's history used
  int horizon = 6;              // points predicted
  double dt = 0.5;              // s
  double min_heading_step = 0.10;  // m; the heading is that of the last step at least this long
  double rest_speed = 0.5;      // m/s; the target is "at rest" below this present speed
  int max_neighbors = 0;        // nearest first; 0: the interaction slots alone (docs/baselines.md)
  double neighbor_radius = 30.0;   // m
  // The interaction slots (issue #5): leader and follower in the target's own
  // corridor, the nearest vehicles ahead-left and ahead-right, each among
  // neighbours driving the same way (heading within max_heading_difference).
  double corridor_half_width = 1.6;  // m, |lateral| of the own corridor
  double side_lane_width = 3.2;      // m, beyond the corridor on each side
  double interaction_range = 50.0;   // m, longitudinal reach of the slots
  double max_heading_difference = 0.8;  // rad
  double min_gap = 1.0;              // m, floor of the gap in the closing rate
  double max_closing_rate = 2.0;     // 1/s, |closing speed / gap| is clipped to this
  int max_lanes = 4;            // nearest first
  int lane_points = 8;          // each centreline resampled to this many points
  bool use_neighbors = true;    // ablation switches: a block switched off is all zeros
  bool use_interactions = true; // (use_neighbors = false switches the interaction slots off too)
  bool use_map = true;
  bool use_ego = true;

  // Target: 2 x history positions, speed, acceleration, at-rest flag.
  int target_block() const { return 2 * history + 3; }
  int neighbor_block() const { return 8; }  // x, y, vx, vy, cos, sin, length, present
  static constexpr int kInteractionSlots = 4;  // leader, follower, ahead-left, ahead-right
  // present, gap, lateral offset, relative speed, neighbour acceleration, closing rate
  int interaction_block() const { return 6; }
  int lane_block() const { return 2 * lane_points + 1; }
  int neighbors_offset() const { return target_block(); }
  int interactions_offset() const { return neighbors_offset() + max_neighbors * neighbor_block(); }
  int lanes_offset() const { return interactions_offset() + kInteractionSlots * interaction_block(); }
  int ego_offset() const { return lanes_offset() + max_lanes * lane_block(); }
  int length() const { return ego_offset() + 2 * horizon + 1; }
  void validate(const std::string& where) const;
};

// The agent frame of a sample: origin at the last history point, +x along
// the last history step at least min_heading_step long (the sample's own
// heading when the vehicle has not moved).
FrameTransform agent_frame(const Sample& s, double min_heading_step);

// The present speed |q_now - q_prev| / dt (0 for a single point) is below
// config.rest_speed: the encoder's at-rest flag and context_net's rest gate.
bool at_rest(const Sample& s, const ContextEncoderConfig& config);

// Constant-velocity reference in the agent frame: the last history step
// repeated (zero for a single point). context_net predicts offsets from it.
void cv_reference(const Sample& s, const FrameTransform& frame, int horizon, Trajectory& out);

// Writes config.length() numbers into `out` (unstandardised). Layout (the
// offsets above): target | nearest neighbours | interaction slots | lanes | ego.
void encode_context(const Sample& s, const ContextEncoderConfig& config, const FrameTransform& frame,
                    std::span<double> out);

// The interaction slots alone (kInteractionSlots x interaction_block()
// numbers; encode_context writes them at interactions_offset()). An absent
// slot is all zeros, its presence flag included. target_speed: m/s, present.
void encode_interactions(const Sample& s, const ContextEncoderConfig& config, const FrameTransform& frame,
                         double target_speed, std::span<double> out);

nlohmann::ordered_json context_encoder_config_to_json(const ContextEncoderConfig& c);

}  // namespace trajfuse
