#include "closedloop/closed_loop.hpp"

#include <libsumo/libsumo.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

#include "common/hash.hpp"
#include "eval/warnings.hpp"
#include "formats/time_ms.hpp"
#include "formats/windows.hpp"
#include "predictor/checkpoint.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/version.hpp"
#include "closedloop/closed_loop_output.hpp"
#include "closedloop/closed_loop_tick.hpp"
#include "closedloop/online_chain_factory.hpp"
#include "closedloop/ego_controller.hpp"
#include "sim/lane_graph_sumo.hpp"
#include "closedloop/oracle_truth.hpp"
#include "sim/recorder.hpp"
#include "sim/run.hpp"
#include "sim/session.hpp"
#include "sim/stressors.hpp"
#include "sim/vehicle_geometry.hpp"

namespace trajfuse::sim {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;
using libsumo::Simulation;
using libsumo::Vehicle;

// Speed mode 32: every safety check off (safe speed, acceleration and
// deceleration limits, right of way, red lights): trajfuse alone drives the ego.
constexpr int kEgoSpeedMode = 32;
// Strategic lane changes only (to stay on the route); no speed-gain changes.
constexpr int kEgoLaneChangeMode = 0b000000000001;

double seconds(std::int64_t t_ms) { return static_cast<double>(t_ms) / 1000.0; }

std::string variant_context(const SumoSession& session, OnlineVariant v) {
  char t[48];
  std::snprintf(t, sizeof t, "t=%.3f s", seconds(session.time_ms()));
  return "scenario '" + session.scenario() + "', variant " + to_string(v) + ", " + t;
}

// What the ego knows of itself, read from SUMO every control step.
struct EgoLive {
  EgoSituation situation;
  double accel = 0.0;
  double odometer = 0.0;
  std::string lane;
};

EgoLive read_ego(const SumoSession& session, const std::string& id) {
  EgoLive e;
  session.call(id, "reading the ego", [&] {
    auto& s = e.situation;
    s.length = Vehicle::getLength(id);
    s.width = Vehicle::getWidth(id);
    s.heading = compass_to_heading(Vehicle::getAngle(id));
    const auto front = Vehicle::getPosition(id);
    s.position = centre_from_front(Point2(front.x, front.y), s.heading, s.length);
    s.speed = Vehicle::getSpeed(id);
    s.speed_limit = Vehicle::getAllowedSpeed(id);
    e.accel = Vehicle::getAcceleration(id);
    e.odometer = Vehicle::getDistance(id);
    e.lane = Vehicle::getLaneID(id);
    for (const auto& tls : Vehicle::getNextTLS(id)) {
      if (tls.dist < 0) continue;
      s.signal = {true, tls.dist, tls.state};
      break;
    }
  });
  return e;
}

// The ego's route lanes ahead as a polyline from its centre (best lanes of SUMO).
EgoPath read_ego_path(const SumoSession& session, const std::string& id, const EgoLive& ego, double range) {
  std::vector<Point2> pts{ego.situation.position};
  session.call(id, "reading the ego's route lanes", [&] {
    const double pos = Vehicle::getLanePosition(id);
    std::vector<std::string> lanes{ego.lane};
    for (const auto& best : Vehicle::getBestLanes(id)) {
      if (best.bestLaneOffset != 0 && best.laneID != ego.lane) continue;
      for (const auto& l : best.continuationLanes) {
        if (!l.empty() && l != ego.lane) lanes.push_back(l);
      }
      break;
    }
    double along = 0.0;
    for (std::size_t li = 0; li < lanes.size() && along < range; ++li) {
      const auto shape = libsumo::Lane::getShape(lanes[li]).value;
      double s = 0.0;
      for (std::size_t k = 0; k < shape.size(); ++k) {
        if (k > 0) s += std::hypot(shape[k].x - shape[k - 1].x, shape[k].y - shape[k - 1].y);
        if (li == 0 && s <= pos) continue;  // behind the front bumper
        const Point2 p(shape[k].x, shape[k].y);
        along += (p - pts.back()).norm();
        pts.push_back(p);
      }
    }
  });
  // Drop repeated points where lanes join.
  std::vector<Point2> clean;
  for (const auto& p : pts) {
    if (clean.empty() || (p - clean.back()).norm() > 1e-6) clean.push_back(p);
  }
  return EgoPath(std::move(clean));
}

// The tracks near one point (their current pieces), for the live samples.
TrackSet nearby_tracks(const Recorder& rec, const std::vector<std::string>& ids,
                       const std::map<std::string, Point2>& centres, const Point2& at, double range) {
  TrackSet out;
  for (const auto& id : ids) {
    const auto c = centres.find(id);
    if (c == centres.end() || (c->second - at).norm() > range) continue;
    if (const Track* t = rec.current_track(id)) out.push_back(*t);
  }
  return out;
}


// The ego leaves SUMO's control when it enters, and again after a look-ahead
// restored a state (the modes are not part of it).
void take_ego_control(const SumoSession& session, const std::string& ego_id, const char* what) {
  session.call(ego_id, what, [&] {
    Vehicle::setSpeedMode(ego_id, kEgoSpeedMode);
    Vehicle::setLaneChangeMode(ego_id, kEgoLaneChangeMode);
  });
}

// The requests a closed loop refuses before anything starts.
void check_request(const Scenario& scenario, const ClosedLoopRunOptions& options) {
  if (!scenario.ego) {
    throw InputError("scenario '" + scenario.name + "': a closed-loop run needs an ego (key 'ego')");
  }
  if (scenario.collisions.action == "none" || scenario.collisions.action == "teleport") {
    throw InputError("scenario '" + scenario.name + "': collisions.action '" + scenario.collisions.action +
                     "' hides collisions; a closed-loop run needs warn or remove");
  }
  if (scenario.ego->speed_profile) {
    throw InputError("scenario '" + scenario.name +
                     "': ego.speed_profile scripts the ego of `trajfuse simulate`; in closed loop trajfuse's planner "
                     "drives it (remove the key)");
  }
  if (options.out_dir.empty()) throw InputError("closed loop: no output folder given");
}

}  // namespace

