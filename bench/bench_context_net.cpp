// context_net inference cost (issue 5 target: <= 15 us per agent, one core).
// The weights are a seeded initialisation of the default architecture: the
// cost does not depend on their values.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "predictor/context_net.hpp"

namespace {

using namespace trajfuse;

// Agents with a full context: 8 neighbours (6 used), 4 lanes, an ego plan.
std::vector<Sample> make_agents(int n) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Sample> out(n);
  for (int i = 0; i < n; ++i) {
    Sample& s = out[i];
    s.id = "a" + std::to_string(i);
    const Point2 p(100 * u(rng), 100 * u(rng));
    const double v = 10 + 5 * u(rng);
    for (int k = -7; k <= 0; ++k) s.history.push_back(p + Point2(v * 0.5 * k, 0.3 * u(rng)));
    for (int j = 0; j < 8; ++j) {
      Neighbor nb;
      nb.id = "n" + std::to_string(j);
      for (int k = -7; k <= 0; ++k) nb.history.push_back(p + Point2(20 * u(rng) + v * 0.5 * k, 10 * u(rng)));
      nb.heading = u(rng);
      nb.speed = v;
      nb.length = 4.5;
      s.neighbors.push_back(nb);
    }
    for (int l = 0; l < 4; ++l) {
      LaneCenterline lane;
      lane.lane = "l" + std::to_string(l);
      for (int k = 0; k < 11; ++k) lane.points.push_back(p + Point2(5.0 * k, 3.2 * l));
      s.map.push_back(lane);
    }
    std::vector<Point2> ego;
    for (int t = 1; t <= 6; ++t) ego.push_back(p + Point2(-15 + 6.0 * t, 3.2));
    s.ego_future = ego;
  }
  return out;
}

ContextNetModel make_model() {
  ContextNetModel m;
  const int F = m.config.encoder.length();
  m.stats.mean.assign(F, 0.0);
  m.stats.std.assign(F, 1.0);
  std::vector<int> sizes = {F};
  sizes.insert(sizes.end(), m.config.hidden.begin(), m.config.hidden.end());
  sizes.push_back(m.config.output_size());
  m.network = DenseNetwork<double>(sizes);
  m.network.initialize(1);
  return m;
}

void BM_ContextNetTick(benchmark::State& state) {
  ContextNetPredictor net(make_model());
  const auto agents = make_agents(static_cast<int>(state.range(0)));
  std::vector<Prediction> out;
  for (auto _ : state) {
    net.predict(agents, 6, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["us_per_agent"] = benchmark::Counter(static_cast<double>(state.iterations() * state.range(0)),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
                                                      benchmark::Counter::kIs1000);
}
BENCHMARK(BM_ContextNetTick)->Arg(1)->Arg(50)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
