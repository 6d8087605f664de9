#include "predictor/context_encoder.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "predictor/errors.hpp"
#include "predictor/math.hpp"

namespace trajfuse {

void ContextEncoderConfig::validate(const std::string& where) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key '" + key + "' " + what);
  };
  if (history < 2 || history > kMaxSteps) bad("encoder.history", "must be between 2 and 32");
  if (horizon < 1 || horizon > kMaxSteps) bad("encoder.horizon", "must be between 1 and 32");
  if (!(dt > 0)) bad("encoder.dt", "must be positive");
  if (max_neighbors < 0 || max_neighbors > 64) bad("encoder.max_neighbors", "must be between 0 and 64");
  if (!(neighbor_radius > 0)) bad("encoder.neighbor_radius", "must be positive");
  if (max_lanes < 0 || max_lanes > 32) bad("encoder.max_lanes", "must be between 0 and 32");
  if (lane_points < 2 || lane_points > 64) bad("encoder.lane_points", "must be between 2 and 64");
  if (!(rest_speed >= 0)) bad("encoder.rest_speed", "must be >= 0");
  if (!(corridor_half_width > 0)) bad("encoder.corridor_half_width", "must be positive");
  if (!(side_lane_width > 0)) bad("encoder.side_lane_width", "must be positive");
  if (!(interaction_range > 0)) bad("encoder.interaction_range", "must be positive");
  if (!(max_heading_difference >= 0 && max_heading_difference <= kPi)) {
    bad("encoder.max_heading_difference", "must be between 0 and pi");
  }
  if (!(min_gap > 0)) bad("encoder.min_gap", "must be positive");
  if (!(max_closing_rate > 0)) bad("encoder.max_closing_rate", "must be positive");
}

FrameTransform agent_frame(const Sample& s, double min_heading_step) {
  FrameTransform f;
  f.origin = s.history.back();
  double heading = s.heading;
  for (std::size_t i = s.history.size(); i-- > 1;) {
    const Point2 d = s.history[i] - s.history[i - 1];
    if (d.norm() >= min_heading_step) {
      heading = std::atan2(d.y(), d.x());
      break;
    }
  }
  f.cos_theta = std::cos(heading);
  f.sin_theta = std::sin(heading);
  return f;
}

bool at_rest(const Sample& s, const ContextEncoderConfig& c) {
  const std::size_t n = s.history.size();
  const double speed = n >= 2 ? (s.history[n - 1] - s.history[n - 2]).norm() / c.dt : 0.0;
  return speed < c.rest_speed;
}

void cv_reference(const Sample& s, const FrameTransform& frame, int horizon, Trajectory& out) {
  out.resize(horizon, 2);
  const std::size_t n = s.history.size();
  const Point2 step = n >= 2 ? Point2(frame.to_local(s.history[n - 1]) - frame.to_local(s.history[n - 2]))
                             : Point2::Zero();
  for (int t = 0; t < horizon; ++t) out.row(t) = (step * (t + 1)).transpose();
}

