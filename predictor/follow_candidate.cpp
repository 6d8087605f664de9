#include "predictor/follow_candidate.hpp"

#include <algorithm>
#include <cmath>

namespace trajfuse {

void follow_candidate(const FollowCandidateConfig& c, const UnicycleModel::State& state, const FollowLeader& leader,
                      double dt, int horizon, Trajectory& out) {
  out.resize(horizon, 2);
  const double cos_t = std::cos(state[UnicycleModel::THETA]), sin_t = std::sin(state[UnicycleModel::THETA]);
  const double v_now = state[UnicycleModel::V];
  // The leader keeps its speed (never backwards); the gap is floored so that
  // the interaction term stays finite when the IDM overshoots.
  const double v_lead = std::max(leader.speed, 0.0);
  const double v0 = std::max({v_now, v_lead, c.min_desired_speed});
  const double h = dt / c.substeps;
  const double root_ab = 2.0 * std::sqrt(c.accel * c.decel);
  double travelled = 0.0, v = v_now, lead = leader.gap;
  for (int k = 0; k < horizon; ++k) {
    for (int i = 0; i < c.substeps; ++i) {
      const double gap = std::max(lead - travelled, 0.1);
      const double wanted = c.min_gap + std::max(0.0, v * c.time_headway + v * (v - v_lead) / root_ab);
      const double ratio = v / v0;
      double a = c.accel * (1.0 - ratio * ratio * ratio * ratio - (wanted / gap) * (wanted / gap));
      a = std::max(a, -c.max_decel);
      const double v_next = std::max(v + a * h, 0.0);
      travelled += 0.5 * (v + v_next) * h;
      v = v_next;
      lead += v_lead * h;
    }
    out(k, 0) = state[UnicycleModel::X] + travelled * cos_t;
    out(k, 1) = state[UnicycleModel::Y] + travelled * sin_t;
  }
}

}  // namespace trajfuse