struct ClosedLoopSimulation::Impl {
  Impl(const Scenario& scenario_in, const SimConfig& sim, const ClosedLoopConfig& config,
       const ClosedLoopRunOptions& options);
  void start_sumo();
  void set_up_run();
  // One SUMO step: the ego inserted when due, collisions, departures and
  // removals handed to the engines, the tracks recorded on ticks.
  struct StepSeen {
    std::int64_t t_ms = 0;
    bool tick = false;
    std::vector<std::string> ids;  // on ticks: the vehicles in the network
  };
  StepSeen sumo_step();
  void propagate();
  TickWorld gather_world(std::int64_t t, const std::vector<std::string>& ids, const EgoLive& ego) const;
  void plan_tick(std::int64_t t, const std::vector<std::string>& ids, EgoLive& ego);
  void oracle_predictions(const TickWorld& world);
  void online_predictions(const TickWorld& world);
  std::map<std::string, std::vector<Point2>> look_ahead(const std::vector<std::string>& ids);
  void restore_state();  // loads state_file back and re-issues what it does not carry
  void command_ego(std::int64_t t, const EgoLive& ego);
  void finish();

  // Set-up
  const Clock::time_point t_start;
  const SimConfig& sim;
  const ClosedLoopConfig& config;
  const ClosedLoopRunOptions& options;
  Scenario scenario;
  bool oracle = false, ssm = false;
  std::string ego_id;
  RecordedFutures truth;
  std::optional<RunFolder> folder;
  ReplayCommands replay;
  std::unique_ptr<OnlineChain> chain;
  std::optional<EgoController> controller;
  SumoInputs inputs;
  double compile_seconds = 0.0;
  std::vector<std::string> kept_inputs;
  std::unique_ptr<SumoSession> session;
  std::string sumo_version;
  std::int64_t step_ms = 0, tick_ms = 0, control_ms = 0;
  std::optional<LaneGraph> lanes;
  std::int64_t begin_ms = 0, record_start_ms = 0, end_ms = 0;
  std::optional<Recorder> recorder;
  std::optional<StressorEngine> stressors;
  std::optional<EgoInserter> inserter;
  std::optional<EgoEventEngine> events;
  WindowContext wctx;
  WindowConfig wcfg;
  std::string state_file;
  // State of the run
  RunBook book;
  bool ego_present = false;
  EgoDecision decision;  // the last tick's
  double cap = std::numeric_limits<double>::infinity();
  std::vector<OnlinePrediction> predicted;
  std::vector<OracleForecast> forecasts;  // what the oracle said, scored after the run
  double ego_command = -1.0;  // m/s the ego was last commanded (< 0: not yet)
  double chain_seconds = 0.0, lookahead_seconds = 0.0;
  std::vector<double> tick_costs_us;
  Clock::time_point t_loop;
};

