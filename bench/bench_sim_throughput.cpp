// Simulation throughput in vehicle-steps per second on a highway holding
// about 200 vehicles: bare libsumo stepping vs stepping plus what the
// recorder adds (teleport bookkeeping every step, every vehicle's state at
// every 0.5 s tick). Target: recording costs at most 10 % (issue 3).
//
// One simulation for the whole program (libsumo runs one per process),
// warmed up to steady state first; each iteration is one 0.1 s step. Run with
//   bench_sim_throughput --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true
// so that drift in the machine's load hits both variants alike.
#include <benchmark/benchmark.h>
#include <libsumo/libsumo.h>

#include <chrono>
#include <cstdlib>
#include <memory>

#include "scenario/compiler.hpp"
#include "sim/recorder.hpp"
#include "sim/run.hpp"
#include "sim/session.hpp"

namespace {

using namespace trajfuse::sim;

constexpr double kWarmup = 150.0;  // s: the 3 km road fills in about 100 s

struct World {
  std::unique_ptr<SumoSession> session;
  std::unique_ptr<Recorder> recorder;

  World() {
    ::setenv("SUMO_HOME", SimConfig{}.sumo_home.c_str(), 0);
    Scenario s = default_scenario(Family::kHighway);
    s.traffic.demand = 7200.0;  // 2400 per lane: ~200 vehicles on the 3 km road
    const SimConfig config;
    const SumoInputs in = compile_scenario(s, default_cache_dir());
    session = std::make_unique<SumoSession>(s.name, 1, sumo_options(s, config, in, 1, ""), "");
    while (session->time_ms() < static_cast<std::int64_t>(kWarmup * 1000)) session->step();
    recorder = std::make_unique<Recorder>("sumo", "bench/1", 500);
  }
};

World& world() {
  static World w;
  return w;
}

void BM_BareStepping(benchmark::State& state) {
  World& w = world();
  double vehicle_steps = 0;
  for (auto _ : state) {
    w.session->step();
    vehicle_steps += libsumo::Vehicle::getIDCount();
  }
  state.counters["vehicle_steps_per_s"] = benchmark::Counter(vehicle_steps, benchmark::Counter::kIsRate);
  state.counters["vehicles"] = benchmark::Counter(vehicle_steps, benchmark::Counter::kAvgIterations);
}

void BM_SteppingWithRecording(benchmark::State& state) {
  World& w = world();
  double vehicle_steps = 0;
  for (auto _ : state) {
    w.session->step();
    vehicle_steps += libsumo::Vehicle::getIDCount();
    for (const auto& id : libsumo::Simulation::getStartingTeleportIDList()) w.recorder->mark_gap(id);
    const std::int64_t t = w.session->time_ms();
    if (w.recorder->is_tick(t)) w.recorder->record(*w.session, t, libsumo::Vehicle::getIDList());
  }
  state.counters["vehicle_steps_per_s"] = benchmark::Counter(vehicle_steps, benchmark::Counter::kIsRate);
  state.counters["vehicles"] = benchmark::Counter(vehicle_steps, benchmark::Counter::kAvgIterations);
}

// Both parts timed inside the same iterations, so a change in the machine's
// load cannot favour one of them: recording time as a share of stepping time.
void BM_RecordingShareOfStepping(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  World& w = world();
  double stepping = 0, recording = 0, vehicle_steps = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    w.session->step();
    const auto t1 = Clock::now();
    vehicle_steps += libsumo::Vehicle::getIDCount();
    const auto t2 = Clock::now();
    for (const auto& id : libsumo::Simulation::getStartingTeleportIDList()) w.recorder->mark_gap(id);
    const std::int64_t t = w.session->time_ms();
    if (w.recorder->is_tick(t)) w.recorder->record(*w.session, t, libsumo::Vehicle::getIDList());
    const auto t3 = Clock::now();
    stepping += std::chrono::duration<double>(t1 - t0).count();
    recording += std::chrono::duration<double>(t3 - t2).count();
  }
  state.counters["recording_pct"] = 100.0 * recording / stepping;
  state.counters["vehicles"] = benchmark::Counter(vehicle_steps, benchmark::Counter::kAvgIterations);
}

BENCHMARK(BM_BareStepping)->MinTime(3.0)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SteppingWithRecording)->MinTime(3.0)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RecordingShareOfStepping)->MinTime(3.0)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
