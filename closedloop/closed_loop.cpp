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
#include "formats/windows.hpp"
#include "predictor/baseline_registry.hpp"
#include "predictor/checkpoint.hpp"
#include "predictor/errors.hpp"
#include "predictor/json_io.hpp"
#include "predictor/version.hpp"
#include "closedloop/closed_loop_output.hpp"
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

std::int64_t to_ms(double s) { return static_cast<std::int64_t>(std::llround(s * 1000.0)); }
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

OnlinePrediction::Source source_of(int history_points, int history) {
  if (history_points >= history) return OnlinePrediction::Source::full;
  if (history_points >= 3) return OnlinePrediction::Source::ekf_short;
  if (history_points == 2) return OnlinePrediction::Source::cv_short;
  return OnlinePrediction::Source::standstill;
}

std::unique_ptr<OnlineChain> make_chain(const ClosedLoopRunOptions& o) {
  if (o.variant == OnlineVariant::oracle) return nullptr;
  std::unique_ptr<Predictor> baseline;
  std::optional<FusionModel> fusion;
  const bool needs_baseline = o.variant == OnlineVariant::baseline || o.variant == OnlineVariant::fused ||
                              o.variant == OnlineVariant::external;
  if (needs_baseline) {
    if (o.make_baseline) {
      baseline = o.make_baseline();
    } else if (o.variant == OnlineVariant::external) {
      if (o.external_command.empty()) throw InputError("variant external needs an external command (--external)");
      BaselineOptions b;
      b.external.command = o.external_command;
      b.external.dt = o.predictor.dt;
      b.external.history = o.predictor.history;
      baseline = make_predictor("external", b);
    } else {
      if (o.baseline_checkpoint.empty()) {
        throw InputError("variant " + to_string(o.variant) + " needs a baseline checkpoint (--baseline-checkpoint)");
      }
      BaselineOptions b;
      b.checkpoint = o.baseline_checkpoint;
      baseline = make_predictor("context_net", b);
    }
  }
  if (o.variant == OnlineVariant::fused) {
    if (o.fusion_checkpoint.empty()) throw InputError("variant fused needs a fusion checkpoint (--fusion-checkpoint)");
    fusion = load_checkpoint(o.fusion_checkpoint);
  }
  return std::make_unique<OnlineChain>(o.variant, o.predictor, std::move(baseline), std::move(fusion));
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

}  // namespace