ClosedLoopSimulation::Impl::Impl(const Scenario& scenario_in, const SimConfig& sim_in,
                                 const ClosedLoopConfig& config_in, const ClosedLoopRunOptions& options_in)
    : t_start(Clock::now()), sim(sim_in), config(config_in), options(options_in), book("", 0.0) {
  check_request(scenario_in, options);
  scenario = scenario_in;
  scenario.collisions.check_junctions = true;  // contacts inside junctions count too
  if (options.duration) scenario.duration = *options.duration;
  oracle = options.variant == OnlineVariant::oracle;
  const auto listed = [&](const std::vector<std::string>& names) {
    return std::find(names.begin(), names.end(), scenario.name) != names.end();
  };
  ssm = config.ssm && !oracle && !listed(config.ssm_off);
  ego_id = scenario.ego->id;
  book = RunBook(ego_id, config.hard_brake_threshold);

  if (!options.oracle_truth.empty() && !oracle) {
    throw InputError("closed loop: an oracle truth run (--oracle-truth) is only for the variant oracle");
  }
  if (!options.oracle_truth.empty()) truth = RecordedFutures::read(options.oracle_truth);
  folder.emplace(options.out_dir);
  if (!options.replay_commands.empty()) replay = read_replay_commands(options.replay_commands);
  try {
    chain = make_online_chain(options);
  } catch (const RuntimeFailure& e) {  // e.g. an external predictor that fails its handshake
    throw RuntimeFailure("scenario '" + scenario.name + "', variant " + to_string(options.variant) + ", seed " +
                         std::to_string(options.seed) + ", t=0 s (before the start): the predictor failed: " +
                         e.what());
  }
  controller.emplace(config.planner, config.warnings, config.tick, config.control_step);
  if (config.planner.horizon > options.predictor.horizon) {
    throw InputError("closed loop: planner.horizon (" + std::to_string(config.planner.horizon) +
                     ") exceeds the predictor's horizon (" + std::to_string(options.predictor.horizon) + ")");
  }
  start_sumo();
  set_up_run();
  t_loop = Clock::now();
}

