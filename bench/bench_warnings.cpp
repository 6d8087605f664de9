// Collision-warning geometry cost (method.md 10): one closed-loop tick scores
// every other vehicle within 50 m against the ego's nominal plan, twice (the
// predicted and the true future). BM_FirstConflictStep50 is one such pass over
// 50 others; the mix has far, near and conflicting vehicles so that both the
// bounding-circle rejection and the full separating-axis test are exercised.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "eval/warnings.hpp"

namespace {

using trajfuse::FootprintPath;
using trajfuse::Point2;

struct Agent {
  Point2 now;
  double heading;
  std::vector<Point2> steps;
};

Agent make_agent(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(-50, 50), ang(-3.14159, 3.14159), speed(0, 20), turn(-0.2, 0.2);
  Agent a;
  a.now = Point2(pos(rng), pos(rng) * 0.3);  // a road-like strip: many near the ego's lane
  a.heading = ang(rng);
  const double v = speed(rng), w = turn(rng);
  double h = a.heading;
  Point2 p = a.now;
  for (int k = 0; k < 6; ++k) {
    h += w * 0.5;
    p += 0.5 * v * Point2(std::cos(h), std::sin(h));
    a.steps.push_back(p);
  }
  return a;
}

void BM_FirstConflictStep50(benchmark::State& state) {
  std::mt19937_64 rng(1);
  std::vector<Point2> ego_steps;
  for (int k = 1; k <= 6; ++k) ego_steps.emplace_back(5.0 * k, 0.0);
  FootprintPath ego{Point2(0, 0), 0.0, ego_steps, 4.084, 1.730};
  std::vector<Agent> others;
  for (int i = 0; i < 50; ++i) others.push_back(make_agent(rng));
  std::vector<FootprintPath> paths;
  for (const auto& a : others) paths.push_back({a.now, a.heading, a.steps, 4.5, 1.8});
  const trajfuse::WarningConfig c;
  int conflicts = 0;
  for (auto _ : state) {
    int n = 0;
    for (const auto& o : paths) n += trajfuse::first_conflict_step(ego, o, c) > 0;
    benchmark::DoNotOptimize(n);
    conflicts = n;
  }
  state.counters["conflicting"] = conflicts;
  state.SetItemsProcessed(state.iterations() * 50);
}
BENCHMARK(BM_FirstConflictStep50);

// Scoring a closed-loop run's ticks: 2 egos x 30 others x 600 ticks (5 min).
void BM_ScoreWarnings36k(benchmark::State& state) {
  std::mt19937_64 rng(2);
  std::uniform_int_distribution<int> step(0, 6);
  std::vector<trajfuse::WarningTick> ticks;
  for (int e = 0; e < 2; ++e) {
    for (int o = 0; o < 30; ++o) {
      for (int t = 0; t < 600; ++t) {
        const int s = step(rng) < 2 ? step(rng) : 0;
        ticks.push_back({"ego" + std::to_string(e), "v" + std::to_string(o), 0.5 * t, s, s > 0 ? step(rng) : 0});
      }
    }
  }
  for (auto _ : state) {
    auto m = trajfuse::score_warnings(ticks, trajfuse::WarningConfig{}, 0.5, 2 * 300.0 / 3600.0);
    benchmark::DoNotOptimize(m.tp);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(ticks.size()));
}
BENCHMARK(BM_ScoreWarnings36k)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
