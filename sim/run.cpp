#include "sim/run.hpp"

#include <libsumo/libsumo.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>

#include "common/child_runner.hpp"
#include "common/cpu_time.hpp"
#include "formats/time_ms.hpp"
#include "predictor/errors.hpp"
#include "sim/ego_speed_profile.hpp"
#include "sim/lane_graph_sumo.hpp"
#include "sim/recorder.hpp"
#include "sim/session.hpp"
#include "sim/stressors.hpp"

namespace trajfuse::sim {

namespace {

using Clock = std::chrono::steady_clock;

std::string num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ",") + s;
  return out;
}

// The recorder's state reading at the ticks (getters, or subscriptions made
// after every step), timed into the run's record seconds, and the tick
// handed to RunOptions::on_tick.
class TickReader {
 public:
  TickReader(const SumoSession& session, const RunOptions& options, Recorder& recorder, RunResult& r)
      : session_(session), options_(options), recorder_(recorder), r_(r),
        subscribing_(options.state_read == StateRead::subscriptions) {}

  void after_step() {
    if (!subscribing_) return;
    const auto t0 = Clock::now();
    const double c0 = thread_cpu_seconds();
    subscriptions_.subscribe(session_, session_.call("", "listing departures",
                                                     [] { return libsumo::Simulation::getDepartedIDList(); }));
    r_.record_cpu_seconds += thread_cpu_seconds() - c0;
    r_.record_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
  }

  void record(std::int64_t t) {
    const auto t0 = Clock::now();
    const double c0 = thread_cpu_seconds();
    const auto ids = session_.call("", "listing vehicles", [] { return libsumo::Vehicle::getIDList(); });
    if (subscribing_) {
      subscriptions_.read(session_, ids, states_);
      recorder_.record_states(t, states_, [this](const std::string& id) { return read_vehicle_info(session_, id); });
    } else {
      recorder_.record(session_, t, ids);
    }
    r_.record_cpu_seconds += thread_cpu_seconds() - c0;
    r_.record_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    if (options_.on_tick) {
      options_.on_tick({t, &recorder_, &ids, &r_.lanes, r_.sumo_step_seconds - last_[0], r_.record_seconds - last_[1],
                        r_.sumo_step_cpu_seconds - last_[2], r_.record_cpu_seconds - last_[3]});
    }
    mark();
  }

  // A tick time: the next tick's seconds count from here (warm-up ticks too).
  void mark() {
    last_[0] = r_.sumo_step_seconds;
    last_[1] = r_.record_seconds;
    last_[2] = r_.sumo_step_cpu_seconds;
    last_[3] = r_.record_cpu_seconds;
  }

 private:
  const SumoSession& session_;
  const RunOptions& options_;
  Recorder& recorder_;
  RunResult& r_;
  bool subscribing_;
  StateSubscriptions subscriptions_;
  std::vector<VehicleState> states_;
  double last_[4] = {0.0, 0.0, 0.0, 0.0};  // the run's totals at the tick time before
};

}  // namespace

EgoInserter::EgoInserter(const Scenario& s, const SumoInputs& in) {
  if (!s.ego || !s.ego->depart) return;
  id_ = s.ego->id;
  depart_ms_ = to_ms(*s.ego->depart);
  route_ = s.ego->route.empty() ? in.main_route : s.ego->route;
  type_ = !s.ego->type.empty() ? s.ego->type : (!in.car_type.empty() ? in.car_type : "DEFAULT_VEHTYPE");
}

bool EgoInserter::update(const SumoSession& session, std::int64_t t_ms) {
  if (id_.empty() || done_ || t_ms < depart_ms_) return false;
  session.call(id_, "inserting the ego", [&] {
    libsumo::Route::add("trajfuse_ego_route", route_);
    libsumo::Vehicle::add(id_, "trajfuse_ego_route", type_, "now", "best", "base", "max");
  });
  done_ = true;
  return true;
}

std::vector<std::string> sumo_options(const Scenario& s, const SimConfig& config, const SumoInputs& in,
                                      std::uint64_t seed, const std::string& log_path,
                                      const std::vector<std::string>& extra) {
  std::vector<std::string> o;
  const auto* ext = std::get_if<ExternalScenario>(&s.road);
  if (!in.config.empty()) {
    o = {"-c", in.config};
  } else {
    o = {"-n", in.net};
    if (!in.routes.empty()) o.insert(o.end(), {"-r", join(in.routes)});
    if (!in.additional.empty()) o.insert(o.end(), {"-a", join(in.additional)});
  }
  o.insert(o.end(), {"--step-length", num(ext && ext->step_length ? *ext->step_length : config.step_length)});
  o.insert(o.end(), {"--seed", std::to_string(seed),
                     "--no-step-log", "true",
                     "--duration-log.disable", "true",
                     // warnings go to the log file only, never to the terminal
                     "--no-warnings", "true",
                     "--collision.action", s.collisions.action,
                     "--collision.check-junctions", s.collisions.check_junctions ? "true" : "false",
                     "--time-to-teleport", num(s.collisions.time_to_teleport)});
  // Gradual lane changes for built-in families; an existing scenario keeps its own.
  if (!ext) o.insert(o.end(), {"--lanechange.duration", num(config.lane_change_duration)});
  if (!log_path.empty()) o.insert(o.end(), {"--error-log", log_path});
  if (ext) o.insert(o.end(), ext->args.begin(), ext->args.end());
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}