void ClosedLoopSimulation::Impl::start_sumo() {
  ::setenv("SUMO_HOME", sim.sumo_home.c_str(), 0);
  inputs = compile_scenario(scenario, options.cache_dir.empty() ? default_cache_dir() : options.cache_dir);
  compile_seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  std::vector<std::string> opts = sumo_options(scenario, sim, inputs, options.seed, folder->path("sumo.log"));
  opts.insert(opts.end(), {"--collision.mingap-factor", format_double(config.collision_mingap_factor)});
  opts.insert(opts.end(), {"--save-state.precision", std::to_string(SumoSession::kStatePrecision)});
  if (ssm) {
    // PET only where SUMO 1.15's SSM device survives it (closed_loop_config.hpp).
    const auto& no_pet = config.ssm_without_pet;
    const bool pet = std::find(no_pet.begin(), no_pet.end(), scenario.name) == no_pet.end();
    opts.insert(opts.end(), {"--device.ssm.explicit", ego_id, "--device.ssm.measures", pet ? "TTC DRAC PET" : "TTC DRAC",
                             "--device.ssm.range", format_double(config.ssm_range), "--device.ssm.file",
                             folder->path("ssm.xml"), "--device.ssm.trajectories", "false"});
  }
  kept_inputs = folder->keep_inputs(inputs, options.seed, sim.step_length);
  session = std::make_unique<SumoSession>(scenario.name, options.seed, opts, folder->path("sumo.log"));
  if (oracle && options.oracle_truth.empty()) {
    session->refuse_reloads_with_signals("the saveState look-ahead oracle (--oracle-iterations 0)",
                                         "use --oracle-iterations N, N > 0");
  }
  sumo_version = SumoSession::version().second;
  step_ms = to_ms(session->step_length());
  tick_ms = to_ms(config.tick);
  control_ms = to_ms(config.control_step);
  if (step_ms <= 0 || control_ms % step_ms != 0 || tick_ms != to_ms(sim.windows.dt)) {
    throw InputError("scenario '" + scenario.name + "': the control step must be whole SUMO steps and the tick (" +
                     format_double(config.tick) + " s) the samples' dt (" + format_double(sim.windows.dt) + " s)");
  }
}

void ClosedLoopSimulation::Impl::set_up_run() {
  lanes.emplace(read_sumo_lanes(*session), sim.map);
  begin_ms = session->time_ms();
  record_start_ms = begin_ms + to_ms(scenario.warmup);
  end_ms = record_start_ms + to_ms(scenario.duration);
  const double own_end = session->call("", "reading the end time", [] { return Simulation::getEndTime(); });
  if (own_end > 0) end_ms = std::min(end_ms, to_ms(own_end));

  recorder.emplace("sumo", scenario.name + "/" + std::to_string(options.seed), tick_ms);
  stressors.emplace(scenario.stressors, options.seed, scenario.family == Family::kSumo);
  stressors->exclude(ego_id);
  inserter.emplace(scenario, inputs);
  events.emplace(scenario.stressors.ego_events, ego_id, inputs.car_type);

  wctx.seed = options.seed;
  wctx.perception = scenario.perception;
  wctx.map = &*lanes;
  wcfg = sim.windows;
  wcfg.history = options.predictor.history;
  state_file = folder->path(".lookahead-state.xml");
}

ClosedLoopSimulation::Impl::StepSeen ClosedLoopSimulation::Impl::sumo_step() {
  inserter->update(*session, session->time_ms());
  session->step();
  StepSeen seen;
  const std::int64_t t = seen.t_ms = session->time_ms();
  std::vector<std::string> departed, removed;
  session->call("", "reading this step's events", [&] {
    for (const auto& c : Simulation::getCollisions()) {
      book.on_collision({seconds(t), c.collider, c.victim, c.type, c.lane, c.pos, false});
    }
    departed = Simulation::getDepartedIDList();
    const auto teleported = Simulation::getStartingTeleportIDList();
    for (const auto& id : teleported) recorder->mark_gap(id);
    removed = Simulation::getArrivedIDList();
    removed.insert(removed.end(), teleported.begin(), teleported.end());
  });
  if (std::find(departed.begin(), departed.end(), ego_id) != departed.end()) {
    take_ego_control(*session, ego_id, "taking the ego out of SUMO's control");
    ego_present = true;
    book.on_ego_departed(t);
  }
  if (ego_present && std::find(removed.begin(), removed.end(), ego_id) != removed.end()) ego_present = false;
  events->on_departed(departed);
  events->on_removed(removed);
  stressors->on_removed(removed);
  if (scenario.family == Family::kSumo) stressors->on_departed(*session, departed);
  const auto count =
      static_cast<std::size_t>(session->call("", "counting vehicles", [] { return Vehicle::getIDCount(); }));
  if (t >= record_start_ms) stressors->on_step(*session, t, count);
  events->on_step(*session, t, book.ego_depart_ms(), ego_present);
  if (ego_present) {
    // A vehicle removed this step (a collision with action remove) is gone without an arrival.
    ego_present = session->call("", "checking the ego", [&] {
      const auto ids = Vehicle::getIDList();
      return std::find(ids.begin(), ids.end(), ego_id) != ids.end();
    });
  }
  seen.tick = recorder->is_tick(t);
  if (seen.tick) {
    seen.ids = session->call("", "listing vehicles", [] { return Vehicle::getIDList(); });
    recorder->record(*session, t, seen.ids);
  }
  return seen;
}