void run_closed_loop(const Scenario& scenario_in, const SimConfig& sim, const ClosedLoopConfig& config,
                     const ClosedLoopRunOptions& options) {
  const auto t_start = Clock::now();
  if (!scenario_in.ego) {
    throw InputError("scenario '" + scenario_in.name + "': a closed-loop run needs an ego (key 'ego')");
  }
  if (scenario_in.collisions.action == "none" || scenario_in.collisions.action == "teleport") {
    throw InputError("scenario '" + scenario_in.name + "': collisions.action '" + scenario_in.collisions.action +
                     "' hides collisions; a closed-loop run needs warn or remove");
  }
  if (scenario_in.ego->speed_profile) {
    throw InputError("scenario '" + scenario_in.name +
                     "': ego.speed_profile scripts the ego of `trajfuse simulate`; in closed loop trajfuse's planner "
                     "drives it (remove the key)");
  }
  if (options.out_dir.empty()) throw InputError("closed loop: no output folder given");
  Scenario scenario = scenario_in;
  scenario.collisions.check_junctions = true;  // contacts inside junctions count too
  if (options.duration) scenario.duration = *options.duration;
  const bool oracle = options.variant == OnlineVariant::oracle;
  const auto listed = [&](const std::vector<std::string>& names) {
    return std::find(names.begin(), names.end(), scenario.name) != names.end();
  };
  const bool ssm = config.ssm && !oracle && !listed(config.ssm_off);
  // PET only where SUMO 1.15's SSM device survives it (closed_loop_config.hpp).
  const std::string ssm_measures = listed(config.ssm_without_pet) ? "TTC DRAC" : "TTC DRAC PET";
  const std::string ego_id = scenario.ego->id;

  if (!options.oracle_truth.empty() && !oracle) {
    throw InputError("closed loop: an oracle truth run (--oracle-truth) is only for the variant oracle");
  }
  const RecordedFutures truth = options.oracle_truth.empty() ? RecordedFutures{}
                                                             : RecordedFutures::read(options.oracle_truth);
  std::vector<OracleForecast> forecasts;  // what the oracle said, scored after the run

  RunFolder folder(options.out_dir);
  const ReplayCommands replay = options.replay_commands.empty() ? ReplayCommands{}
                                                                : read_replay_commands(options.replay_commands);
  std::unique_ptr<OnlineChain> chain;
  try {
    chain = make_chain(options);
  } catch (const RuntimeFailure& e) {  // e.g. an external predictor that fails its handshake
    throw RuntimeFailure("scenario '" + scenario.name + "', variant " + to_string(options.variant) + ", seed " +
                         std::to_string(options.seed) + ", t=0 s (before the start): the predictor failed: " +
                         e.what());
  }
  const EgoController controller(config.planner, config.warnings, config.tick, config.control_step);
  if (config.planner.horizon > options.predictor.horizon) {
    throw InputError("closed loop: planner.horizon (" + std::to_string(config.planner.horizon) +
                     ") exceeds the predictor's horizon (" + std::to_string(options.predictor.horizon) + ")");
  }

  ::setenv("SUMO_HOME", sim.sumo_home.c_str(), 0);
  const SumoInputs inputs =
      compile_scenario(scenario, options.cache_dir.empty() ? default_cache_dir() : options.cache_dir);
  const double compile_seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  std::vector<std::string> opts = sumo_options(scenario, sim, inputs, options.seed, folder.path("sumo.log"));
  opts.insert(opts.end(), {"--collision.mingap-factor", format_double(config.collision_mingap_factor)});
  if (ssm) {
    opts.insert(opts.end(), {"--device.ssm.explicit", ego_id, "--device.ssm.measures", ssm_measures,
                             "--device.ssm.range", format_double(config.ssm_range), "--device.ssm.file",
                             folder.path("ssm.xml"), "--device.ssm.trajectories", "false"});
  }
  const std::vector<std::string> kept_inputs = folder.keep_inputs(inputs, options.seed, sim.step_length);

  SumoSession session(scenario.name, options.seed, opts, folder.path("sumo.log"));
  const std::string sumo_version = SumoSession::version().second;
  const std::int64_t step_ms = to_ms(session.step_length());
  const std::int64_t tick_ms = to_ms(config.tick);
  const std::int64_t control_ms = to_ms(config.control_step);
  if (step_ms <= 0 || control_ms % step_ms != 0 || tick_ms != to_ms(sim.windows.dt)) {
    throw InputError("scenario '" + scenario.name + "': the control step must be whole SUMO steps and the tick (" +
                     format_double(config.tick) + " s) the samples' dt (" + format_double(sim.windows.dt) + " s)");
  }
  const LaneGraph lanes(read_sumo_lanes(session), sim.map);
  const std::int64_t begin_ms = session.time_ms();
  const std::int64_t record_start_ms = begin_ms + to_ms(scenario.warmup);
  std::int64_t end_ms = record_start_ms + to_ms(scenario.duration);
  const double own_end = session.call("", "reading the end time", [] { return Simulation::getEndTime(); });
  if (own_end > 0) end_ms = std::min(end_ms, to_ms(own_end));

  Recorder recorder("sumo", scenario.name + "/" + std::to_string(options.seed), tick_ms);
  StressorEngine stressors(scenario.stressors, options.seed, scenario.family == Family::kSumo);
  stressors.exclude(ego_id);
  EgoInserter inserter(scenario, inputs);
  EgoEventEngine events(scenario.stressors.ego_events, ego_id, inputs.car_type);

  WindowContext wctx;
  wctx.seed = options.seed;
  wctx.perception = scenario.perception;
  wctx.map = &lanes;
  WindowConfig wcfg = sim.windows;
  wcfg.history = options.predictor.history;

  RunLog log;
  log.ego = ego_id;
  std::int64_t ego_depart_ms = -1;
  bool ego_present = false;
  EgoDecision decision;                   // the last tick's
  double cap = std::numeric_limits<double>::infinity();
  bool in_hard_brake = false;
  double ego_first_odometer = 0.0;
  std::vector<OnlinePrediction> predicted;
  std::vector<FootprintPath> others_fp;
  std::set<std::pair<std::string, std::string>> pairs_all;
  double chain_seconds = 0.0, lookahead_seconds = 0.0;
  std::vector<double> tick_costs_us;
  const std::string state_file = folder.path(".lookahead-state.xml");

  // Positions (centres) of `ids` after each tick of the horizon, with the ego
  // on its nominal plan: the look-ahead oracle (see the header).
  auto look_ahead = [&](const std::vector<std::string>& ids) {
    const auto t0 = Clock::now();
    std::map<std::string, std::vector<Point2>> future;
    session.save_state(state_file);
    StressorEngine st_copy = stressors;
    EgoEventEngine ev_copy = events;
    const std::int64_t t_begin = session.time_ms();
    const std::int64_t horizon_ms = config.planner.horizon * tick_ms;
    std::map<std::string, Point2> last;
    while (session.time_ms() < t_begin + horizon_ms) {
      const std::int64_t t = session.time_ms();
      if ((t - t_begin) % control_ms == 0) {
        const EgoLive e = read_ego(session, ego_id);
        const double a = controller.command_accel(e.situation, std::numeric_limits<double>::infinity());
        session.call(ego_id, "commanding the ego (look-ahead)",
                     [&] { Vehicle::setSpeed(ego_id, controller.command_speed(e.situation.speed, a)); });
      }
      session.step();
      const std::int64_t now = session.time_ms();
      session.call("", "reading the look-ahead step", [&] {
        (void)Simulation::getCollisions();
        ev_copy.on_departed(Simulation::getDepartedIDList());
        st_copy.on_removed(Simulation::getArrivedIDList());
        ev_copy.on_removed(Simulation::getArrivedIDList());
      });
      if (now >= record_start_ms) st_copy.on_step(session, now, 0);
      ev_copy.on_step(session, now, ego_depart_ms, true);
      if ((now - t_begin) % tick_ms == 0) {
        const auto present = session.call("", "listing vehicles", [] { return Vehicle::getIDList(); });
        const std::set<std::string> here(present.begin(), present.end());
        for (const auto& id : ids) {
          if (here.count(id)) {
            session.call(id, "reading a look-ahead position", [&] {
              const double h = compass_to_heading(Vehicle::getAngle(id));
              const auto f = Vehicle::getPosition(id);
              last[id] = centre_from_front(Point2(f.x, f.y), h, Vehicle::getLength(id));
            });
          }
          if (last.count(id)) future[id].push_back(last[id]);  // a vanished vehicle stays where it was last seen
        }
      }
    }
    session.load_state(state_file);
    session.call(ego_id, "restoring the ego after the look-ahead", [&] {
      Vehicle::setSpeedMode(ego_id, kEgoSpeedMode);
      Vehicle::setLaneChangeMode(ego_id, kEgoLaneChangeMode);
    });
    events.reapply(session);
    lookahead_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    return future;
  };

  const auto t_loop = Clock::now();
  while (session.time_ms() < end_ms) {
    inserter.update(session, session.time_ms());
    session.step();
    const std::int64_t t = session.time_ms();
    std::vector<std::string> departed, removed;
    session.call("", "reading this step's events", [&] {
      for (const auto& c : Simulation::getCollisions()) {
        const auto key = std::minmax(c.collider, c.victim);
        if (pairs_all.insert({key.first, key.second}).second) {
          log.collisions.push_back({seconds(t), c.collider, c.victim, c.type, c.lane, c.pos,
                                    c.collider == ego_id || c.victim == ego_id});
        }
      }
      departed = Simulation::getDepartedIDList();
      const auto teleported = Simulation::getStartingTeleportIDList();
      for (const auto& id : teleported) recorder.mark_gap(id);
      removed = Simulation::getArrivedIDList();
      removed.insert(removed.end(), teleported.begin(), teleported.end());
    });
    if (std::find(departed.begin(), departed.end(), ego_id) != departed.end()) {
      session.call(ego_id, "taking the ego out of SUMO's control", [&] {
        Vehicle::setSpeedMode(ego_id, kEgoSpeedMode);
        Vehicle::setLaneChangeMode(ego_id, kEgoLaneChangeMode);
      });
      ego_present = true;
      ego_depart_ms = t;
      ++log.egos;
      ego_first_odometer = 0.0;
    }
    if (ego_present && std::find(removed.begin(), removed.end(), ego_id) != removed.end()) ego_present = false;
    events.on_departed(departed);
    events.on_removed(removed);
    stressors.on_removed(removed);
    if (scenario.family == Family::kSumo) stressors.on_departed(session, departed);
    const auto count =
        static_cast<std::size_t>(session.call("", "counting vehicles", [] { return Vehicle::getIDCount(); }));
    if (t >= record_start_ms) stressors.on_step(session, t, count);
    events.on_step(session, t, ego_depart_ms, ego_present);
    if (ego_present) {
      // A vehicle removed this step (a collision with action remove) is gone without an arrival.
      ego_present = session.call("", "checking the ego", [&] {
        const auto ids = Vehicle::getIDList();
        return std::find(ids.begin(), ids.end(), ego_id) != ids.end();
      });
    }

    const bool tick = recorder.is_tick(t);
    std::vector<std::string> ids;
    if (tick) {
      ids = session.call("", "listing vehicles", [] { return Vehicle::getIDList(); });
      recorder.record(session, t, ids);
    }
    if (!ego_present || (t - ego_depart_ms) % control_ms != 0) continue;

    EgoLive ego = read_ego(session, ego_id);
    if (tick) {
      const auto tick_t0 = Clock::now();
      const EgoPath path = read_ego_path(session, ego_id, ego, config.planner.lookahead_path);
      // The others within the radius of the ego (centre to centre), as recorded now.
      std::map<std::string, Point2> centres;
      std::vector<std::string> agents, agent_ids;
      for (const auto& id : ids) {
        const Track* tr = recorder.current_track(id);
        if (!tr || tr->points.empty() || tr->points.back().t_ms != t) continue;
        centres[id] = Point2(tr->points.back().x, tr->points.back().y);
      }
      for (const auto& [id, c] : centres) {
        if (id == ego_id || (c - ego.situation.position).norm() > config.warnings.radius) continue;
        agent_ids.push_back(id);
        agents.push_back(recorder.current_track(id)->agent);
      }
      const TrackSet near = nearby_tracks(recorder, ids, centres, ego.situation.position,
                                          config.warnings.radius + sim.windows.neighbor_radius);
      std::vector<Sample> samples = build_live_samples(near, t, agents, wcfg, wctx);
      const std::vector<Point2> nominal =
          controller.plan(ego.situation, path, std::numeric_limits<double>::infinity());
      for (auto& s : samples) s.ego_future = nominal;

      predicted.resize(samples.size());
      if (oracle) {
        std::map<std::string, std::vector<Point2>> future;
        if (options.oracle_truth.empty()) {
          future = look_ahead(agent_ids);
        } else {
          for (std::size_t i = 0; i < samples.size(); ++i) {
            future[agent_ids[i]] = truth.future(agent_ids[i], t, tick_ms, options.predictor.horizon,
                                                samples[i].history.back());
          }
        }
        for (std::size_t i = 0; i < samples.size(); ++i) {
          const std::string& vid = agent_ids[i];
          OnlinePrediction& p = predicted[i];
          p.id = samples[i].id;
          p.history_points = static_cast<int>(samples[i].history.size());
          p.source = source_of(p.history_points, options.predictor.history);
          const auto f = future.find(vid);
          std::vector<Point2> steps = f == future.end() ? std::vector<Point2>{} : f->second;
          while (static_cast<int>(steps.size()) < options.predictor.horizon) {
            steps.push_back(steps.empty() ? samples[i].history.back() : steps.back());
          }
          p.future.resize(options.predictor.horizon, 2);
          for (int k = 0; k < options.predictor.horizon; ++k) p.future.row(k) = steps[static_cast<std::size_t>(k)].transpose();
          forecasts.push_back({vid, t, std::move(steps)});
        }
        ego = read_ego(session, ego_id);  // unchanged by the restored state, re-read for certainty
      } else if (!samples.empty()) {
        const auto t0 = Clock::now();
        try {
          chain->predict(samples, predicted);
        } catch (const std::exception& e) {
          throw RuntimeFailure(variant_context(session, options.variant) + ", seed " + std::to_string(options.seed) +
                               ": the online prediction failed: " + e.what());
        }
        chain_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
      }
      others_fp.clear();
      std::vector<std::vector<Point2>> steps(samples.size());
      for (std::size_t i = 0; i < samples.size(); ++i) {
        const Sample& s = samples[i];
        for (int k = 0; k < predicted[i].future.rows(); ++k) steps[i].emplace_back(predicted[i].future.row(k).transpose());
        const double len = s.length > 0 ? s.length : config.warnings.other_length;
        const double wid = s.width > 0 ? s.width : config.warnings.other_width;
        others_fp.push_back({s.history.back(), s.heading, steps[i], len, wid});
        ++log.sources[static_cast<int>(predicted[i].source)];
      }
      decision = controller.decide(ego.situation, path, others_fp);
      cap = decision.accel_cap;
      // Pair records: predicted conflicts against the nominal plan; the true
      // ones are filled in from the recorded tracks after the run.
      TickRecord rec;
      rec.t_ms = t;
      rec.ego_now = ego.situation.position;
      rec.ego_heading = ego.situation.heading;
      rec.ego_length = ego.situation.length;
      rec.ego_width = ego.situation.width;
      rec.plan = decision.nominal_plan;
      const FootprintPath ego_fp{rec.ego_now, rec.ego_heading, rec.plan, rec.ego_length, rec.ego_width};
      for (std::size_t i = 0; i < samples.size(); ++i) {
        FootprintPath o = others_fp[i];
        o.steps = o.steps.first(std::min(o.steps.size(), rec.plan.size()));
        PairRecord pr;
        pr.other = agent_ids[i];
        pr.track = samples[i].agent;
        pr.now = o.now;
        pr.heading = o.heading_now;
        pr.length = o.length;
        pr.width = o.width;
        pr.distance = (o.now - rec.ego_now).norm();
        pr.predicted_step = first_conflict_step(ego_fp, o, config.warnings);
        rec.pairs.push_back(pr);
      }
      log.ticks.push_back(std::move(rec));
      tick_costs_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - tick_t0).count());
    }

    bool signal_stop = false;
    const double nominal_now = controller.nominal_accel(ego.situation.speed, ego.situation, 0.0, &signal_stop);
    const double chosen = std::min(cap, nominal_now);
    double commanded = controller.command_speed(ego.situation.speed, chosen);
    if (!options.replay_commands.empty()) {
      const auto r = replay.find(ego_id, t);
      if (r) {
        commanded = *r;
      } else {
        ++log.replay_missing;
      }
    }
    session.call(ego_id, "commanding the ego", [&] { Vehicle::setSpeed(ego_id, commanded); });
    if (log.ego_rows.empty() || log.ego_rows.back().t_ms < ego_depart_ms) ego_first_odometer = ego.odometer;
    log.ego_rows.push_back({t, ego_id, ego.situation.position, ego.situation.heading, ego.situation.speed, ego.accel,
                            commanded, nominal_now, chosen, decision.warning, signal_stop});
    const bool hard = ego.accel < config.hard_brake_threshold;
    if (hard && !in_hard_brake) ++log.hard_brakes;
    in_hard_brake = hard;
    log.ego_distance = ego.odometer - ego_first_odometer;
    log.ego_time = seconds(t - ego_depart_ms);
  }
  const std::int64_t stop_ms = session.time_ms();
  session.close();
  const double loop_seconds = std::chrono::duration<double>(Clock::now() - t_loop).count();
  std::error_code ec;
  fs::remove(state_file, ec);

  const TrackSet tracks = recorder.take_tracks();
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
  run.event_counts = events.counts_json();
  run.stressor_counts = stressors.counts_json();
  run.begin_s = seconds(begin_ms);
  run.end_s = seconds(stop_ms);
  run.timing = Json{{"compile", compile_seconds},
                    {"simulate_and_plan", loop_seconds},
                    {"online_chain", chain_seconds},
                    {"oracle_lookahead", lookahead_seconds}};
  run.tick_costs_us = std::move(tick_costs_us);
  run.total_seconds_start = t_start;
  folder.write(run, log, tracks);
}

}  // namespace trajfuse::sim