namespace {

// Rotates a world vector into the agent frame.
Point2 rotate(const FrameTransform& f, const Point2& v) {
  return {f.cos_theta * v.x() + f.sin_theta * v.y(), -f.sin_theta * v.x() + f.cos_theta * v.y()};
}

// `count` points evenly spaced in arc length along a polyline.
void resample(const std::vector<Point2>& pts, int count, std::span<Point2> out) {
  std::vector<double> cum(pts.size(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i) cum[i] = cum[i - 1] + (pts[i] - pts[i - 1]).norm();
  const double total = cum.back();
  std::size_t seg = 1;
  for (int k = 0; k < count; ++k) {
    const double s = total * k / (count - 1);
    while (seg + 1 < pts.size() && cum[seg] < s) ++seg;
    if (pts.size() == 1 || total <= 0) {
      out[k] = pts.front();
      continue;
    }
    const double len = cum[seg] - cum[seg - 1];
    const double u = len > 0 ? std::clamp((s - cum[seg - 1]) / len, 0.0, 1.0) : 0.0;
    out[k] = pts[seg - 1] + (pts[seg] - pts[seg - 1]) * u;
  }
}

// Speed along the neighbour's own last step, and its change over the step
// before (its acceleration); from the reported speed when it has one point.
void neighbor_motion(const Neighbor& nb, double dt, double& speed, double& accel) {
  const std::size_t m = nb.history.size();
  speed = m >= 2 ? (nb.history[m - 1] - nb.history[m - 2]).norm() / dt : nb.speed;
  accel = m >= 3 ? (speed - (nb.history[m - 2] - nb.history[m - 3]).norm() / dt) / dt : 0.0;
}

}  // namespace

void encode_interactions(const Sample& s, const ContextEncoderConfig& c, const FrameTransform& frame,
                         double target_speed, std::span<double> out) {
  std::fill(out.begin(), out.end(), 0.0);
  struct Slot {
    const Neighbor* nb = nullptr;
    double x = 0.0, y = 0.0, vx = 0.0;
  };
  std::array<Slot, ContextEncoderConfig::kInteractionSlots> slots;  // leader, follower, ahead-left, ahead-right
  const double cos_max = std::cos(c.max_heading_difference);
  for (const auto& nb : s.neighbors) {
    if (nb.history.empty()) continue;
    const Point2 p = frame.to_local(nb.history.back());
    if (std::abs(p.x()) > c.interaction_range) continue;
    // Same way: the neighbour's heading within max_heading_difference of the frame's.
    const Point2 dir = rotate(frame, Point2(std::cos(nb.heading), std::sin(nb.heading)));
    if (dir.x() < cos_max) continue;
    int slot = -1;
    if (std::abs(p.y()) <= c.corridor_half_width) {
      slot = p.x() > 0 ? 0 : 1;
    } else if (p.x() >= 0 && std::abs(p.y()) <= c.corridor_half_width + c.side_lane_width) {
      slot = p.y() > 0 ? 2 : 3;
    }
    if (slot < 0) continue;
    Slot& sl = slots[static_cast<std::size_t>(slot)];
    // Nearest along the heading; ties by id so the choice is deterministic.
    if (sl.nb == nullptr || std::abs(p.x()) < std::abs(sl.x) ||
        (std::abs(p.x()) == std::abs(sl.x) && nb.id < sl.nb->id)) {
      double v = 0, a = 0;
      neighbor_motion(nb, c.dt, v, a);
      sl = Slot{&nb, p.x(), p.y(), dir.x() * v};
    }
  }
  const double length = s.length > 0 ? s.length : 0.0;
  for (std::size_t k = 0; k < slots.size(); ++k) {
    const Slot& sl = slots[k];
    if (sl.nb == nullptr) continue;  // absent: all zeros, presence 0
    double v = 0, a = 0;
    neighbor_motion(*sl.nb, c.dt, v, a);
    // Bumper-to-bumper gap along the heading (negative when they overlap).
    const double gap = std::abs(sl.x) - 0.5 * (length + std::max(sl.nb->length, 0.0));
    const double rel_speed = sl.vx - target_speed;  // > 0: the neighbour pulls ahead
    // Rate at which the gap closes, relative to the gap (an inverse time to collision).
    const double closing = (sl.x >= 0 ? -rel_speed : rel_speed) / std::max(gap, c.min_gap);
    double* o = out.data() + k * static_cast<std::size_t>(c.interaction_block());
    o[0] = 1.0;
    o[1] = gap;
    o[2] = sl.y;
    o[3] = rel_speed;
    o[4] = a;
    o[5] = clip(closing, -c.max_closing_rate, c.max_closing_rate);
  }
}

void encode_context(const Sample& s, const ContextEncoderConfig& c, const FrameTransform& frame,
                    std::span<double> out) {
  std::fill(out.begin(), out.end(), 0.0);
  std::size_t o = 0;
  // History: the last c.history points, oldest first; shorter histories are
  // padded at the front with their oldest point.
  const int n = static_cast<int>(s.history.size());
  for (int i = 0; i < c.history; ++i) {
    const int src = std::max(0, n - c.history + i);
    const Point2 p = frame.to_local(s.history[src]);
    out[o++] = p.x();
    out[o++] = p.y();
  }
  const double speed = n >= 2 ? (s.history[n - 1] - s.history[n - 2]).norm() / c.dt : 0.0;
  out[o++] = speed;
  out[o++] = n >= 3 ? (speed - (s.history[n - 2] - s.history[n - 3]).norm() / c.dt) / c.dt : 0.0;
  // The standstill cue: a parked or queued car stays (session 1: the network
  // drifted 0.44 m where constant velocity is 0.03 m off).
  out[o++] = at_rest(s, c) ? 1.0 : 0.0;

  // Neighbours within the radius, nearest first (ties by id for determinism).
  const std::size_t nb_start = static_cast<std::size_t>(c.neighbors_offset());
  if (c.use_neighbors && c.max_neighbors > 0) {
    std::vector<std::pair<double, const Neighbor*>> near;
    for (const auto& nb : s.neighbors) {
      if (nb.history.empty()) continue;
      const double d = (nb.history.back() - frame.origin).norm();
      if (d <= c.neighbor_radius) near.emplace_back(d, &nb);
    }
    std::sort(near.begin(), near.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first < b.first : a.second->id < b.second->id;
    });
    for (int k = 0; k < c.max_neighbors && k < static_cast<int>(near.size()); ++k) {
      const Neighbor& nb = *near[k].second;
      const Point2 p = frame.to_local(nb.history.back());
      const std::size_t m = nb.history.size();
      const Point2 v_world = m >= 2 ? Point2((nb.history[m - 1] - nb.history[m - 2]) / c.dt)
                                    : Point2(std::cos(nb.heading), std::sin(nb.heading)) * nb.speed;
      const Point2 v = rotate(frame, v_world);
      const Point2 dir = rotate(frame, Point2(std::cos(nb.heading), std::sin(nb.heading)));
      std::size_t b = nb_start + static_cast<std::size_t>(k * c.neighbor_block());
      for (double x : {p.x(), p.y(), v.x(), v.y(), dir.x(), dir.y(), nb.length, 1.0}) out[b++] = x;
    }
  }
  if (c.use_neighbors && c.use_interactions) {
    encode_interactions(s, c, frame, speed, out.subspan(static_cast<std::size_t>(c.interactions_offset()),
                                                        static_cast<std::size_t>(ContextEncoderConfig::kInteractionSlots *
                                                                                 c.interaction_block())));
  }