void ClosedLoopSimulation::Impl::propagate() {
  const StepSeen seen = sumo_step();
  if (!ego_present || (seen.t_ms - book.ego_depart_ms()) % control_ms != 0) return;
  EgoLive ego = read_ego(*session, ego_id);
  if (seen.tick) plan_tick(seen.t_ms, seen.ids, ego);
  command_ego(seen.t_ms, ego);
}

TickWorld ClosedLoopSimulation::Impl::gather_world(std::int64_t t, const std::vector<std::string>& ids,
                                                   const EgoLive& ego) const {
  TickWorld w;
  w.t_ms = t;
  w.ego = ego.situation;
  w.path = read_ego_path(*session, ego_id, ego, config.planner.lookahead_path);
  // The others within the radius of the ego (centre to centre), as recorded now.
  std::map<std::string, Point2> centres;
  std::vector<NearAgent> agents;
  for (const auto& id : ids) {
    const Track* tr = recorder->current_track(id);
    if (!tr || tr->points.empty() || tr->points.back().t_ms != t) continue;
    centres[id] = Point2(tr->points.back().x, tr->points.back().y);
  }
  for (const auto& [id, c] : centres) {
    if (id == ego_id || (c - ego.situation.position).norm() > config.warnings.radius) continue;
    agents.push_back({id, recorder->current_track(id)->agent});
  }
  const TrackSet near = nearby_tracks(*recorder, ids, centres, ego.situation.position,
                                      config.warnings.radius + sim.windows.neighbor_radius);
  gather_live_samples(w, near, agents, wcfg, wctx);
  // The others' context includes the ego's nominal plan (as in the training samples).
  const std::vector<Point2> nominal = controller->plan(ego.situation, w.path, std::numeric_limits<double>::infinity());
  for (auto& s : w.samples) s.ego_future = nominal;
  return w;
}

void ClosedLoopSimulation::Impl::plan_tick(std::int64_t t, const std::vector<std::string>& ids, EgoLive& ego) {
  const auto tick_t0 = Clock::now();
  TickWorld world = gather_world(t, ids, ego);
  predicted.resize(world.samples.size());
  if (oracle) {
    oracle_predictions(world);
    ego = read_ego(*session, ego_id);  // unchanged by the restored state, re-read for certainty
    world.ego = ego.situation;
  } else if (!world.samples.empty()) {
    online_predictions(world);
  }
  TickOutcome out = decide_tick(*controller, config.warnings, world, predicted);
  decision = std::move(out.decision);
  cap = decision.accel_cap;
  book.on_tick(std::move(out.record), predicted);
  tick_costs_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - tick_t0).count());
}

