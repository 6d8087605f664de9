// One closed-loop tick of the online prediction chain (predictor/online_chain.hpp)
// for 50 agents, on one core. Target (issue 7): the whole chain -- baseline,
// EKF candidates, fusion, and the 50 warning checks against the ego's plan --
// at most 2 ms per tick. Agents look like SUMO samples: 8-point histories,
// 8 neighbours with 8-point histories, 4 lane centrelines of 11 points, an
// ego plan. The weights are seeded initialisations of the default
// architectures (configs/context_net.yaml, configs/fusion.yaml): the cost does
// not depend on their values.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "eval/warnings.hpp"
#include "predictor/context_net.hpp"
#include "predictor/online_chain.hpp"

namespace {

using namespace trajfuse;

constexpr int kAgents = 50;

// Agents on a 4-lane road along +x around the ego, within 50 m of it.
std::vector<Sample> make_agents(int n) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Sample> out(n);
  for (int i = 0; i < n; ++i) {
    Sample& s = out[i];
    s.id = "veh" + std::to_string(i);
    const Point2 now(45.0 * u(rng), 3.2 * (i % 4) + 0.3 * u(rng));
    const double v = 12.0 + 4.0 * u(rng), a = 1.5 * u(rng), yaw = 0.05 * u(rng);
    for (int k = -7; k <= 0; ++k) {
      const double t = 0.5 * k;
      s.history.push_back(now + Point2(v * t + 0.5 * a * t * t, yaw * v * t * t + 0.05 * u(rng)));
    }
    s.heading = yaw;
    s.length = 4.5;
    s.width = 1.8;
    for (int j = 0; j < 8; ++j) {
      Neighbor nb;
      nb.id = "veh" + std::to_string((i + j + 1) % n);
      const Point2 p = now + Point2(25.0 * u(rng), 3.2 * (j % 3 - 1));
      for (int k = -7; k <= 0; ++k) nb.history.push_back(p + Point2(v * 0.5 * k, 0.0));
      nb.speed = v;
      nb.length = 4.5;
      nb.width = 1.8;
      s.neighbors.push_back(nb);
    }
    for (int l = 0; l < 4; ++l) {
      LaneCenterline lane;
      lane.lane = "e0_" + std::to_string(l);
      for (int k = 0; k < 11; ++k) lane.points.push_back(Point2(now.x() + 5.0 * k, 3.2 * l));
      s.map.push_back(lane);
    }
    std::vector<Point2> ego;
    for (int t = 1; t <= 6; ++t) ego.push_back(Point2(7.0 * t, 3.2));
    s.ego_future = ego;
  }
  return out;
}

ContextNetModel context_net_model() {
  ContextNetModel m;  // the defaults of configs/context_net.yaml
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

FusionModel fusion_model() {
  FusionModel m;  // the defaults of configs/fusion.yaml: 99 -> 128 -> 128 -> 6
  const int F = m.layout().length();
  m.stats.mean.assign(F, 0.0);
  m.stats.std.assign(F, 1.0);
  std::vector<int> sizes = {F};
  sizes.insert(sizes.end(), m.fusion.hidden.begin(), m.fusion.hidden.end());
  sizes.push_back(kNumFusionCandidates);
  m.network = DenseNetwork<double>(sizes);
  m.network.initialize(7);
  return m;
}

OnlineChain make_chain(OnlineVariant v) {
  std::unique_ptr<Predictor> baseline;
  std::optional<FusionModel> fusion;
  if (v == OnlineVariant::baseline || v == OnlineVariant::fused) {
    baseline = std::make_unique<ContextNetPredictor>(context_net_model());
  }
  if (v == OnlineVariant::fused) fusion = fusion_model();
  return OnlineChain(v, PredictorConfig{}, std::move(baseline), std::move(fusion));
}

void set_counters(benchmark::State& state) {
  state.SetItemsProcessed(state.iterations() * kAgents);
  state.counters["us_per_agent"] = benchmark::Counter(static_cast<double>(state.iterations() * kAgents),
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
                                                      benchmark::Counter::kIs1000);
}

// Arg: the variant (OnlineVariant as an int: 1 cv, 2 ekf_mean, 3 baseline, 4 fused).
void BM_OnlineTick(benchmark::State& state) {
  const auto v = static_cast<OnlineVariant>(state.range(0));
  state.SetLabel(to_string(v));
  OnlineChain chain = make_chain(v);
  const auto agents = make_agents(kAgents);
  std::vector<OnlinePrediction> out;
  for (auto _ : state) {
    chain.predict(agents, out);
    benchmark::DoNotOptimize(out.data());
  }
  set_counters(state);
}
BENCHMARK(BM_OnlineTick)
    ->Arg(static_cast<int>(OnlineVariant::cv))
    ->Arg(static_cast<int>(OnlineVariant::ekf_mean))
    ->Arg(static_cast<int>(OnlineVariant::baseline))
    ->Arg(static_cast<int>(OnlineVariant::fused))
    ->Unit(benchmark::kMicrosecond);

// The whole tick the closed loop runs: the chain, then one warning check per
// agent against the ego's nominal plan (method.md 10).
void BM_OnlineTickWithWarnings(benchmark::State& state) {
  const auto v = static_cast<OnlineVariant>(state.range(0));
  state.SetLabel(to_string(v) + " + warnings");
  OnlineChain chain = make_chain(v);
  const auto agents = make_agents(kAgents);
  const WarningConfig warnings;
  const std::vector<Point2> ego_plan = *agents[0].ego_future;
  const FootprintPath ego{Point2(0.0, 3.2), 0.0, ego_plan, warnings.ego_length, warnings.ego_width};
  std::vector<OnlinePrediction> out;
  std::vector<Point2> steps(6);
  for (auto _ : state) {
    chain.predict(agents, out);
    int conflicts = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      for (int t = 0; t < 6; ++t) steps[t] = out[i].future.row(t).transpose();
      const FootprintPath other{agents[i].history.back(), agents[i].heading, steps, agents[i].length,
                                agents[i].width};
      conflicts += first_conflict_step(ego, other, warnings) > 0 ? 1 : 0;
    }
    benchmark::DoNotOptimize(conflicts);
  }
  set_counters(state);
}
BENCHMARK(BM_OnlineTickWithWarnings)
    ->Arg(static_cast<int>(OnlineVariant::cv))
    ->Arg(static_cast<int>(OnlineVariant::fused))
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