  // Lanes ahead, nearest first by their closest point.
  const std::size_t lane_start = static_cast<std::size_t>(c.lanes_offset());
  if (c.use_map && c.max_lanes > 0) {
    std::vector<std::pair<double, const LaneCenterline*>> lanes;
    for (const auto& lane : s.map) {
      if (lane.points.empty()) continue;
      double best = INFINITY;
      for (const auto& p : lane.points) best = std::min(best, (p - frame.origin).norm());
      lanes.emplace_back(best, &lane);
    }
    std::sort(lanes.begin(), lanes.end(), [](const auto& a, const auto& b) {
      return a.first != b.first ? a.first < b.first : a.second->lane < b.second->lane;
    });
    std::vector<Point2> pts(static_cast<std::size_t>(c.lane_points));
    for (int k = 0; k < c.max_lanes && k < static_cast<int>(lanes.size()); ++k) {
      resample(lanes[k].second->points, c.lane_points, pts);
      std::size_t b = lane_start + static_cast<std::size_t>(k * c.lane_block());
      for (const auto& p : pts) {
        const Point2 q = frame.to_local(p);
        out[b++] = q.x();
        out[b++] = q.y();
      }
      out[b] = 1.0;
    }
  }
  o = static_cast<std::size_t>(c.ego_offset());

  // The ego's planned future.
  if (c.use_ego && s.ego_future && !s.ego_future->empty()) {
    const auto& ego = *s.ego_future;
    for (int t = 0; t < c.horizon; ++t) {
      const Point2 p = frame.to_local(ego[std::min<std::size_t>(t, ego.size() - 1)]);
      out[o + 2 * t] = p.x();
      out[o + 2 * t + 1] = p.y();
    }
    out[o + 2 * c.horizon] = 1.0;
  }
}

nlohmann::ordered_json context_encoder_config_to_json(const ContextEncoderConfig& c) {
  nlohmann::ordered_json j;
  j["history"] = c.history;
  j["horizon"] = c.horizon;
  j["dt"] = c.dt;
  j["min_heading_step"] = c.min_heading_step;
  j["rest_speed"] = c.rest_speed;
  j["max_neighbors"] = c.max_neighbors;
  j["neighbor_radius"] = c.neighbor_radius;
  j["corridor_half_width"] = c.corridor_half_width;
  j["side_lane_width"] = c.side_lane_width;
  j["interaction_range"] = c.interaction_range;
  j["max_heading_difference"] = c.max_heading_difference;
  j["min_gap"] = c.min_gap;
  j["max_closing_rate"] = c.max_closing_rate;
  j["max_lanes"] = c.max_lanes;
  j["lane_points"] = c.lane_points;
  j["use_neighbors"] = c.use_neighbors;
  j["use_interactions"] = c.use_interactions;
  j["use_map"] = c.use_map;
  j["use_ego"] = c.use_ego;
  return j;
}

}  // namespace trajfuse