void ClosedLoopSimulation::Impl::oracle_predictions(const TickWorld& world) {
  const int horizon = options.predictor.horizon;
  std::map<std::string, std::vector<Point2>> future;
  if (options.oracle_truth.empty()) {
    future = look_ahead(world.agent_ids);
  } else {
    for (std::size_t i = 0; i < world.samples.size(); ++i) {
      future[world.agent_ids[i]] =
          truth.future(world.agent_ids[i], world.t_ms, tick_ms, horizon, world.samples[i].history.back());
    }
  }
  for (std::size_t i = 0; i < world.samples.size(); ++i) {
    const std::string& vid = world.agent_ids[i];
    const auto f = future.find(vid);
    std::vector<Point2> steps = f == future.end() ? std::vector<Point2>{} : f->second;
    predicted[i] = oracle_prediction(world.samples[i], steps, options.predictor.history, horizon);
    forecasts.push_back({vid, world.t_ms, std::move(steps)});
  }
}

void ClosedLoopSimulation::Impl::online_predictions(const TickWorld& world) {
  const auto t0 = Clock::now();
  try {
    chain->predict(world.samples, predicted);
  } catch (const std::exception& e) {
    throw RuntimeFailure(variant_context(*session, options.variant) + ", seed " + std::to_string(options.seed) +
                         ": the online prediction failed: " + e.what());
  }
  chain_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
}

// Positions (centres) of `ids` after each tick of the horizon, with the ego
// on its nominal plan: the look-ahead oracle (see the header).
std::map<std::string, std::vector<Point2>> ClosedLoopSimulation::Impl::look_ahead(const std::vector<std::string>& ids) {
  const auto t0 = Clock::now();
  std::map<std::string, std::vector<Point2>> future;
  session->save_state(state_file);
  StressorEngine st_copy = *stressors;  // scripted events replayed on copies
  EgoEventEngine ev_copy = *events;
  const std::int64_t t_begin = session->time_ms();
  const std::int64_t horizon_ms = config.planner.horizon * tick_ms;
  std::map<std::string, Point2> last;
  while (session->time_ms() < t_begin + horizon_ms) {
    const std::int64_t t = session->time_ms();
    if ((t - t_begin) % control_ms == 0) {
      const EgoLive e = read_ego(*session, ego_id);
      const double a = controller->command_accel(e.situation, std::numeric_limits<double>::infinity());
      session->call(ego_id, "commanding the ego (look-ahead)",
                    [&] { Vehicle::setSpeed(ego_id, controller->command_speed(e.situation.speed, a)); });
    }
    session->step();
    const std::int64_t now = session->time_ms();
    session->call("", "reading the look-ahead step", [&] {
      (void)Simulation::getCollisions();
      ev_copy.on_departed(Simulation::getDepartedIDList());
      st_copy.on_removed(Simulation::getArrivedIDList());
      ev_copy.on_removed(Simulation::getArrivedIDList());
    });
    // Nothing is commanded after the last step: a moveToXY pending at the
    // load (a ramp merger's drift) crashes SUMO 1.15's next step (libsumo
    // keeps the vehicle loadState deleted: SIGSEGV in postProcessRemoteControl).
    if (now < t_begin + horizon_ms) {
      if (now >= record_start_ms) st_copy.on_step(*session, now, 0);
      ev_copy.on_step(*session, now, book.ego_depart_ms(), true);
    }
    if ((now - t_begin) % tick_ms != 0) continue;
    const auto present = session->call("", "listing vehicles", [] { return Vehicle::getIDList(); });
    const std::set<std::string> here(present.begin(), present.end());
    for (const auto& id : ids) {
      if (here.count(id)) {
        session->call(id, "reading a look-ahead position", [&] {
          const double h = compass_to_heading(Vehicle::getAngle(id));
          const auto f = Vehicle::getPosition(id);
          last[id] = centre_from_front(Point2(f.x, f.y), h, Vehicle::getLength(id));
        });
      }
      if (last.count(id)) future[id].push_back(last[id]);  // a vanished vehicle stays where it was last seen
    }
  }
  restore_state();
  lookahead_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  return future;
}

