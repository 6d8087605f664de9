#pragma once
// Inputs of the built-in context-aware baseline (`context_net`), in the agent
// frame (origin at the present position, +x along the present heading): the
// target's history, its nearest neighbours, the lane centrelines ahead and
// the ego's planned future -- what Trajectron++'s robot configuration looks
// at, flattened into one fixed-size vector for an MLP.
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
  int max_neighbors = 6;        // nearest first
  double neighbor_radius = 30.0;   // m
  int max_lanes = 4;            // nearest first
  int lane_points = 8;          // each centreline resampled to this many points
  bool use_neighbors = true;    // ablation switches: a block switched off is all zeros
  bool use_map = true;
  bool use_ego = true;

  int neighbor_block() const { return 8; }  // x, y, vx, vy, cos, sin, length, present
  int lane_block() const { return 2 * lane_points + 1; }
  int length() const {
    return 2 * history + 1 + max_neighbors * neighbor_block() + max_lanes * lane_block() + 2 * horizon + 1;
  }
  void validate(const std::string& where) const;
};

// The agent frame of a sample: origin at the last history point, +x along
// the last history step at least min_heading_step long (the sample's own
// heading when the vehicle has not moved).
FrameTransform agent_frame(const Sample& s, double min_heading_step);

// Constant-velocity reference in the agent frame: the last history step
// repeated (zero for a single point). context_net predicts offsets from it.
void cv_reference(const Sample& s, const FrameTransform& frame, int horizon, Trajectory& out);

// Writes config.length() numbers into `out` (unstandardised).
void encode_context(const Sample& s, const ContextEncoderConfig& config, const FrameTransform& frame,
                    std::span<double> out);

nlohmann::ordered_json context_encoder_config_to_json(const ContextEncoderConfig& c);

}  // namespace trajfuse