RunResult run_scenario(const Scenario& s, const SimConfig& config, const RunOptions& options) {
  RunResult r;
  // netconvert and libsumo look for their data files under SUMO_HOME.
  ::setenv("SUMO_HOME", config.sumo_home.c_str(), 0);

  const auto t0 = Clock::now();
  r.inputs = compile_scenario(s, options.cache_dir.empty() ? default_cache_dir() : options.cache_dir);
  const auto t1 = Clock::now();
  r.compile_seconds = std::chrono::duration<double>(t1 - t0).count();

  const auto opts = sumo_options(s, config, r.inputs, options.seed, options.log_path, options.sumo_args);
  for (std::size_t i = 0; i < opts.size(); ++i) {
    const bool is_path = i > 0 && (opts[i - 1] == "-c" || opts[i - 1] == "-n" || opts[i - 1] == "-r" ||
                                   opts[i - 1] == "-a" || opts[i - 1] == "--error-log");
    r.sumo_options.push_back(is_path ? std::filesystem::path(opts[i]).filename().string() : opts[i]);
  }

  SumoSession session(s.name, options.seed, opts, options.log_path);
  r.sumo_version = SumoSession::version().second;
  const std::int64_t step_ms = to_ms(session.step_length());
  const std::int64_t period_ms = to_ms(config.record_period);
  if (step_ms <= 0 || period_ms % step_ms != 0) {
    throw InputError("scenario '" + s.name + "': the recording period (" + num(config.record_period) +
                     " s) is not a whole number of SUMO steps (" + num(session.step_length()) + " s)");
  }
  r.lanes = LaneGraph(read_sumo_lanes(session), config.map);

  r.begin_ms = session.time_ms();
  r.record_start_ms = r.begin_ms + to_ms(s.warmup);
  std::int64_t end_ms = r.record_start_ms + to_ms(s.duration);
  // An existing scenario's own end time (its .sumocfg "end") is respected.
  const double own_end = session.call("", "reading the end time", [] { return libsumo::Simulation::getEndTime(); });
  if (own_end > 0) end_ms = std::min(end_ms, to_ms(own_end));
  Recorder recorder("sumo", s.name + "/" + std::to_string(options.seed), period_ms);
  StressorEngine stressors(s.stressors, options.seed, s.family == Family::kSumo);
  if (s.ego) stressors.exclude(s.ego->id);
  EgoInserter ego(s, r.inputs);
  EgoSpeedDriver ego_speed(s, options.seed);  // ego.speed_profile; inactive without one
  std::set<std::pair<std::string, std::string>> collided;
  std::int64_t next_progress = r.begin_ms;
  recorder.keep_last(options.keep_last);
  TickReader reader(session, options, recorder, r);

  using libsumo::Simulation;
  using libsumo::Vehicle;
  while (session.time_ms() < end_ms) {
    ego.update(session, session.time_ms());
    const auto step_start = Clock::now();
    const double step_cpu = thread_cpu_seconds();
    session.step();
    r.sumo_step_cpu_seconds += thread_cpu_seconds() - step_cpu;
    r.sumo_step_seconds += std::chrono::duration<double>(Clock::now() - step_start).count();
    ++r.steps;
    const std::int64_t t = session.time_ms();
    // A command holding an InterruptGuard (simulate, live) stops here, between two steps.
    if (interrupted()) throw_interrupted("at t=" + num(static_cast<double>(t) / 1000.0) + " s of the run");
    const bool recording = t >= r.record_start_ms;
    const auto count = static_cast<std::size_t>(session.call("", "counting vehicles", [] { return Vehicle::getIDCount(); }));
    r.vehicle_steps += count;

    session.call("", "reading this step's events", [&] {
      for (const auto& c : Simulation::getCollisions()) collided.emplace(c.collider, c.victim);
      const auto teleported = Simulation::getStartingTeleportIDList();
      r.teleports += teleported.size();
      for (const auto& id : teleported) recorder.mark_gap(id);
      stressors.on_removed(teleported);
      const auto arrived = Simulation::getArrivedIDList();
      stressors.on_removed(arrived);
      if (options.keep_last > 0) {
        for (const auto& id : arrived) recorder.drop(id);
      }
    });
    reader.after_step();
    ego_speed.update(session, t, step_ms);
    if (s.family == Family::kSumo) {
      // Existing scenarios get their driver parameters vehicle by vehicle.
      stressors.on_departed(session, session.call("", "listing departures", [] { return Simulation::getDepartedIDList(); }));
    }
    if (recording) {
      stressors.on_step(session, t, count);
      if (recorder.is_tick(t)) reader.record(t);
    } else if (recorder.is_tick(t)) {
      reader.mark();
    }
    if (options.progress && t >= next_progress) {
      options.progress({static_cast<double>(t) / 1000.0, static_cast<double>(end_ms) / 1000.0, count});
      next_progress = t + 1000;
    }
    if (session.call("", "checking for remaining vehicles", [] { return Simulation::getMinExpectedNumber(); }) <= 0 &&
        s.family == Family::kSumo) {
      r.ended_early = true;
      break;
    }
  }
  r.end_ms = session.time_ms();
  r.stressors = stressors.counts_json();
  if (ego_speed.active()) r.stressors["ego_speed_phases"] = ego_speed.phases();
  session.close();
  r.simulate_seconds = std::chrono::duration<double>(Clock::now() - t1).count();

  r.vehicles = recorder.vehicles_seen();
  r.collisions = collided.size();
  r.tracks = recorder.take_tracks();
  if (s.ego) {
    for (const auto& tr : r.tracks) {
      if (tr.agent == s.ego->id || tr.agent.rfind(s.ego->id + "~", 0) == 0) r.ego_seen = true;
    }
  }
  return r;
}

}  // namespace trajfuse::sim