void ClosedLoopSimulation::Impl::restore_state() {
  session->load_state(state_file);
  take_ego_control(*session, ego_id, "restoring the ego after the look-ahead");
  events->reapply(*session);
  // Its command holds until its next control step (after a look-ahead, command_ego issues that at once).
  if (ego_present && ego_command >= 0.0) {
    session->call(ego_id, "commanding the ego", [&] { Vehicle::setSpeed(ego_id, ego_command); });
  }
}

void ClosedLoopSimulation::Impl::command_ego(std::int64_t t, const EgoLive& ego) {
  std::optional<double> replayed;
  if (!options.replay_commands.empty()) {
    replayed = replay.find(ego_id, t);
    if (!replayed) book.on_replay_missing();
  }
  const ControlCommand c = control_command(*controller, ego.situation, cap, replayed);
  session->call(ego_id, "commanding the ego", [&] { Vehicle::setSpeed(ego_id, c.commanded_speed); });
  ego_command = c.commanded_speed;
  book.on_control_step({t, ego_id, ego.situation.position, ego.situation.heading, ego.situation.speed, ego.accel,
                        c.commanded_speed, c.nominal_accel, c.chosen_accel, decision.warning, c.signal_stop},
                       ego.odometer);
}

void ClosedLoopSimulation::Impl::finish() {
  const std::int64_t stop_ms = session->time_ms();
  session->close();
  const double loop_seconds = std::chrono::duration<double>(Clock::now() - t_loop).count();
  std::error_code ec;
  fs::remove(state_file, ec);

  const TrackSet tracks = recorder->take_tracks();
  RunLog& log = book.log();
  fill_true_steps(log, tracks, config, options.predictor.horizon, tick_ms);
  if (oracle) log.oracle_max_error_m = max_forecast_error(forecasts, tracks, tick_ms);

  FinishedRun run;
  run.scenario = &scenario;
  run.sim = &sim;
  run.config = &config;
  run.options = &options;
  run.sumo_version = sumo_version;
  run.inputs = kept_inputs;
  run.ssm = ssm;
  run.event_counts = events->counts_json();
  run.stressor_counts = stressors->counts_json();
  run.begin_s = seconds(begin_ms);
  run.end_s = seconds(stop_ms);
  run.timing = Json{{"compile", compile_seconds},
                    {"simulate_and_plan", loop_seconds},
                    {"online_chain", chain_seconds},
                    {"oracle_lookahead", lookahead_seconds}};
  run.tick_costs_us = std::move(tick_costs_us);
  run.total_seconds_start = t_start;
  folder->write(run, log, tracks);
}

ClosedLoopSimulation::ClosedLoopSimulation(const Scenario& scenario, const SimConfig& sim,
                                           const ClosedLoopConfig& config, const ClosedLoopRunOptions& options)
    : impl_(std::make_unique<Impl>(scenario, sim, config, options)) {}

ClosedLoopSimulation::~ClosedLoopSimulation() = default;

bool ClosedLoopSimulation::is_running() const { return impl_->session->time_ms() < impl_->end_ms; }
void ClosedLoopSimulation::propagate() { impl_->propagate(); }
void ClosedLoopSimulation::finish() { impl_->finish(); }
std::int64_t ClosedLoopSimulation::time_ms() const { return impl_->session->time_ms(); }
void ClosedLoopSimulation::reload_state() {
  impl_->session->save_state(impl_->state_file);
  impl_->session->step();  // as in a look-ahead: it consumes what is pending (a moveToXY: see look_ahead)
  impl_->restore_state();
}

void run_closed_loop(const Scenario& scenario, const SimConfig& sim, const ClosedLoopConfig& config,
                     const ClosedLoopRunOptions& options) {
  ClosedLoopSimulation run(scenario, sim, config, options);
  while (run.is_running()) run.propagate();
  run.finish();
}

}  // namespace trajfuse::sim
