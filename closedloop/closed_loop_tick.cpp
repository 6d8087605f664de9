#include "closedloop/closed_loop_tick.hpp"

#include <algorithm>
#include <map>

#include "predictor/errors.hpp"

namespace trajfuse::sim {

void gather_live_samples(TickWorld& world, const TrackSet& tracks, const std::vector<NearAgent>& near,
                         const WindowConfig& config, const WindowContext& context) {
  std::vector<std::string> agents;
  std::map<std::string, std::string> vehicle_of;
  for (const NearAgent& a : near) {
    agents.push_back(a.agent);
    vehicle_of.emplace(a.agent, a.vehicle);
  }
  world.samples = build_live_samples(tracks, world.t_ms, agents, config, context);
  world.agent_ids.clear();
  for (const Sample& s : world.samples) {
    const auto it = vehicle_of.find(s.agent);
    if (it == vehicle_of.end()) throw RuntimeFailure("a live sample of agent '" + s.agent + "' that was not asked for");
    world.agent_ids.push_back(it->second);
  }
}

OnlinePrediction::Source history_source(int points, int history) {
  if (points >= history) return OnlinePrediction::Source::full;
  if (points >= 3) return OnlinePrediction::Source::ekf_short;
  if (points == 2) return OnlinePrediction::Source::cv_short;
  return OnlinePrediction::Source::standstill;
}

OnlinePrediction oracle_prediction(const Sample& sample, std::vector<Point2>& steps, int history, int horizon) {
  OnlinePrediction p;
  p.id = sample.id;
  p.history_points = static_cast<int>(sample.history.size());
  p.source = history_source(p.history_points, history);
  while (static_cast<int>(steps.size()) < horizon) {
    steps.push_back(steps.empty() ? sample.history.back() : steps.back());
  }
  p.future.resize(horizon, 2);
  for (int k = 0; k < horizon; ++k) p.future.row(k) = steps[static_cast<std::size_t>(k)].transpose();
  return p;
}

TickOutcome decide_tick(const EgoController& controller, const WarningConfig& warnings, const TickWorld& world,
                        std::span<const OnlinePrediction> predicted) {
  const std::size_t n = world.samples.size();
  // The footprints hold spans: the steps live here for the whole tick.
  std::vector<std::vector<Point2>> steps(n);
  std::vector<FootprintPath> others;
  others.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Sample& s = world.samples[i];
    for (int k = 0; k < predicted[i].future.rows(); ++k) steps[i].emplace_back(predicted[i].future.row(k).transpose());
    // SUMO gives every size; the warning defaults stand in where a source has none.
    const double len = s.length > 0 ? s.length : warnings.other_length;
    const double wid = s.width > 0 ? s.width : warnings.other_width;
    others.push_back({s.history.back(), s.heading, steps[i], len, wid});
  }
  TickOutcome out;
  out.decision = controller.decide(world.ego, world.path, others);
  TickRecord& rec = out.record;
  rec.t_ms = world.t_ms;
  rec.ego_now = world.ego.position;
  rec.ego_heading = world.ego.heading;
  rec.ego_length = world.ego.length;
  rec.ego_width = world.ego.width;
  rec.plan = out.decision.nominal_plan;
  // Warnings are scored against the nominal plan (method.md 10), over its length.
  const FootprintPath ego_fp{rec.ego_now, rec.ego_heading, rec.plan, rec.ego_length, rec.ego_width};
  for (std::size_t i = 0; i < n; ++i) {
    FootprintPath o = others[i];
    o.steps = o.steps.first(std::min(o.steps.size(), rec.plan.size()));
    PairRecord pr;
    pr.other = world.agent_ids[i];
    pr.track = world.samples[i].agent;
    pr.now = o.now;
    pr.heading = o.heading_now;
    pr.length = o.length;
    pr.width = o.width;
    pr.distance = (o.now - rec.ego_now).norm();
    pr.predicted_step = first_conflict_step(ego_fp, o, warnings);
    rec.pairs.push_back(pr);
  }
  return out;
}

ControlCommand control_command(const EgoController& controller, const EgoSituation& ego, double cap,
                               std::optional<double> replayed) {
  ControlCommand c;
  c.nominal_accel = controller.nominal_accel(ego.speed, ego, 0.0, &c.signal_stop);
  c.chosen_accel = std::min(cap, c.nominal_accel);
  c.commanded_speed = replayed ? *replayed : controller.command_speed(ego.speed, c.chosen_accel);
  return c;
}

RunBook::RunBook(std::string ego, double hard_brake_threshold) : hard_brake_threshold_(hard_brake_threshold) {
  log_.ego = std::move(ego);
}

void RunBook::on_collision(CollisionRow row) {
  const auto key = std::minmax(row.collider, row.victim);
  if (!pairs_.insert({key.first, key.second}).second) return;
  row.involves_ego = row.collider == log_.ego || row.victim == log_.ego;
  log_.collisions.push_back(std::move(row));
}

void RunBook::on_ego_departed(std::int64_t t_ms) {
  ego_depart_ms_ = t_ms;
  ++log_.egos;
  first_odometer_ = 0.0;
}

void RunBook::on_tick(TickRecord record, std::span<const OnlinePrediction> predicted) {
  for (std::size_t i = 0; i < record.pairs.size() && i < predicted.size(); ++i) {
    ++log_.sources[static_cast<std::size_t>(predicted[i].source)];
  }
  log_.ticks.push_back(std::move(record));
}

void RunBook::on_control_step(EgoRow row, double odometer) {
  // The distance is the current ego's, from its first row on the road.
  if (log_.ego_rows.empty() || log_.ego_rows.back().t_ms < ego_depart_ms_) first_odometer_ = odometer;
  const bool hard = row.accel < hard_brake_threshold_;
  if (hard && !in_hard_brake_) ++log_.hard_brakes;  // one count per braking episode
  in_hard_brake_ = hard;
  log_.ego_distance = odometer - first_odometer_;
  log_.ego_time = static_cast<double>(row.t_ms - ego_depart_ms_) / 1000.0;
  log_.ego_rows.push_back(std::move(row));
}

}  // namespace trajfuse::sim
